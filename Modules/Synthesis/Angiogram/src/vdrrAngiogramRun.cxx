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
  // Each frame goes to disk, under its temporary name, as soon as it is displayed: a run of any
  // length holds a few frames in memory. The names are committed together at the end.
  StagedOutputs outputs;
  const bool still = settings.sequence.frames == 0;
  const AngiogramSequence sequence = pipeline.RenderStreaming(
    vessels,
    [&](unsigned f, AngiogramSequenceFrame && frame)
    { StageAngiogramFrame(outputs, directory, AngiogramFrameFileNames(still, f), frame, geometry); },
    progress);
  StageAngiogramSequenceFiles(outputs, directory, sequence, settings, geometry);
  outputs.Commit();
  RemoveStaleAngiogramFrames(directory, settings.sequence.frames);
  AngiogramRunSummary summary;
  summary.frames = static_cast<unsigned>(sequence.frames.size());
  summary.views = static_cast<unsigned>(geometry.NumberOfViews());
  return summary;
}

} // namespace vdrr
