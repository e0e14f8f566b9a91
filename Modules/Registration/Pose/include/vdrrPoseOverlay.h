#ifndef vdrrPoseOverlay_h
#define vdrrPoseOverlay_h

// What a user looks at to judge a registration: the frame with the tree's projected centrelines
// drawn over it, where the tree started and where it ended.

#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionGeometry.h"

#include <opencv2/core.hpp>

namespace vdrr
{

/** The frame (one channel, 8 or 16 bits) as 8-bit colour with the centrelines of `before` in red
 * and of `after` in green, anti-aliased, projected through `view` (whose detector is the frame's
 * size). `before` may be null. */
cv::Mat DrawPoseOverlay(const cv::Mat & frame,
                        const ProjectionView & view,
                        const CompiledScene * before,
                        const CompiledScene & after);

} // namespace vdrr

#endif
