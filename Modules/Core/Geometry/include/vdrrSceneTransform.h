#ifndef vdrrSceneTransform_h
#define vdrrSceneTransform_h

// Moving a whole tree: real trees arrive in their scanner's or atlas's coordinates, often far from
// the C-arm's isocentre, where no view sees them. `--centre` and `--translate` use these.

#include "vdrrScene.h"

#include "vdrrEigen.h"

namespace vdrr
{

/** The scene moved by `offset` mm: every trajectory point (Hermite end points, centreline points)
 * shifted; tangents, radii, sections and μ unchanged. */
Scene TranslatedScene(const Scene & scene, const Eigen::Vector3d & offset);

/** The centre of the scene's bounding box, vessel walls included (the sections' bounds at the
 * default section length). Throws std::invalid_argument for a scene without cylinders. */
Eigen::Vector3d SceneCentre(const Scene & scene);

} // namespace vdrr

#endif
