#ifndef vdrrSceneTransform_h
#define vdrrSceneTransform_h

// Moving a whole tree: real trees arrive in their scanner's or atlas's coordinates, often far from
// the C-arm's isocentre, where no view sees them. `--centre` and `--translate` use these, and
// registration (vdrr-register) writes the tree it found moved by SimilarityTransformedScene.

#include "vdrrScene.h"

#include "vdrrEigen.h"

namespace vdrr
{

/** The scene moved by `offset` mm: every trajectory point (Hermite end points, centreline points)
 * shifted; tangents, radii, sections and μ unchanged. */
Scene TranslatedScene(const Scene & scene, const Eigen::Vector3d & offset);

/** The scale s of a similarity M (upper 3×3 block s·R, R a rotation, s > 0, within 1e-6; last row
 * 0 0 0 1; finite entries): the one check of what a pose may be, for moving scenes, reading and
 * writing poses. Throws std::invalid_argument saying what is wrong otherwise. */
double SimilarityScale(const Eigen::Matrix4d & similarity);

/** The scene moved by the similarity x ↦ M·x (M's upper 3×3 block s·R, R a rotation, s > 0; last
 * row 0 0 0 1): trajectory points moved, Hermite tangents turned and scaled by s, radii (profile
 * knots and per-point radii) scaled by s; μ, sections' ratios and the order of every point as they
 * were. An elliptical section's angle is corrected for the frame's seed (a coordinate axis, see
 * RotationMinimizingNormals), so its major axis turns with the curve. Throws std::invalid_argument naming the problem
 * unless M is such a similarity (within 1e-6) with finite entries. */
Scene SimilarityTransformedScene(const Scene & scene, const Eigen::Matrix4d & similarity);

/** The centre of the scene's bounding box, vessel walls included (the sections' bounds at the
 * default section length). Throws std::invalid_argument for a scene without cylinders. */
Eigen::Vector3d SceneCentre(const Scene & scene);

} // namespace vdrr

#endif
