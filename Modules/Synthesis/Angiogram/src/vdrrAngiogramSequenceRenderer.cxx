#include "vdrrAngiogramSequenceRenderer.h"

#include "vdrrAngiogramSettingsKeys.h"
#include "vdrrAorticReflux.h"
#include "vdrrContrastBolus.h"
#include "vdrrContrastMixing.h"
#include "vdrrCoronarySegments.h"
#include "vdrrGuidewire.h"
#include "vdrrGuidingCatheter.h"
#include "vdrrVesselTree.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <optional>

namespace vdrr
{

namespace
{

SceneGeometryOptions
GeometryOptions(const AngiogramSettings & settings)
{
  SceneGeometryOptions options;
  options.sectionLength = settings.imaging.sectionLength;
  return options;
}

/** Checks the sequence before the renderer is made (and the anatomy projected). */
const AngiogramSettings &
ValidatedSequence(const AngiogramSettings & settings)
{
  settings.sequence.Validate();
  RequireAngiogramSetting("mask_min_iodine_mg_per_cm2", settings.maskMinIodine);
  return settings;
}

/** The objects of `scene` the contrast fills (those that name no material), in their order, and its
 * lesions. */
Scene
ContrastFilled(const Scene & scene)
{
  Scene vessels;
  for (const SceneObject & object : scene.objects)
  {
    if (!object.material)
    {
      vessels.objects.push_back(object);
    }
  }
  vessels.lesions = scene.lesions;
  return vessels;
}

/** The first root of the tree: the cylinder the catheter engages. */
int
RootCylinder(const VesselTree & tree)
{
  for (const VesselBranch & branch : tree.Branches())
  {
    if (branch.parent < 0)
    {
      return branch.cylinder;
    }
  }
  return 0;
}

/** Whether the settings put a device in the vessels (for which the tree must be known). */
bool
AnyDevice(const AngiogramSettings & settings)
{
  return settings.catheter.enabled || settings.guidewire.enabled;
}

/** A frame's scene: the vessels as the contrast fills them with the scene's own objects of a
 * material after them (in the file's order of priority), and the devices the settings ask for,
 * on the (moved) vessels: the guidewire down the longest path, the catheter engaged in the root
 * (its lumen at `iodine` mg/ml) and the contrast refluxing into the aortic root beside it (at
 * `rootIodine`, what reaches the ostium now). `tree` is the vessels' before they moved (the same
 * cylinders); none, no devices. */
AngiogramFrameScene
FrameScene(Scene vessels,
           const Scene & given,
           const AngiogramSettings & settings,
           const VesselTree * tree,
           double iodine,
           double rootIodine)
{
  Scene devices;
  Scene reflux;
  if (tree != nullptr && vessels.NumberOfCylinders() > 0)
  {
    if (settings.guidewire.enabled)
    {
      devices.objects = Guidewire(vessels, *tree, settings.guidewire);
    }
    if (settings.catheter.enabled)
    {
      const std::vector<SceneObject> catheter =
        GuidingCatheter(vessels, RootCylinder(*tree), settings.catheter, iodine);
      devices.objects.insert(devices.objects.end(), catheter.begin(), catheter.end());
      reflux.objects = AorticReflux(vessels, RootCylinder(*tree), settings.catheter.reflux, rootIodine);
    }
  }
  for (const SceneObject & object : given.objects)
  {
    if (object.material)
    {
      vessels.objects.push_back(object);
    }
  }
  AngiogramFrameScene scene { CompiledScene(vessels, GeometryOptions(settings)), std::nullopt, std::nullopt };
  if (!devices.objects.empty())
  {
    scene.devices.emplace(devices, GeometryOptions(settings));
  }
  if (!reflux.objects.empty())
  {
    scene.reflux.emplace(reflux, GeometryOptions(settings));
  }
  return scene;
}

/** View `v`'s labels from the first-hit stacks: mask, label map, depth and projected centrelines.
 * The mask and the segment map keep the pixels whose iodine reaches `minIodine` (g/cm²). */
AngiogramViewLabels
ViewLabels(const AngiogramRenderer::Frame & frame,
           unsigned v,
           const CompiledScene & vessels,
           const ProjectionGeometry & geometry,
           double minIodine)
{
  using MaskType = itk::Image<unsigned char, 2>;
  using LabelType = itk::Image<unsigned short, 2>;
  const auto cylinders = ExtractView<std::int32_t>(frame.labels.GetPointer(), v);
  AngiogramViewLabels out;
  out.mask = MaskType::New();
  out.labels = LabelType::New();
  out.segments = MaskType::New();
  for (itk::ImageBase<2> * image : { static_cast<itk::ImageBase<2> *>(out.mask),
                                     static_cast<itk::ImageBase<2> *>(out.labels),
                                     static_cast<itk::ImageBase<2> *>(out.segments) })
  {
    image->CopyInformation(cylinders);
    image->SetRegions(cylinders->GetLargestPossibleRegion());
  }
  out.mask->Allocate();
  out.labels->Allocate();
  out.segments->Allocate();
  // Segment id of each vessel cylinder (devices are numbered after them and name none).
  std::vector<unsigned char> segmentOf;
  for (const GeneralizedCylinder & cylinder : vessels.Cylinders())
  {
    segmentOf.push_back(
      static_cast<unsigned char>(cylinder.Segment().empty() ? 0 : CoronarySegmentId(cylinder.Segment()).value_or(0)));
  }
  const std::size_t n = cylinders->GetLargestPossibleRegion().GetNumberOfPixels();
  const std::int32_t * c = cylinders->GetBufferPointer();
  const auto vesselHits = ExtractView<std::int32_t>(frame.vesselLabels.GetPointer(), v);
  const std::int32_t * h = vesselHits->GetBufferPointer();
  const float * iodine = frame.iodine->GetBufferPointer() + static_cast<std::size_t>(v) * n;
  for (std::size_t i = 0; i < n; ++i)
  {
    const bool seen = minIodine <= 0 || iodine[i] >= minIodine;
    // The mask is the vessels', whatever device lies in front (a device's pixels carry its own
    // label); objects of the scene's own with a material are not vessel either.
    out.mask->GetBufferPointer()[i] = seen && h[i] >= 0 && vessels.CylinderMaterial()[h[i]] < 0 ? 255 : 0;
    // Cylinder index + 1; a 16-bit PNG holds 65534 cylinders, far more than any tree has.
    out.labels->GetBufferPointer()[i] =
      static_cast<unsigned short>(c[i] >= 0 ? std::min<std::int32_t>(c[i] + 1, 65535) : 0);
    out.segments->GetBufferPointer()[i] =
      seen && c[i] >= 0 && static_cast<std::size_t>(c[i]) < segmentOf.size() ? segmentOf[c[i]] : 0;
  }
  out.depth = ExtractView<float>(frame.depth.GetPointer(), v);
  out.centrelines = ProjectCentrelines(vessels, geometry.View(v));
  out.lesions = ProjectLesions(vessels, geometry.View(v));
  return out;
}

/** The frame whose view `v` holds the most iodine (the first of equals): a run's window is its. */
std::size_t
FullestFrame(const std::vector<AngiogramSequenceFrame> & frames, unsigned v)
{
  std::size_t fullest = 0;
  for (std::size_t f = 1; f < frames.size(); ++f)
  {
    if (frames[f].iodineSum[v] > frames[fullest].iodineSum[v])
    {
      fullest = f;
    }
  }
  return fullest;
}

} // namespace

AngiogramSequenceRenderer::AngiogramSequenceRenderer(const AngiogramSettings & settings,
                                                     const ProjectionGeometry & geometry,
                                                     Projector::Pointer projector)
  : m_Settings(ValidatedSequence(settings))
  , m_Renderer(settings.imaging, geometry, std::move(projector))
{
}

AngiogramFrameScene
AngiogramSequenceRenderer::FilledVessels(const Scene & vessels) const
{
  const Scene filled = ApplyContrastMixing(
    FillWithContrast(ContrastFilled(vessels), m_Settings.concentration), m_Settings.contrastMixing, m_Settings.seed);
  std::optional<VesselTree> tree;
  if (AnyDevice(m_Settings) && filled.NumberOfCylinders() > 0)
  {
    tree.emplace(CompiledScene(filled, GeometryOptions(m_Settings)));
  }
  return FrameScene(
    filled, vessels, m_Settings, tree ? &*tree : nullptr, m_Settings.concentration, m_Settings.concentration);
}

AngiogramSequenceFrame
AngiogramSequenceRenderer::RenderFrame(const AngiogramFrameScene & scene, double time, double contraction) const
{
  AngiogramSequenceFrame frame;
  frame.time = time;
  frame.contraction = contraction;
  frame.rendered = m_Renderer.Render(scene.vessels,
                                     m_Settings.labels,
                                     scene.devices ? &*scene.devices : nullptr,
                                     scene.reflux ? &*scene.reflux : nullptr);
  const ProjectionGeometry & geometry = Geometry();
  frame.iodineSum = AngiogramRenderer::SumPerView(frame.rendered.iodine);
  for (unsigned v = 0; v < geometry.NumberOfViews(); ++v)
  {
    if (m_Settings.labels)
    {
      frame.labels.push_back(ViewLabels(frame.rendered, v, scene.vessels, geometry, m_Settings.maskMinIodine * 1e-3));
      // What the export's mask hides carries no label either (the depth map and the centrelines
      // stay the geometry's).
      const ExportMaskParameters & mask = m_Settings.imaging.exportMask;
      ClearUnderExportMask(frame.labels.back().mask.GetPointer(), mask);
      ClearUnderExportMask(frame.labels.back().labels.GetPointer(), mask);
      ClearUnderExportMask(frame.labels.back().segments.GetPointer(), mask);
    }
  }
  frame.rendered.depth = nullptr;
  frame.rendered.labels = nullptr;
  frame.rendered.vesselLabels = nullptr;
  return frame;
}

AngiogramRenderer::DisplayedView
AngiogramSequenceRenderer::Display(const AngiogramSequenceFrame & frame,
                                   unsigned view,
                                   std::uint32_t seed,
                                   const AngiogramDisplaySettings & held) const
{
  return m_Renderer.Display(frame.rendered, view, seed, held);
}

AngiogramSequence
AngiogramSequenceRenderer::Render(const Scene & vessels, const Progress & progress) const
{
  const unsigned views = static_cast<unsigned>(Geometry().NumberOfViews());
  const auto report = [&](double f)
  {
    if (progress)
    {
      progress(f);
    }
  };
  AngiogramSequence sequence;
  const SequenceParameters & run = m_Settings.sequence;
  sequence.still = run.frames == 0;
  if (sequence.still)
  {
    AngiogramSequenceFrame frame = RenderFrame(FilledVessels(vessels));
    for (unsigned v = 0; v < views; ++v)
    {
      frame.images.push_back(Display(frame, v, m_Settings.seed + v));
      sequence.held.push_back({ frame.images.back().photonsPerPixel, frame.images.back().window });
      report((v + 1.0) / views);
    }
    sequence.frames.push_back(std::move(frame));
    return sequence;
  }
  const Scene filled = ContrastFilled(vessels);
  const VesselTree tree { CompiledScene(filled, GeometryOptions(m_Settings)) };
  for (unsigned f = 0; f < run.frames; ++f)
  {
    double time = 0;
    double contraction = 0;
    const AngiogramFrameScene scene = RunFrameScene(f, filled, vessels, tree, time, contraction);
    sequence.frames.push_back(RenderFrame(scene, time, contraction));
    report(0.8 * (f + 1.0) / run.frames);
  }
  for (unsigned v = 0; v < views; ++v)
  {
    AngiogramDisplaySettings held;
    held.photonsPerPixel = m_Renderer.PhotonsPerPixel(sequence.frames.front().rendered, v);
    const std::size_t fullest = FullestFrame(sequence.frames, v);
    held.window = Display(sequence.frames[fullest], v, m_Settings.seed + 1000 * fullest + v, held).window;
    for (std::size_t f = 0; f < sequence.frames.size(); ++f)
    {
      sequence.frames[f].images.push_back(Display(sequence.frames[f], v, m_Settings.seed + 1000 * f + v, held));
    }
    sequence.held.push_back(held);
    report(0.8 + 0.2 * (v + 1.0) / views);
  }
  return sequence;
}

AngiogramFrameScene
AngiogramSequenceRenderer::RunFrameScene(unsigned f,
                                         const Scene & filled,
                                         const Scene & vessels,
                                         const VesselTree & tree,
                                         double & time,
                                         double & contraction) const
{
  const SequenceParameters & run = m_Settings.sequence;
  time = run.startTime + f / run.frameRate;
  Scene scene = ApplyContrastMixing(ApplyBolus(filled, tree, run.bolus, time, m_Settings.imaging.sectionLength),
                                    m_Settings.contrastMixing,
                                    m_Settings.seed);
  contraction = 0;
  if (run.motion)
  {
    contraction = CardiacContraction(run.cardiac, time);
    scene = DeformScene(scene, contraction, run.heart, run.cardiac);
  }
  // The reflux follows the injection: the concentration arriving at the ostium at this time.
  return FrameScene(
    std::move(scene), vessels, m_Settings, &tree, run.bolus.peakConcentration, BolusConcentration(run.bolus, 0, time));
}

AngiogramSequence
AngiogramSequenceRenderer::RenderStreaming(const Scene & vessels,
                                           const FrameSink & sink,
                                           const Progress & progress) const
{
  const auto report = [&](double f)
  {
    if (progress)
    {
      progress(f);
    }
  };
  const SequenceParameters & run = m_Settings.sequence;
  const unsigned views = static_cast<unsigned>(Geometry().NumberOfViews());
  if (run.frames == 0)
  {
    AngiogramSequence still = Render(vessels, progress);
    AngiogramSequenceFrame frame = std::move(still.frames.front());
    still.frames.front() = AngiogramSequenceFrame { frame.time, frame.contraction, {}, frame.iodineSum, {}, {} };
    sink(0, std::move(frame));
    return still;
  }
  const Scene filled = ContrastFilled(vessels);
  const VesselTree tree { CompiledScene(filled, GeometryOptions(m_Settings)) };
  AngiogramSequence sequence;
  sequence.still = false;
  // Every frame's iodine first (the summary frames returned), and where each view's window comes from.
  for (unsigned f = 0; f < run.frames; ++f)
  {
    double time = 0;
    double contraction = 0;
    const AngiogramFrameScene scene = RunFrameScene(f, filled, vessels, tree, time, contraction);
    sequence.frames.push_back(
      AngiogramSequenceFrame { time, contraction, {}, m_Renderer.IodineSums(scene.vessels), {}, {} });
    report(0.1 * (f + 1.0) / run.frames);
  }
  std::map<unsigned, AngiogramSequenceFrame> kept;
  const auto rendered = [&](unsigned f) -> AngiogramSequenceFrame &
  {
    auto found = kept.find(f);
    if (found == kept.end())
    {
      double time = 0;
      double contraction = 0;
      const AngiogramFrameScene scene = RunFrameScene(f, filled, vessels, tree, time, contraction);
      found = kept.emplace(f, RenderFrame(scene, time, contraction)).first;
    }
    return found->second;
  };
  for (unsigned v = 0; v < views; ++v)
  {
    AngiogramDisplaySettings held;
    held.photonsPerPixel = m_Renderer.PhotonsPerPixel(rendered(0).rendered, v);
    const auto fullest = static_cast<unsigned>(FullestFrame(sequence.frames, v));
    held.window = Display(rendered(fullest), v, m_Settings.seed + 1000 * fullest + v, held).window;
    sequence.held.push_back(held);
  }
  for (unsigned f = 0; f < run.frames; ++f)
  {
    AngiogramSequenceFrame frame = std::move(rendered(f));
    kept.erase(f);
    for (unsigned v = 0; v < views; ++v)
    {
      frame.images.push_back(Display(frame, v, m_Settings.seed + 1000 * f + v, sequence.held[v]));
    }
    sink(f, std::move(frame));
    report(0.1 + 0.9 * (f + 1.0) / run.frames);
  }
  return sequence;
}

} // namespace vdrr
