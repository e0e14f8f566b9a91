#ifndef vdrrAngiogramRun_h
#define vdrrAngiogramRun_h

#include "vdrrAngiogramOptions.h"

#include <filesystem>
#include <functional>

namespace vdrr
{

struct AngiogramRunSummary
{
  unsigned frames = 0;
  unsigned views = 0;
};

/** Render a still frame (settings.sequence.frames == 0: the tree full at settings.concentration) or a
 * run of frames (the bolus along the tree, the heart moving if asked) of `vessels` from every view
 * (AngiogramSequenceRenderer::RenderStreaming, which also holds a run's exposure and window), and
 * write everything into `directory` (AngiogramFileNames, frames prefixed `frame-NNN-`, with
 * `views.json`, `settings.json` and, for a run, `frames.csv`). Frames are staged as they are
 * rendered, so a run's memory does not grow with its length; all files appear together, and a
 * failure leaves none. Then the frames an earlier, longer run left in `directory` are removed
 * (RemoveStaleAngiogramFrames). μ in `vessels` is ignored: the contrast sets it. */
AngiogramRunSummary RunAngiogram(const AngiogramSettings & settings,
                                 const Scene & vessels,
                                 const ProjectionGeometry & geometry,
                                 const std::filesystem::path & directory,
                                 const std::function<void(double)> & progress = {});

} // namespace vdrr

#endif
