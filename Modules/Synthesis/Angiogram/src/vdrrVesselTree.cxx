#include "vdrrVesselTree.h"

#include <algorithm>
#include <limits>

namespace vdrr
{

namespace
{

struct Sampled
{
  std::vector<Eigen::Vector3d> points;
  std::vector<double> z;
  std::vector<double> radius;
};

Sampled
Sample(const GeneralizedCylinder & cylinder, double step)
{
  Sampled s;
  const double length = cylinder.Length();
  const auto n = static_cast<std::size_t>(std::ceil(length / step));
  for (std::size_t i = 0; i <= n; ++i)
  {
    const double z = std::min(length, static_cast<double>(i) * step);
    s.points.push_back(cylinder.GetTrajectory().Evaluate(cylinder.Table().ParameterAtDistance(z)));
    s.z.push_back(z);
    s.radius.push_back(cylinder.RadiusAtDistance(z));
  }
  return s;
}

} // namespace

VesselTree::VesselTree(const CompiledScene & scene, double step)
{
  const auto & cylinders = scene.Cylinders();
  std::vector<Sampled> samples;
  samples.reserve(cylinders.size());
  for (const auto & c : cylinders)
  {
    samples.push_back(Sample(c, step));
  }
  m_Branches.resize(cylinders.size());
  for (std::size_t c = 0; c < cylinders.size(); ++c)
  {
    VesselBranch & branch = m_Branches[c];
    branch.cylinder = static_cast<int>(c);
    branch.length = cylinders[c].Length();
    const Eigen::Vector3d start = samples[c].points.front();
    // The nearest centreline point of an earlier cylinder of the same object whose lumen holds the
    // start, measured relative to the lumen's radius there so that a thin sibling passing close by
    // does not win over the wide parent the child really leaves.
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t p = 0; p < c; ++p)
    {
      if (scene.CylinderObject()[p] != scene.CylinderObject()[c])
      {
        continue;
      }
      const Sampled & s = samples[p];
      for (std::size_t i = 0; i < s.points.size(); ++i)
      {
        const double r = s.radius[i];
        const double d = (s.points[i] - start).norm();
        if (r > 0 && d <= r + 0.5 * step && d / r < best)
        {
          best = d / r;
          branch.parent = static_cast<int>(p);
          branch.junctionDistance = s.z[i];
        }
      }
    }
    // Parents come earlier, so their distance is known already.
    branch.distanceFromRoot =
      branch.parent < 0 ? 0 : m_Branches[branch.parent].distanceFromRoot + branch.junctionDistance;
  }
}

double
VesselTree::MaximumDistance() const
{
  double d = 0;
  for (const auto & b : m_Branches)
  {
    d = std::max(d, b.distanceFromRoot + b.length);
  }
  return d;
}

} // namespace vdrr
