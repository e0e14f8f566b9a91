#include "vdrrAngiogramRenderer.h"

#include "vdrrAngiogramSettingsKeys.h"
#include "vdrrPolychromaticTransmissionImageFilter.h"
#include "vdrrProjectorFactory.h"
#include "vdrrSpectrum.h"
#include "vdrrVesselProjectionImageFilter.h"
#include "vdrrXADisplayImageFilter.h"

#include "itkImageRegionConstIterator.h"

#include <algorithm>
#include <numeric>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace vdrr
{

void
AngiogramParameters::Validate() const
{
  // Every field here is an imaging setting: checked against its row of the settings table, so that
  // parameters set in code meet the limits, and the words, of a settings file and the command line.
  RequireAngiogramSetting("supersampling", supersampling);
  RequireAngiogramSetting("section_length_mm", sectionLength);
  RequireAngiogramSetting("beam.kvp", kVp);
  RequireAngiogramSetting("beam.filtration_al_mm", filtrationAlMm);
  RequireAngiogramSetting("beam.filtration_cu_mm", filtrationCuMm);
  RequireAngiogramSetting("beam.bin_kev", spectrumBinKeV);
  RequireAngiogramSetting("beam.energy_kev", energyKeV);
  RequireAngiogramSetting("anatomy.supersampling", anatomySupersampling);
  RequireAngiogramSetting("anatomy.scale", thorax.scale);
  RequireAngiogramSetting("anatomy.variation", thorax.variation);
  RequireAngiogramSetting("anatomy.water_slab_mm", waterSlabMm);
  RequireAngiogramSetting("detector.quanta", detectorQuanta);
  RequireAngiogramSetting("detector.scatter_fraction", detector.scatterFraction);
  RequireAngiogramSetting("detector.scatter_sigma_mm", detector.scatterSigmaMm);
  RequireAngiogramSetting("detector.blur_mm", detector.blurSigmaMm);
  RequireAngiogramSetting("detector.electronic_noise", detector.electronicNoise);
  RequireAngiogramSetting("acquisition.collimation", field.collimation);
  RequireAngiogramSetting("acquisition.field_diameter", field.fieldDiameter);
  RequireAngiogramSetting("acquisition.edge_mm", field.edgeMm);
  RequireAngiogramSetting("acquisition.shutter_transmission", field.shutterTransmission);
  RequireAngiogramSetting("acquisition.vignetting", field.vignetting);
  RequireAngiogramSetting("display.black_percentile", blackPercentile);
  RequireAngiogramSetting("display.white_percentile", whitePercentile);
  RequireAngiogramSetting("display.gamma", gamma);
  RequireAngiogramSetting("display.output_minimum", displayMinimum);
  RequireAngiogramSetting("display.output_maximum", displayMaximum);
  RequireAngiogramSetting("display.bits", displayBits);
  RequireAngiogramSetting("display.edge_enhancement", edgeEnhancement);
  RequireAngiogramSetting("display.edge_sigma_mm", edgeEnhancementSigmaMm);
  RequireAngiogramSetting("export.round_mask", exportMask.roundDiameter);
  RequireAngiogramSetting("export.border_px", exportMask.borderPixels);
  RequireAngiogramSetting("export.mask_level", exportMask.roundLevel);
  CheckAngiogramSettingsTogether(*this);
  ValidateDetectorParameters(detector);
  field.Validate();
  if (anatomy)
  {
    thorax.Validate();
  }
}

template<typename TPixel>
typename itk::Image<TPixel, 2>::Pointer
ExtractView(const itk::Image<TPixel, 3> * stack, unsigned view)
{
  using SliceType = itk::Image<TPixel, 2>;
  const auto size3 = stack->GetLargestPossibleRegion().GetSize();
  if (view >= size3[2])
  {
    throw std::out_of_range("ExtractView: no such view");
  }
  auto slice = SliceType::New();
  typename SliceType::SizeType size;
  size[0] = size3[0];
  size[1] = size3[1];
  slice->SetRegions(typename SliceType::RegionType(size));
  typename SliceType::SpacingType spacing;
  typename SliceType::PointType origin;
  for (unsigned d = 0; d < 2; ++d)
  {
    spacing[d] = stack->GetSpacing()[d];
    origin[d] = stack->GetOrigin()[d];
  }
  slice->SetSpacing(spacing);
  slice->SetOrigin(origin);
  slice->Allocate();
  const std::size_t n = size[0] * size[1];
  std::copy_n(stack->GetBufferPointer() + view * n, n, slice->GetBufferPointer());
  return slice;
}

template itk::Image<float, 2>::Pointer ExtractView<float>(const itk::Image<float, 3> *, unsigned);
template itk::Image<std::int32_t, 2>::Pointer ExtractView<std::int32_t>(const itk::Image<std::int32_t, 3> *, unsigned);

AngiogramRenderer::AngiogramRenderer(const AngiogramParameters & parameters,
                                     const ProjectionGeometry & geometry,
                                     Projector::Pointer projector)
  : m_Parameters(parameters)
  , m_Geometry(geometry)
  , m_Spectrum(m_Parameters.energyKeV > 0 ? Spectrum::Monochromatic(m_Parameters.energyKeV)
                                          : Spectrum::Tungsten(m_Parameters.kVp,
                                                               m_Parameters.filtrationAlMm,
                                                               m_Parameters.filtrationCuMm,
                                                               m_Parameters.spectrumBinKeV))
  , m_Projector(std::move(projector))
{
  m_Parameters.Validate();
  Projector::Pointer boneProjector = m_Projector;
  if (!m_Projector)
  {
    m_Projector =
      ProjectorFactory::Create("exact", ProjectorParameters().Set("supersampling", m_Parameters.supersampling));
    boneProjector = m_Parameters.anatomySupersampling == m_Parameters.supersampling
                      ? m_Projector
                      : ProjectorFactory::Create(
                          "exact", ProjectorParameters().Set("supersampling", m_Parameters.anatomySupersampling));
  }
  m_Geometry.Validate();
  m_Geometry.RefusePointSourceOnly("an angiogram (its tube, magnification and focal spot)");
  if (m_Geometry.NumberOfViews() == 0)
  {
    throw std::invalid_argument("views: an angiogram needs at least one view");
  }
  if (m_Parameters.anatomy)
  {
    ThoraxPhantom phantom(m_Parameters.thorax);
    phantom.SetNumberOfWorkUnits(m_Parameters.workUnits);
    phantom.SetBoneProjector(boneProjector);
    m_Anatomy = phantom.Project(m_Geometry, m_Parameters.anatomySupersampling);
  }
}

namespace
{

/** One projection of a compiled scene through every view, with its material stacks. */
struct ScenePass
{
  itk::SmartPointer<VesselProjectionImageFilter> filter;
  std::vector<itk::Image<float, 3>::Pointer> stacks; ///< one per CompiledScene::Materials()
};

ScenePass
Project(const CompiledScene & scene,
        const ProjectionGeometry & geometry,
        const Projector::Pointer & projector,
        bool labels,
        unsigned workUnits)
{
  ScenePass pass;
  pass.filter = VesselProjectionImageFilter::New();
  // The filter keeps a shared pointer; the caller keeps the scene alive for the call.
  pass.filter->SetScene(std::shared_ptr<const CompiledScene>(&scene, [](const CompiledScene *) {}));
  pass.filter->SetGeometry(geometry);
  pass.filter->SetProjector(projector);
  pass.filter->SetComputeLabels(labels);
  pass.filter->SetComputeMaterialStacks(!scene.Materials().empty());
  if (workUnits > 0)
  {
    pass.filter->SetNumberOfWorkUnits(workUnits);
  }
  pass.filter->Update();
  for (unsigned m = 0; m < scene.Materials().size(); ++m)
  {
    itk::Image<float, 3>::Pointer stack = pass.filter->GetMaterialStackOutput(m);
    stack->DisconnectPipeline();
    pass.stacks.push_back(stack);
  }
  return pass;
}

/** The vessels' iodine of a pass: objects of the scene that name a material have their own stacks,
 * so the iodine is what the objects without one give, the total less every material's share. */
itk::Image<float, 3>::Pointer
VesselIodine(const ScenePass & pass)
{
  itk::Image<float, 3>::Pointer iodine = pass.filter->GetOutput();
  iodine->DisconnectPipeline();
  const std::size_t n = iodine->GetLargestPossibleRegion().GetNumberOfPixels();
  for (const itk::Image<float, 3>::Pointer & stack : pass.stacks)
  {
    float * total = iodine->GetBufferPointer();
    const float * share = stack->GetBufferPointer();
    for (std::size_t i = 0; i < n; ++i)
    {
      total[i] = std::max(0.0f, total[i] - share[i]);
    }
  }
  return iodine;
}

} // namespace

std::vector<double>
AngiogramRenderer::SumPerView(const StackType * stack)
{
  const auto size = stack->GetLargestPossibleRegion().GetSize();
  const std::size_t n = size[0] * size[1];
  std::vector<double> sums;
  for (std::size_t v = 0; v < size[2]; ++v)
  {
    const float * p = stack->GetBufferPointer() + v * n;
    sums.push_back(std::accumulate(p, p + n, 0.0));
  }
  return sums;
}

std::vector<double>
AngiogramRenderer::IodineSums(const CompiledScene & vessels) const
{
  const ScenePass pass = Project(vessels, m_Geometry, m_Projector, false, m_Parameters.workUnits);
  return SumPerView(VesselIodine(pass));
}

AngiogramRenderer::Frame
AngiogramRenderer::Render(const CompiledScene & vessels,
                          bool labels,
                          const CompiledScene * devices,
                          const CompiledScene * unlabelled) const
{
  const ScenePass pass = Project(vessels, m_Geometry, m_Projector, labels, m_Parameters.workUnits);
  Frame frame;
  frame.iodine = VesselIodine(pass);
  const std::size_t n = frame.iodine->GetLargestPossibleRegion().GetNumberOfPixels();
  std::vector<std::pair<std::string, StackType::Pointer>> inputs;
  for (unsigned m = 0; m < pass.stacks.size(); ++m)
  {
    inputs.emplace_back(vessels.Materials()[m], pass.stacks[m]);
  }
  if (labels)
  {
    frame.depth = pass.filter->GetFirstHitDepthOutput();
    frame.labels = pass.filter->GetFirstHitCylinderOutput();
    frame.depth->DisconnectPipeline();
    frame.labels->DisconnectPipeline();
    frame.vesselLabels = frame.labels;
  }
  if (devices != nullptr && !devices->Cylinders().empty())
  {
    // The devices, laid over the vessels: projected on their own and added, material by material,
    // so that a wire inside a vessel is not taken out by the vessel's priority.
    const ScenePass over = Project(*devices, m_Geometry, m_Projector, labels, m_Parameters.workUnits);
    for (unsigned m = 0; m < over.stacks.size(); ++m)
    {
      inputs.emplace_back(devices->Materials()[m], over.stacks[m]);
    }
    if (labels)
    {
      // Where a device is the nearer first hit, the pixel is the device's: its cylinders follow the
      // vessels' (index + number of vessel cylinders). The vessel labels stay in vesselLabels.
      const auto * deviceDepth = over.filter->GetFirstHitDepthOutput()->GetBufferPointer();
      const auto * deviceLabel = over.filter->GetFirstHitCylinderOutput()->GetBufferPointer();
      auto merged = LabelStackType::New();
      merged->CopyInformation(frame.labels);
      merged->SetRegions(frame.labels->GetLargestPossibleRegion());
      merged->Allocate();
      auto depth = StackType::New();
      depth->CopyInformation(frame.depth);
      depth->SetRegions(frame.depth->GetLargestPossibleRegion());
      depth->Allocate();
      const auto offset = static_cast<std::int32_t>(vessels.Cylinders().size());
      for (std::size_t i = 0; i < n; ++i)
      {
        const std::int32_t vessel = frame.labels->GetBufferPointer()[i];
        const bool device = deviceLabel[i] >= 0 && (vessel < 0 || deviceDepth[i] < frame.depth->GetBufferPointer()[i]);
        merged->GetBufferPointer()[i] = device ? offset + deviceLabel[i] : vessel;
        depth->GetBufferPointer()[i] = device ? deviceDepth[i] : frame.depth->GetBufferPointer()[i];
      }
      frame.labels = merged;
      frame.depth = depth;
    }
  }

  if (unlabelled != nullptr && !unlabelled->Cylinders().empty())
  {
    const ScenePass beside = Project(*unlabelled, m_Geometry, m_Projector, false, m_Parameters.workUnits);
    for (unsigned m = 0; m < beside.stacks.size(); ++m)
    {
      inputs.emplace_back(unlabelled->Materials()[m], beside.stacks[m]);
    }
  }

  // Soft tissue: the phantom's plus the slab (water, ρ = 1: 0.1 g/cm² per mm); bone: the phantom's.
  const auto like = [&](float value)
  {
    auto image = StackType::New();
    image->CopyInformation(frame.iodine);
    image->SetRegions(frame.iodine->GetLargestPossibleRegion());
    image->Allocate();
    image->FillBuffer(value);
    return image;
  };
  const StackType::Pointer soft = like(static_cast<float>(0.1 * m_Parameters.waterSlabMm));
  const StackType::Pointer bone = m_Anatomy.empty() ? like(0.0f) : m_Anatomy[1];
  if (!m_Anatomy.empty())
  {
    float * t = soft->GetBufferPointer();
    const float * s = m_Anatomy[0]->GetBufferPointer();
    const std::size_t n = soft->GetLargestPossibleRegion().GetNumberOfPixels();
    for (std::size_t i = 0; i < n; ++i)
    {
      t[i] += s[i];
    }
  }
  auto physics = PolychromaticTransmissionImageFilter<StackType>::New();
  physics->SetSpectrum(m_Spectrum);
  physics->SetDetectorResponse(m_Parameters.response);
  physics->SetMaterialInput(0, frame.iodine, Material::Iodine);
  physics->SetMaterialInput(1, soft, Material::SoftTissue);
  physics->SetMaterialInput(2, bone, Material::CorticalBone);
  for (unsigned m = 0; m < inputs.size(); ++m)
  {
    physics->SetMaterialInput(3 + m, inputs[m].second, inputs[m].first);
  }
  if (m_Parameters.workUnits > 0)
  {
    physics->SetNumberOfWorkUnits(m_Parameters.workUnits);
  }
  physics->Update();
  frame.transmission = physics->GetOutput();
  frame.transmission->DisconnectPipeline();
  return frame;
}

double
AngiogramRenderer::PhotonsPerPixel(const Frame & frame, unsigned view) const
{
  if (!m_Parameters.noise || m_Parameters.detectorQuanta == 0)
  {
    return 0;
  }
  const auto size = frame.transmission->GetLargestPossibleRegion().GetSize();
  const std::size_t n = size[0] * size[1];
  const float * t = frame.transmission->GetBufferPointer() + view * n;
  std::vector<float> values(t, t + n);
  std::nth_element(values.begin(), values.begin() + n / 2, values.end());
  const double median = std::max(1e-12, static_cast<double>(values[n / 2]));
  return m_Parameters.detectorQuanta / median;
}

AngiogramRenderer::ExposedView
AngiogramRenderer::Expose(const Frame & frame, unsigned view, const DisplaySettings & settings) const
{
  ExposedView exposed;
  exposed.photonsPerPixel = settings.photonsPerPixel < 0 ? PhotonsPerPixel(frame, view) : settings.photonsPerPixel;
  auto transmission = ExtractView<float>(frame.transmission.GetPointer(), view);
  ApplyCollimation(transmission, m_Parameters.field);
  exposed.signal = ExpectedDetectorSignal(transmission, m_Parameters.detector, m_Parameters.workUnits);
  exposed.vignettingGain = VignettingGain(exposed.signal, m_Parameters.field);
  return exposed;
}

AngiogramRenderer::DisplayedView
AngiogramRenderer::Display(const Frame & frame,
                           unsigned view,
                           std::uint32_t seed,
                           const DisplaySettings & settings) const
{
  return Display(Expose(frame, view, settings), seed, settings);
}

AngiogramRenderer::DisplayedView
AngiogramRenderer::Display(const ExposedView & exposed, std::uint32_t seed, const DisplaySettings & settings) const
{
  const double photonsPerPixel = exposed.photonsPerPixel;
  // The scatter is in the exposed signal already.
  DetectorParameters detector = m_Parameters.detector;
  detector.scatterFraction = 0;
  detector.photonsPerPixel = m_Parameters.noise ? photonsPerPixel : 0;
  if (!m_Parameters.noise)
  {
    detector.electronicNoise = 0;
  }
  detector.seed = seed;
  auto detect = DetectorImageFilter::New();
  detect->SetInput(exposed.signal);
  detect->SetParameters(detector);
  if (m_Parameters.workUnits > 0)
  {
    detect->SetNumberOfWorkUnits(m_Parameters.workUnits);
  }
  detect->Update();
  itk::Image<float, 2>::Pointer detected = detect->GetOutput();
  detected->DisconnectPipeline();
  ApplyGain(detected, exposed.vignettingGain);
  DisplayedView out;
  out.photonsPerPixel = photonsPerPixel;
  const auto show = [&](auto display)
  {
    display->SetInput(detected);
    display->SetBlackPercentile(m_Parameters.blackPercentile);
    display->SetWhitePercentile(m_Parameters.whitePercentile);
    display->SetGamma(m_Parameters.gamma);
    display->SetOutputMinimum(m_Parameters.displayMinimum);
    display->SetOutputMaximum(m_Parameters.displayMaximum);
    display->SetEdgeEnhancement(m_Parameters.edgeEnhancement);
    display->SetEdgeEnhancementSigmaMm(m_Parameters.edgeEnhancementSigmaMm);
    if (settings.window)
    {
      display->UseFixedWindowOn();
      display->SetBlackLevel((*settings.window)[0]);
      display->SetWhiteLevel((*settings.window)[1]);
    }
    if (m_Parameters.workUnits > 0)
    {
      display->SetNumberOfWorkUnits(m_Parameters.workUnits);
    }
    display->Update();
    out.window = { { display->GetAppliedBlackLevel(), display->GetAppliedWhiteLevel() } };
    // Held by a smart pointer before the filter goes: DisconnectPipeline leaves the caller the owner.
    typename std::remove_pointer_t<decltype(display->GetOutput())>::Pointer image = display->GetOutput();
    image->DisconnectPipeline();
    ApplyExportMask(image.GetPointer(), m_Parameters.exportMask);
    return image;
  };
  if (m_Parameters.displayBits == 16)
  {
    out.image16 = show(XADisplay16ImageFilter::New());
  }
  else
  {
    out.image = show(XADisplay8ImageFilter::New());
  }
  return out;
}

} // namespace vdrr
