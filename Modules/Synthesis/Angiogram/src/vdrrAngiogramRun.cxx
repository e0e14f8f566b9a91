#include "vdrrAngiogramRun.h"

#include "vdrrAngiogramOutputs.h"
#include "vdrrVesselTree.h"
#include "vdrrViewsJson.h"

#include <cstdio>
#include <numeric>
#include <sstream>

namespace vdrr
{

namespace
{

std::string
FramePrefix(unsigned frame)
{
  char text[32];
  std::snprintf(text, sizeof(text), "frame-%03u-", frame);
  return text;
}

double
TotalIodine(const AngiogramRenderer::Frame & frame, unsigned view)
{
  const auto size = frame.iodine->GetLargestPossibleRegion().GetSize();
  const std::size_t n = size[0] * size[1];
  const float * p = frame.iodine->GetBufferPointer() + view * n;
  return std::accumulate(p, p + n, 0.0);
}

} // namespace

AngiogramRunSummary
RunAngiogram(const AngiogramSettings & settings,
             const Scene & vessels,
             const ProjectionGeometry & geometry,
             const std::filesystem::path & directory,
             const std::function<void(double)> & progress)
{
  settings.sequence.Validate();
  const AngiogramRenderer renderer(settings.imaging, geometry);
  SceneGeometryOptions geometryOptions;
  geometryOptions.sectionLength = settings.imaging.sectionLength;
  const unsigned views = static_cast<unsigned>(geometry.NumberOfViews());
  StagedOutputs outputs;
  AngiogramRunSummary summary;
  summary.views = views;
  const auto report = [&](double f)
  {
    if (progress)
    {
      progress(f);
    }
  };

  if (settings.sequence.frames == 0)
  {
    const CompiledScene compiled(FillWithContrast(vessels, settings.concentration), geometryOptions);
    const auto frame = renderer.Render(compiled, settings.labels);
    std::vector<AngiogramRenderer::DisplayedView> images;
    for (unsigned v = 0; v < views; ++v)
    {
      images.push_back(renderer.Display(frame, v, settings.seed + v));
      report((v + 1.0) / views);
    }
    StageAngiogramFrame(outputs, directory, AngiogramFileNames {}, frame, images, compiled, geometry);
    summary.frames = 1;
  }
  else
  {
    const SequenceParameters & sequence = settings.sequence;
    const CompiledScene still(vessels, geometryOptions);
    const VesselTree tree(still);
    struct Rendered
    {
      AngiogramRenderer::Frame frame;
      double time = 0;
      double contraction = 0;
    };
    std::vector<Rendered> frames;
    std::ostringstream csv;
    csv << "frame,time_s,contraction,iodine_g";
    for (unsigned v = 0; v < views; ++v)
    {
      csv << ",iodine_view" << v << "_g_per_cm2_sum";
    }
    csv << '\n';
    for (unsigned f = 0; f < sequence.frames; ++f)
    {
      Rendered r;
      r.time = sequence.startTime + f / sequence.frameRate;
      Scene scene = ApplyBolus(vessels, tree, sequence.bolus, r.time, settings.imaging.sectionLength);
      if (sequence.motion)
      {
        r.contraction = CardiacContraction(sequence.cardiac, r.time);
        scene = DeformScene(scene, r.contraction, sequence.heart, sequence.cardiac);
      }
      const CompiledScene compiled(scene, geometryOptions);
      r.frame = renderer.Render(compiled, settings.labels);
      // Labels and the iodine stack are written now; the displayed images wait for the window.
      AngiogramFileNames names { FramePrefix(f) };
      StageAngiogramFrame(outputs, directory, names, r.frame, {}, compiled, geometry);
      csv << f << ',' << r.time << ',' << r.contraction;
      double total = 0;
      std::ostringstream perView;
      for (unsigned v = 0; v < views; ++v)
      {
        const double sum = TotalIodine(r.frame, v);
        total += sum;
        perView << ',' << sum;
      }
      // g of iodine seen by the first view: Σ mass thickness × pixel area (cm²) at the detector.
      const auto & detector = geometry.View(0).Detector();
      csv << ',' << TotalIodine(r.frame, 0) * detector.spacing.x() * detector.spacing.y() / 100.0 << perView.str()
          << '\n';
      frames.push_back(std::move(r));
      report(0.8 * (f + 1.0) / sequence.frames);
    }
    for (unsigned v = 0; v < views; ++v)
    {
      // Exposure from the first frame, window from the frame with most iodine in this view.
      AngiogramRenderer::DisplaySettings held;
      held.photonsPerPixel = renderer.PhotonsPerPixel(frames.front().frame, v);
      std::size_t fullest = 0;
      for (std::size_t f = 1; f < frames.size(); ++f)
      {
        if (TotalIodine(frames[f].frame, v) > TotalIodine(frames[fullest].frame, v))
        {
          fullest = f;
        }
      }
      held.window = renderer.Display(frames[fullest].frame, v, settings.seed + 1000 * fullest + v, held).window;
      for (unsigned f = 0; f < frames.size(); ++f)
      {
        AngiogramFileNames names { FramePrefix(f) };
        StageDisplayedView(outputs,
                           directory / names.Image(v),
                           renderer.Display(frames[f].frame, v, settings.seed + 1000 * f + v, held));
      }
      report(0.8 + 0.2 * (v + 1.0) / views);
    }
    outputs.StageText(directory / "frames.csv", csv.str());
    summary.frames = sequence.frames;
  }
  outputs.StageText(directory / "views.json", ViewsToJson(geometry).dump(2) + "\n");
  outputs.StageText(directory / "settings.json", AngiogramSettingsToJson(settings).dump(2) + "\n");
  outputs.Commit();
  return summary;
}

} // namespace vdrr
