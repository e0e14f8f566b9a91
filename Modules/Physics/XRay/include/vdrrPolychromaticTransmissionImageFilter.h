#ifndef vdrrPolychromaticTransmissionImageFilter_h
#define vdrrPolychromaticTransmissionImageFilter_h

#include "vdrrPolychromaticModel.h"

#include "itkImage.h"
#include "itkImageToImageFilter.h"

#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace vdrr
{

/** \class PolychromaticTransmissionImageFilter
 * \brief The detected transmission T = I/I0 of N materials' mass-thickness images over a tube
 * spectrum, as a pipeline stage.
 *
 * Input m is the mass thickness t_m (g/cm²) of one material along every ray, tagged with that
 * material's name (SetMaterialInput), whose attenuation table (μ/ρ)_m(E) the filter looks up in the
 * MaterialLibrary (the NIST built-ins or any registered one); any number of materials, one image
 * each, all of one size, spacing and origin. A scene's material stacks go in as they come out of
 * VesselProjectionImageFilter: stack m with the name CompiledScene::Materials()[m]. The output is
 *   T = Σ_E w(E)·exp(−Σ_m (μ/ρ)_m(E)·t_m) / Σ_E w(E)
 * (PolychromaticModel: w(E) = E·Φ(E) energy integrating or Φ(E) photon counting). This is the
 * seam between the projectors, which give mass thickness per material, and the detector
 * (DetectorImageFilter), which turns T into quanta: a new material is one more input.
 *
 * Each pixel depends on its own ray alone, so the output does not depend on the number of threads
 * or how the image is split; the pixels equal PolychromaticModel::Transmission's for the same rays.
 */
template<typename TImage>
class PolychromaticTransmissionImageFilter : public itk::ImageToImageFilter<TImage, TImage>
{
public:
  static_assert(std::is_same_v<typename TImage::PixelType, float>, "mass thickness and transmission are float images");
  ITK_DISALLOW_COPY_AND_MOVE(PolychromaticTransmissionImageFilter);
  using Self = PolychromaticTransmissionImageFilter;
  using ImageType = TImage;
  using Superclass = itk::ImageToImageFilter<ImageType, ImageType>;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  using OutputImageRegionType = typename ImageType::RegionType;
  itkNewMacro(Self) itkTypeMacro(PolychromaticTransmissionImageFilter, itk::ImageToImageFilter);

  /** The tube spectrum (Spectrum::Tungsten or Spectrum::Monochromatic); required. */
  void SetSpectrum(const Spectrum & spectrum);
  /** How the detector weighs a photon (default: energy integrating). */
  void SetDetectorResponse(DetectorResponse response);
  DetectorResponse GetDetectorResponse() const { return m_Response; }

  /** Input `index`: the mass thickness (g/cm²) of the material called `material` in the
   * MaterialLibrary along each ray. Inputs 0 .. N − 1 must all be given; the names are looked up
   * when the filter runs, which throws vdrr::InputError for an unknown one. */
  void SetMaterialInput(unsigned index, const ImageType * massThickness, const std::string & material);
  /** The same for a NIST built-in, by its ToString() name. */
  void SetMaterialInput(unsigned index, const ImageType * massThickness, Material material);
  /** The name of input `index`'s material. */
  const std::string & GetMaterial(unsigned index) const { return m_Materials.at(index); }
  unsigned GetNumberOfMaterials() const { return static_cast<unsigned>(m_Materials.size()); }

protected:
  PolychromaticTransmissionImageFilter();
  ~PolychromaticTransmissionImageFilter() override = default;

  /** Throws vdrr::InputError when the spectrum, a material input or a matching size is missing. */
  void BeforeThreadedGenerateData() override;
  void DynamicThreadedGenerateData(const OutputImageRegionType & region) override;
  void AfterThreadedGenerateData() override;
  void PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  std::optional<Spectrum> m_Spectrum;
  DetectorResponse m_Response = DetectorResponse::EnergyIntegrating;
  std::vector<std::string> m_Materials;
  std::unique_ptr<PolychromaticModel> m_Model; ///< made from the above for one update
};

extern template class PolychromaticTransmissionImageFilter<itk::Image<float, 2>>;
extern template class PolychromaticTransmissionImageFilter<itk::Image<float, 3>>;

} // namespace vdrr

#endif
