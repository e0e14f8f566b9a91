#ifndef vdrrAorticReflux_h
#define vdrrAorticReflux_h

#include "vdrrScene.h"

#include <string>
#include <vector>

namespace vdrr
{

/** The name of the reflux cloud's objects (`aortic_reflux_core`, `_middle`, `_outer`). */
constexpr const char * AorticRefluxName = "aortic_reflux";

/** Contrast refluxing into the aortic root: an injection through a catheter engaged in a coronary
 * ostium sends part of the contrast back into the root of the aorta, where it shows as a faint
 * cloud around the catheter's tip, densest in the sinus beside the ostium and thinning up the
 * ascending aorta, with no edge a vessel would have. An annotator marks no vessel there, so it is
 * rendered beside the vessels and devices but takes no label (AngiogramRenderer::Render).
 *
 * Three nested, tear-shaped tubes along the ascending aorta from just below the aortic root
 * (AorticRoot) to 45 mm above it, widest (12, 8.5 and 5 mm) at the sinus, of material "iodine" at
 * `fraction` × 0.3, 0.6 and 1 of `iodineMgPerMl`, in priority order core first, so that a point
 * counts once, at its innermost tube's concentration: the cloud's projection rises smoothly from
 * its rim to its core. `rootCylinder` is the tree's root (VesselTree), whose first centreline point
 * is the ostium. Empty when `fraction` is 0; std::invalid_argument when there is no such cylinder. */
std::vector<SceneObject> AorticReflux(const Scene & vessels, int rootCylinder, double fraction, double iodineMgPerMl);

} // namespace vdrr

#endif
