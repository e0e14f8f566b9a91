#include "vdrrPolychromaticTransmissionImageFilter.h"

#include "vdrrInputError.h"

#include "itkImageRegionConstIteratorWithIndex.h"
#include "itkTotalProgressReporter.h"

#include <string>

namespace vdrr
{

template<typename TImage>
PolychromaticTransmissionImageFilter<TImage>::PolychromaticTransmissionImageFilter()
{
  this->SetNumberOfRequiredInputs(1);
}

template<typename TImage>
void
PolychromaticTransmissionImageFilter<TImage>::SetSpectrum(const Spectrum & spectrum)
{
  m_Spectrum = spectrum;
  this->Modified();
}

template<typename TImage>
void
PolychromaticTransmissionImageFilter<TImage>::SetDetectorResponse(DetectorResponse response)
{
  if (response != m_Response)
  {
    m_Response = response;
    this->Modified();
  }
}

template<typename TImage>
void
PolychromaticTransmissionImageFilter<TImage>::SetMaterialInput(unsigned index,
                                                               const ImageType * massThickness,
                                                               const std::string & material)
{
  if (index >= m_Materials.size())
  {
    m_Materials.resize(index + 1);
  }
  m_Materials[index] = material;
  this->SetNthInput(index, const_cast<ImageType *>(massThickness));
  this->Modified();
}

template<typename TImage>
void
PolychromaticTransmissionImageFilter<TImage>::SetMaterialInput(unsigned index,
                                                               const ImageType * massThickness,
                                                               Material material)
{
  this->SetMaterialInput(index, massThickness, std::string(ToString(material)));
}

template<typename TImage>
void
PolychromaticTransmissionImageFilter<TImage>::BeforeThreadedGenerateData()
{
  if (!m_Spectrum)
  {
    throw InputError("", "physics.spectrum", "expected a spectrum, got none");
  }
  const auto size = this->GetInput(0)->GetLargestPossibleRegion().GetSize();
  for (unsigned m = 0; m < m_Materials.size(); ++m)
  {
    const ImageType * input = this->GetInput(m);
    const std::string field = "physics.materials[" + std::to_string(m) + "]";
    if (input == nullptr)
    {
      throw InputError("",
                       field,
                       "expected a mass-thickness image" +
                         (m_Materials[m].empty() ? std::string() : " of " + m_Materials[m]) + ", got none");
    }
    if (input->GetLargestPossibleRegion().GetSize() != size ||
        input->GetBufferedRegion() != input->GetLargestPossibleRegion())
    {
      throw InputError("", field, "expected an image of input 0's size, wholly buffered");
    }
  }
  m_Model = std::make_unique<PolychromaticModel>(*m_Spectrum, m_Materials, m_Response);
}

template<typename TImage>
void
PolychromaticTransmissionImageFilter<TImage>::DynamicThreadedGenerateData(const OutputImageRegionType & region)
{
  // Row by row: PolychromaticModel combines contiguous runs of rays with its inner loops over rays.
  ImageType * output = this->GetOutput();
  const auto length = region.GetSize(0);
  OutputImageRegionType rows = region;
  rows.SetSize(0, 1);
  itk::TotalProgressReporter progress(this, output->GetRequestedRegion().GetNumberOfPixels());
  std::vector<const float *> massThickness(m_Materials.size());
  for (itk::ImageRegionConstIteratorWithIndex<ImageType> row(output, rows); !row.IsAtEnd(); ++row)
  {
    const auto & index = row.GetIndex();
    for (unsigned m = 0; m < m_Materials.size(); ++m)
    {
      const ImageType * input = this->GetInput(m);
      massThickness[m] = input->GetBufferPointer() + input->ComputeOffset(index);
    }
    m_Model->Transmission(massThickness.data(), length, output->GetBufferPointer() + output->ComputeOffset(index));
    progress.Completed(length);
  }
}

template<typename TImage>
void
PolychromaticTransmissionImageFilter<TImage>::AfterThreadedGenerateData()
{
  m_Model.reset();
}

template<typename TImage>
void
PolychromaticTransmissionImageFilter<TImage>::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Spectrum: ";
  if (m_Spectrum)
  {
    os << m_Spectrum->Size() << " energies, mean " << m_Spectrum->MeanEnergy() << " keV\n";
  }
  else
  {
    os << "(none)\n";
  }
  os << indent << "DetectorResponse: "
     << (m_Response == DetectorResponse::EnergyIntegrating ? "energy integrating" : "photon counting") << '\n'
     << indent << "Materials:";
  for (const std::string & material : m_Materials)
  {
    os << ' ' << material;
  }
  os << '\n';
}

template class PolychromaticTransmissionImageFilter<itk::Image<float, 2>>;
template class PolychromaticTransmissionImageFilter<itk::Image<float, 3>>;

} // namespace vdrr
