#include "vdrrGuidewire.h"

#include "vdrrDeviceTube.h"
#include "vdrrGeneralizedCylinder.h"
#include "vdrrMaterials.h"
#include "vdrrValueRange.h"

#include <algorithm>

namespace vdrr
{

void
GuidewireParameters::Validate() const
{
  RequireInRange("guidewire.diameter_mm", diameterMm, ValueRange::LeftOpen(0, 2), "a diameter", "mm");
  RequireInRange("guidewire.fill", fill, ValueRange::LeftOpen(0, 1), "a fraction", "");
  RequireInRange("guidewire.tip_length_mm", tipLengthMm, ValueRange::LeftOpen(0, 200), "a length", "mm");
}

std::vector<Eigen::Vector3d>
LongestPathCentreline(const Scene & vessels, const VesselTree & tree, double step, double endMarginMm)
{
  const std::vector<VesselBranch> & branches = tree.Branches();
  if (branches.empty())
  {
    return {};
  }
  // The farthest end from a root, then back to that root.
  const auto farthest = std::max_element(branches.begin(),
                                         branches.end(),
                                         [](const VesselBranch & a, const VesselBranch & b)
                                         { return a.distanceFromRoot + a.length < b.distanceFromRoot + b.length; });
  std::vector<int> chain;
  for (int c = farthest->cylinder; c >= 0; c = branches[c].parent)
  {
    chain.push_back(c);
  }
  std::reverse(chain.begin(), chain.end());

  std::vector<Eigen::Vector3d> points;
  for (std::size_t k = 0; k < chain.size(); ++k)
  {
    const GeneralizedCylinder cylinder(vessels.Cylinder(chain[k]), 1.0, step);
    const double end =
      k + 1 < chain.size() ? branches[chain[k + 1]].junctionDistance : std::max(0.0, cylinder.Length() - endMarginMm);
    for (double z = 0; z <= end + 1e-9; z += step)
    {
      const Eigen::Vector3d p =
        cylinder.GetTrajectory().Evaluate(cylinder.Table().ParameterAtDistance(std::min(z, end)));
      // A child starts inside its parent near the junction: skip points that would double back.
      if (points.empty() || (p - points.back()).norm() > 0.5 * step)
      {
        points.push_back(p);
      }
    }
  }
  return points;
}

std::vector<SceneObject>
Guidewire(const Scene & vessels, const VesselTree & tree, const GuidewireParameters & wire)
{
  wire.Validate();
  const std::vector<Eigen::Vector3d> path = LongestPathCentreline(vessels, tree);
  if (path.size() < 3)
  {
    return {};
  }
  // Split at tipLengthMm from the end, measured along the path; the two share the split point.
  double fromEnd = 0;
  std::size_t split = path.size() - 1;
  while (split > 1 && fromEnd < wire.tipLengthMm)
  {
    fromEnd += (path[split] - path[split - 1]).norm();
    --split;
  }
  const double radius = 0.5 * wire.diameterMm;
  return {
    DeviceTube(GuidewireName,
               Material::Iron,
               MetalMassThicknessPerMm(Material::Iron, wire.fill),
               std::vector<Eigen::Vector3d>(path.begin(), path.begin() + split + 1),
               radius),
    DeviceTube(GuidewireTipName,
               Material::Tungsten,
               MetalMassThicknessPerMm(Material::Tungsten, wire.fill),
               std::vector<Eigen::Vector3d>(path.begin() + split, path.end()),
               radius),
  };
}

} // namespace vdrr
