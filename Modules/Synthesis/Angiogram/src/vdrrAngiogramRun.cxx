#include "vdrrAngiogramRun.h"

#include "vdrrAngiogramOutputs.h"
#include "vdrrAngiogramSequenceRenderer.h"

namespace vdrr
{

AngiogramRunSummary
RunAngiogram(const AngiogramSettings & settings,
             const Scene & vessels,
             const ProjectionGeometry & geometry,
             const std::filesystem::path & directory,
             const std::function<void(double)> & progress)
{
  const AngiogramSequenceRenderer pipeline(settings, geometry);
  const AngiogramSequence sequence = pipeline.Render(vessels, progress);
  WriteAngiogramSequence(directory, sequence, settings, geometry);
  AngiogramRunSummary summary;
  summary.frames = static_cast<unsigned>(sequence.frames.size());
  summary.views = static_cast<unsigned>(geometry.NumberOfViews());
  return summary;
}

} // namespace vdrr
