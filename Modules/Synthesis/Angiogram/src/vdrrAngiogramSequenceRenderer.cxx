#include "vdrrAngiogramSequenceRenderer.h"

#include "vdrrGuidingCatheter.h"
#include "vdrrVesselTree.h"

#include <algorithm>
#include <numeric>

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
  return settings;
}

/** The objects of `scene` the contrast fills (those that name no material), in their order. */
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

/** The frame's scene: the vessels as the contrast fills them, then the scene's own objects of a
 * material, then the catheter engaged in the (moved) vessels' root; in that order of priority. */
Scene
WithDevices(Scene vessels, const Scene & given, const AngiogramSettings & settings, int rootCylinder, double iodine)
{
  std::vector<SceneObject> devices;
  if (settings.catheter.enabled && vessels.NumberOfCylinders() > 0)
  {
    devices = GuidingCatheter(vessels, rootCylinder, settings.catheter, iodine);
  }
  for (const SceneObject & object : given.objects)
  {
    if (object.material)
    {
      vessels.objects.push_back(object);
    }
  }
  vessels.objects.insert(vessels.objects.end(), devices.begin(), devices.end());
  return vessels;
}

/** View `v`'s labels from the first-hit stacks: mask, label map, depth and projected centrelines. */
AngiogramViewLabels
ViewLabels(const AngiogramRenderer::Frame & frame,
           unsigned v,
           const CompiledScene & vessels,
           const ProjectionGeometry & geometry)
{
  using MaskType = itk::Image<unsigned char, 2>;
  using LabelType = itk::Image<unsigned short, 2>;
  const auto cylinders = ExtractView<std::int32_t>(frame.labels.GetPointer(), v);
  AngiogramViewLabels out;
  out.mask = MaskType::New();
  out.labels = LabelType::New();
  for (itk::ImageBase<2> * image :
       { static_cast<itk::ImageBase<2> *>(out.mask), static_cast<itk::ImageBase<2> *>(out.labels) })
  {
    image->CopyInformation(cylinders);
    image->SetRegions(cylinders->GetLargestPossibleRegion());
  }
  out.mask->Allocate();
  out.labels->Allocate();
  const std::size_t n = cylinders->GetLargestPossibleRegion().GetNumberOfPixels();
  const std::int32_t * c = cylinders->GetBufferPointer();
  for (std::size_t i = 0; i < n; ++i)
  {
    // The mask is the vessels': a device's pixels keep their own label value but are not vessel.
    out.mask->GetBufferPointer()[i] = c[i] >= 0 && vessels.CylinderMaterial()[c[i]] < 0 ? 255 : 0;
    // Cylinder index + 1; a 16-bit PNG holds 65534 cylinders, far more than any tree has.
    out.labels->GetBufferPointer()[i] =
      static_cast<unsigned short>(c[i] >= 0 ? std::min<std::int32_t>(c[i] + 1, 65535) : 0);
  }
  out.depth = ExtractView<float>(frame.depth.GetPointer(), v);
  out.centrelines = ProjectCentrelines(vessels, geometry.View(v));
  return out;
}

} // namespace

AngiogramSequenceRenderer::AngiogramSequenceRenderer(const AngiogramSettings & settings,
                                                     const ProjectionGeometry & geometry,
                                                     Projector::Pointer projector)
  : m_Settings(ValidatedSequence(settings))
  , m_Renderer(settings.imaging, geometry, std::move(projector))
{
}

CompiledScene
AngiogramSequenceRenderer::FilledVessels(const Scene & vessels) const
{
  const Scene filled = FillWithContrast(ContrastFilled(vessels), m_Settings.concentration);
  int root = 0;
  if (m_Settings.catheter.enabled && filled.NumberOfCylinders() > 0)
  {
    root = RootCylinder(VesselTree(CompiledScene(filled, GeometryOptions(m_Settings))));
  }
  return CompiledScene(WithDevices(filled, vessels, m_Settings, root, m_Settings.concentration),
                       GeometryOptions(m_Settings));
}

AngiogramSequenceFrame
AngiogramSequenceRenderer::RenderFrame(const CompiledScene & vessels, double time, double contraction) const
{
  AngiogramSequenceFrame frame;
  frame.time = time;
  frame.contraction = contraction;
  frame.rendered = m_Renderer.Render(vessels, m_Settings.labels);
  const ProjectionGeometry & geometry = Geometry();
  const auto size = frame.rendered.iodine->GetLargestPossibleRegion().GetSize();
  const std::size_t n = size[0] * size[1];
  for (unsigned v = 0; v < geometry.NumberOfViews(); ++v)
  {
    const float * p = frame.rendered.iodine->GetBufferPointer() + v * n;
    frame.iodineSum.push_back(std::accumulate(p, p + n, 0.0));
    if (m_Settings.labels)
    {
      frame.labels.push_back(ViewLabels(frame.rendered, v, vessels, geometry));
    }
  }
  frame.rendered.depth = nullptr;
  frame.rendered.labels = nullptr;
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
  const SceneGeometryOptions options = GeometryOptions(m_Settings);
  const Scene filled = ContrastFilled(vessels);
  const VesselTree tree { CompiledScene(filled, options) };
  const int root = RootCylinder(tree);
  for (unsigned f = 0; f < run.frames; ++f)
  {
    const double time = run.startTime + f / run.frameRate;
    Scene scene = ApplyBolus(filled, tree, run.bolus, time, m_Settings.imaging.sectionLength);
    double contraction = 0;
    if (run.motion)
    {
      contraction = CardiacContraction(run.cardiac, time);
      scene = DeformScene(scene, contraction, run.heart, run.cardiac);
    }
    scene = WithDevices(std::move(scene), vessels, m_Settings, root, run.bolus.peakConcentration);
    sequence.frames.push_back(RenderFrame(CompiledScene(scene, options), time, contraction));
    report(0.8 * (f + 1.0) / run.frames);
  }
  for (unsigned v = 0; v < views; ++v)
  {
    AngiogramDisplaySettings held;
    held.photonsPerPixel = m_Renderer.PhotonsPerPixel(sequence.frames.front().rendered, v);
    std::size_t fullest = 0;
    for (std::size_t f = 1; f < sequence.frames.size(); ++f)
    {
      if (sequence.frames[f].iodineSum[v] > sequence.frames[fullest].iodineSum[v])
      {
        fullest = f;
      }
    }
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

} // namespace vdrr
