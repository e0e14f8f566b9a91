#ifndef vdrrVesselProjectionImageFilter_h
#define vdrrVesselProjectionImageFilter_h

#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"

#include "itkImage.h"
#include "itkImageSource.h"

#include <cstdint>
#include <memory>

namespace vdrr
{

/** \class VesselProjectionImageFilter
 * \brief Renders a scene of generalised cylinders into a projection stack of line integrals.
 *
 * The output is an itk::Image<float, 3> whose index 2 is the view (RTK's convention); its spacing
 * and origin give the detector coordinates (u, v) in mm, centred on the detector (u = v = 0 at the
 * centre of the pixel grid), and spacing 1 along the view axis. Pixel values are p = Σ μ·L
 * (dimensionless). The projector (point sampling, exact, ...) is chosen by the caller; all views
 * are rendered in one pass, with the filter's number of work units, and the result does not depend
 * on that number. Progress is reported through ITK's progress events.
 *
 * All views share one detector size and spacing (ProjectionGeometry holds that rule), since they form one image.
 *
 * Labels (ComputeLabelsOn(), projectors whose CanComputeLabels() is true): two more outputs on the same grid, output 1
 * the depth of the first point of each pixel-centre ray inside the rendered scene (mm from the source, 0 where the ray
 * misses) and output 2 the index into CompiledScene::Cylinders() of the cylinder that gives that point its μ (−1 where
 * the ray misses); see ProjectionTarget. They exist only while labels are on; output 0, the line integrals, is the same
 * either way.
 *
 * Material stacks (ComputeMaterialStacksOn(), projectors whose CanComputeMaterialStacks() is true): one more float
 * output on the same grid per material of the scene, in CompiledScene::Materials() order, each the share of output 0
 * that the objects of that material give (Σ μ·muScale·L over them; a mass thickness in g/cm² where μ is a density ·
 * 0.1, ready for PolychromaticTransmissionImageFilter). They follow the labels: material m is output 3 + m with labels
 * on and 1 + m with them off (GetMaterialStackOutput(m) finds it). Output 0 is the same either way; objects without a
 * material count in it alone.
 */
class VesselProjectionImageFilter : public itk::ImageSource<itk::Image<float, 3>>
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(VesselProjectionImageFilter);
  using Self = VesselProjectionImageFilter;
  using Superclass = itk::ImageSource<itk::Image<float, 3>>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  using OutputImageType = itk::Image<float, 3>;
  using DepthImageType = itk::Image<float, 3>;
  using LabelImageType = itk::Image<std::int32_t, 3>;
  itkNewMacro(Self) itkTypeMacro(VesselProjectionImageFilter, itk::ImageSource);

  void SetScene(std::shared_ptr<const CompiledScene> scene);
  std::shared_ptr<const CompiledScene> GetScene() const { return m_Scene; }

  void SetGeometry(const ProjectionGeometry & geometry);
  const ProjectionGeometry & GetGeometry() const { return m_Geometry; }

  itkSetObjectMacro(Projector, Projector);
  itkGetModifiableObjectMacro(Projector, Projector);

  /** Also produce the first-hit depth (output 1) and cylinder label (output 2) images; off by
   * default. Only a projector whose CanComputeLabels() is true can: with another, Update() throws
   * before any work. */
  void SetComputeLabels(bool on);
  itkGetConstMacro(ComputeLabels, bool);
  itkBooleanMacro(ComputeLabels);

  /** Output 1 and output 2; nullptr while labels are off. */
  DepthImageType * GetFirstHitDepthOutput();
  LabelImageType * GetFirstHitCylinderOutput();

  /** Also produce one line-integral stack per material of the scene (see the class comment); off
   * by default. Only a projector whose CanComputeMaterialStacks() is true can: with another,
   * Update() throws before any work. */
  void SetComputeMaterialStacks(bool on);
  itkGetConstMacro(ComputeMaterialStacks, bool);
  itkBooleanMacro(ComputeMaterialStacks);

  /** How many material stacks the filter makes: the scene's materials while they are on, else 0. */
  unsigned GetNumberOfMaterialStackOutputs() const;
  /** The stack of material m (CompiledScene::Materials()[m]); nullptr while material stacks are
   * off or for m beyond the scene's materials. */
  OutputImageType * GetMaterialStackOutput(unsigned m);

  /** Output 0 is the line-integral stack; 1 and 2 the labels (their image types) while labels are
   * on; the material stacks (float) after them. */
  using Superclass::MakeOutput;
  itk::ProcessObject::DataObjectPointer MakeOutput(itk::ProcessObject::DataObjectPointerArraySizeType idx) override;

protected:
  VesselProjectionImageFilter();
  ~VesselProjectionImageFilter() override = default;

  void GenerateOutputInformation() override;
  /** The stack is produced whole: every splat may touch any view. */
  void EnlargeOutputRequestedRegion(itk::DataObject * output) override;
  void GenerateData() override;
  void PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  /** Index of the first material stack: after the labels when they are on. */
  unsigned FirstMaterialStackOutput() const { return m_ComputeLabels ? 3 : 1; }
  /** Makes outputs 1 .. N − 1 anew for the current labels and material stacks. */
  void ConfigureOutputs();

  std::shared_ptr<const CompiledScene> m_Scene;
  ProjectionGeometry m_Geometry;
  Projector::Pointer m_Projector;
  bool m_ComputeLabels = false;
  bool m_ComputeMaterialStacks = false;
};

} // namespace vdrr

#endif
