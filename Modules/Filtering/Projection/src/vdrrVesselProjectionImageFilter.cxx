#include "vdrrVesselProjectionImageFilter.h"

#include "itkMultiThreaderBase.h"

namespace vdrr
{

VesselProjectionImageFilter::VesselProjectionImageFilter()
{
  this->DynamicMultiThreadingOff();
}

void
VesselProjectionImageFilter::SetComputeLabels(bool on)
{
  if (on == m_ComputeLabels)
  {
    return;
  }
  m_ComputeLabels = on;
  if (on)
  {
    this->SetNumberOfRequiredOutputs(3);
    this->SetNthOutput(1, this->MakeOutput(1));
    this->SetNthOutput(2, this->MakeOutput(2));
  }
  else
  {
    this->SetNumberOfRequiredOutputs(1);
    this->SetNumberOfIndexedOutputs(1);
  }
  this->Modified();
}

itk::ProcessObject::DataObjectPointer
VesselProjectionImageFilter::MakeOutput(itk::ProcessObject::DataObjectPointerArraySizeType idx)
{
  if (idx == 2)
  {
    return LabelImageType::New().GetPointer();
  }
  return Superclass::MakeOutput(idx); // 0 and 1: float images
}

VesselProjectionImageFilter::DepthImageType *
VesselProjectionImageFilter::GetFirstHitDepthOutput()
{
  return m_ComputeLabels ? dynamic_cast<DepthImageType *>(this->GetOutput(1)) : nullptr;
}

VesselProjectionImageFilter::LabelImageType *
VesselProjectionImageFilter::GetFirstHitCylinderOutput()
{
  return m_ComputeLabels ? dynamic_cast<LabelImageType *>(this->ProcessObject::GetOutput(2)) : nullptr;
}

void
VesselProjectionImageFilter::SetScene(std::shared_ptr<const CompiledScene> scene)
{
  m_Scene = std::move(scene);
  this->Modified();
}

void
VesselProjectionImageFilter::SetGeometry(const ProjectionGeometry & geometry)
{
  m_Geometry = geometry;
  this->Modified();
}

void
VesselProjectionImageFilter::GenerateOutputInformation()
{
  if (m_Geometry.NumberOfViews() == 0)
  {
    itkExceptionMacro(<< "the projection geometry has no views");
  }
  const DetectorSpec & detector = m_Geometry.Detector();
  OutputImageType * output = this->GetOutput();
  OutputImageType::RegionType region;
  OutputImageType::SizeType size;
  size[0] = detector.size[0];
  size[1] = detector.size[1];
  size[2] = m_Geometry.NumberOfViews();
  region.SetSize(size);
  output->SetLargestPossibleRegion(region);
  OutputImageType::SpacingType spacing;
  spacing[0] = detector.spacing[0];
  spacing[1] = detector.spacing[1];
  spacing[2] = 1;
  output->SetSpacing(spacing);
  OutputImageType::PointType origin;
  origin[0] = -0.5 * (detector.size[0] - 1.0) * detector.spacing[0];
  origin[1] = -0.5 * (detector.size[1] - 1.0) * detector.spacing[1];
  origin[2] = 0;
  output->SetOrigin(origin);
  OutputImageType::DirectionType direction;
  direction.SetIdentity();
  output->SetDirection(direction);
  // The label images share the stack's grid.
  for (unsigned idx = 1; idx < this->GetNumberOfIndexedOutputs(); ++idx)
  {
    auto * image = dynamic_cast<itk::ImageBase<3> *>(this->ProcessObject::GetOutput(idx));
    if (image)
    {
      image->SetLargestPossibleRegion(region);
      image->SetSpacing(spacing);
      image->SetOrigin(origin);
      image->SetDirection(direction);
    }
  }
}

void
VesselProjectionImageFilter::EnlargeOutputRequestedRegion(itk::DataObject * output)
{
  Superclass::EnlargeOutputRequestedRegion(output);
  for (unsigned idx = 0; idx < this->GetNumberOfIndexedOutputs(); ++idx)
  {
    if (itk::DataObject * o = this->ProcessObject::GetOutput(idx))
    {
      o->SetRequestedRegionToLargestPossibleRegion();
    }
  }
}

void
VesselProjectionImageFilter::GenerateData()
{
  if (!m_Scene)
  {
    itkExceptionMacro(<< "no scene set");
  }
  if (!m_Projector)
  {
    itkExceptionMacro(<< "no projector set");
  }
  if (m_ComputeLabels && !m_Projector->CanComputeLabels())
  {
    itkExceptionMacro(<< "the " << m_Projector->GetNameOfClass() << " cannot compute first-hit labels");
  }
  OutputImageType * output = this->GetOutput();
  output->SetBufferedRegion(output->GetRequestedRegion());
  output->Allocate();
  output->FillBuffer(0.0f);

  // Work units split the work; the threader's threads (the machine's cores by default) run them.
  itk::MultiThreaderBase * threader = this->GetMultiThreader();
  threader->SetNumberOfWorkUnits(this->GetNumberOfWorkUnits());

  ProjectionTarget target;
  target.lineIntegrals = output->GetBufferPointer();
  target.threader = threader;
  if (m_ComputeLabels)
  {
    DepthImageType * depth = this->GetFirstHitDepthOutput();
    LabelImageType * cylinder = this->GetFirstHitCylinderOutput();
    depth->SetBufferedRegion(depth->GetLargestPossibleRegion());
    depth->Allocate();
    cylinder->SetBufferedRegion(cylinder->GetLargestPossibleRegion());
    cylinder->Allocate();
    target.firstHitDepth = depth->GetBufferPointer();
    target.firstHitCylinder = cylinder->GetBufferPointer();
  }
  target.progress = [this](double fraction) { this->UpdateProgress(static_cast<float>(fraction)); };
  this->UpdateProgress(0.0f);
  try
  {
    m_Projector->Project(*m_Scene, m_Geometry, target);
  }
  catch (const itk::ExceptionObject &)
  {
    throw;
  }
  catch (const std::exception & e)
  {
    itkExceptionMacro(<< e.what());
  }
  this->UpdateProgress(1.0f);
}

void
VesselProjectionImageFilter::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Scene: ";
  if (m_Scene)
  {
    os << m_Scene->Objects().size() << " objects, " << m_Scene->Cylinders().size() << " cylinders, "
       << m_Scene->Sections().size() << " sections (section length " << m_Scene->Options().sectionLength << " mm)\n";
  }
  else
  {
    os << "(none)\n";
  }
  os << indent << "Geometry: " << m_Geometry.NumberOfViews() << " views\n";
  for (const auto & view : m_Geometry.Views())
  {
    os << indent.GetNextIndent() << view.Name() << ": source " << view.Source().transpose() << ", detector origin "
       << view.DetectorOrigin().transpose() << '\n';
  }
  os << indent << "ComputeLabels: " << (m_ComputeLabels ? "On" : "Off") << '\n';
  os << indent << "Projector: ";
  if (m_Projector)
  {
    os << '\n';
    m_Projector->Print(os, indent.GetNextIndent());
  }
  else
  {
    os << "(none)\n";
  }
}

} // namespace vdrr
