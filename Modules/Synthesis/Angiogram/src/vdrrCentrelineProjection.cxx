#include "vdrrCentrelineProjection.h"

#include <algorithm>
#include <cmath>

namespace vdrr
{

std::vector<ProjectedCentreline>
ProjectCentrelines(const CompiledScene & scene, const ProjectionView & view, double step)
{
  const Matrix34d P = view.ProjectionMatrix();
  // Magnification at depth w: the detector is SourceToDetectorDistance() from the source.
  const double sdd = view.SourceToDetectorDistance();
  const double spacing = view.Detector().spacing.x();
  std::vector<ProjectedCentreline> out;
  const auto & cylinders = scene.Cylinders();
  for (std::size_t c = 0; c < cylinders.size(); ++c)
  {
    const GeneralizedCylinder & cylinder = cylinders[c];
    ProjectedCentreline line;
    line.cylinder = static_cast<int>(c);
    line.name = cylinder.Name();
    for (const double z : cylinder.CentrelineDistances(step))
    {
      const Eigen::Vector3d x = cylinder.PointAtDistance(z);
      const Eigen::Vector3d h = P * x.homogeneous();
      const double r = cylinder.RadiusAtDistance(z);
      line.pixels.emplace_back(h.x() / h.z(), h.y() / h.z());
      line.points.push_back(x);
      line.distanceMm.push_back(z);
      line.radiusMm.push_back(r);
      line.radiusPixels.push_back(r * sdd / h.z() / spacing);
      line.depthMm.push_back(h.z());
    }
    out.push_back(std::move(line));
  }
  return out;
}

nlohmann::ordered_json
CentrelinesToJson(const ProjectionView & view, const std::vector<ProjectedCentreline> & centrelines)
{
  nlohmann::ordered_json j;
  j["view"] = view.Name();
  const Matrix34d P = view.ProjectionMatrix();
  j["matrix"] = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r)
  {
    j["matrix"].push_back({ P(r, 0), P(r, 1), P(r, 2), P(r, 3) });
  }
  j["segments"] = nlohmann::ordered_json::array();
  for (const auto & line : centrelines)
  {
    nlohmann::ordered_json s;
    s["id"] = line.cylinder;
    s["label"] = line.cylinder + 1;
    s["name"] = line.name;
    s["points"] = nlohmann::ordered_json::array();
    for (const auto & p : line.pixels)
    {
      s["points"].push_back({ p.x(), p.y() });
    }
    s["distance_mm"] = line.distanceMm;
    s["radius_mm"] = line.radiusMm;
    s["radius_px"] = line.radiusPixels;
    s["depth_mm"] = line.depthMm;
    j["segments"].push_back(std::move(s));
  }
  return j;
}

} // namespace vdrr
