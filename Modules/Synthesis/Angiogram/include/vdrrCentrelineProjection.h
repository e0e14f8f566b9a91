#ifndef vdrrCentrelineProjection_h
#define vdrrCentrelineProjection_h

#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionGeometry.h"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vdrr
{

/** One cylinder's centreline as a view sees it: a 2-D polyline in continuous pixel indices (column,
 * row; pixel centres at integers, as ProjectionView::ProjectionMatrix gives them). */
struct ProjectedCentreline
{
  int cylinder = -1; ///< index into CompiledScene::Cylinders(), the label-map id − 1
  std::string name;
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> points; ///< the 3-D centreline points, world mm
  std::vector<double> distanceMm;      ///< along the 3-D curve
  std::vector<double> radiusMm;        ///< lumen radius (semi-major) there
  std::vector<double> radiusPixels;    ///< radiusMm magnified onto the detector, in pixels along u
  std::vector<double> depthMm;         ///< distance from the source along the viewing direction
};

/** The centrelines of every cylinder of a compiled scene, sampled every `step` mm of arc length
 * (and at both ends), projected through `view`. */
std::vector<ProjectedCentreline> ProjectCentrelines(const CompiledScene & scene,
                                                    const ProjectionView & view,
                                                    double step = 0.5);

/** JSON of one view's centrelines with its 3×4 projection matrix:
 * `{"view": name, "matrix": [[..4..] ×3], "segments": [{"id", "label", "name", "points": [[i,j]...],
 * "distance_mm", "radius_mm", "radius_px", "depth_mm"}]}` (label = cylinder index + 1, as in the
 * label map). */
nlohmann::ordered_json CentrelinesToJson(const ProjectionView & view,
                                         const std::vector<ProjectedCentreline> & centrelines);

} // namespace vdrr

#endif
