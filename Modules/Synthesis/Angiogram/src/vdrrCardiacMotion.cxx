#include "vdrrCardiacMotion.h"

#include "vdrrAngiogramSettingsKeys.h"
#include "vdrrInputError.h"
#include <algorithm>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vdrr
{

namespace
{

constexpr double Pi = 3.14159265358979323846;

} // namespace

void
CardiacMotionParameters::Validate() const
{
  RequireAngiogramSetting("sequence.motion.heart_rate_bpm", heartRate);
  RequireAngiogramSetting("sequence.motion.systole_fraction", systoleFraction);
  RequireAngiogramSetting("sequence.motion.longitudinal_shortening", longitudinalShortening);
  RequireAngiogramSetting("sequence.motion.radial_contraction", radialContraction);
  RequireAngiogramSetting("sequence.motion.twist_deg", twistDeg);
}

double
CardiacContraction(const CardiacMotionParameters & motion, double time)
{
  const double period = 60.0 / motion.heartRate;
  double phase = std::fmod(time / period, 1.0);
  if (phase < 0)
  {
    phase += 1.0;
  }
  if (phase < motion.systoleFraction)
  {
    return 0.5 * (1.0 - std::cos(Pi * phase / motion.systoleFraction));
  }
  return 0.5 * (1.0 + std::cos(Pi * (phase - motion.systoleFraction) / (1.0 - motion.systoleFraction)));
}

Eigen::Vector3d
DeformPoint(const Eigen::Vector3d & x, double k, const HeartModel & heart, const CardiacMotionParameters & motion)
{
  const Eigen::Vector3d axis = heart.LongAxisDirection();
  const Eigen::Vector3d apex = heart.Apex();
  const Eigen::Vector3d d = x - apex;
  // Coordinates relative to the apex: l ≤ 0 toward the base along the long axis, and the radial part.
  const double l = d.dot(axis);
  const Eigen::Vector3d radial = d - l * axis;
  const double lContracted = l * (1.0 - motion.longitudinalShortening * k);
  // Torsion: the apex turns against the base, proportionally to the distance from the base.
  const double fromBase = std::clamp(1.0 + l / (2.0 * heart.semiAxes[0]), 0.0, 1.0);
  const double angle = motion.twistDeg * Pi / 180.0 * k * fromBase;
  const Eigen::Vector3d turned = Eigen::AngleAxisd(angle, axis) * radial;
  return apex + lContracted * axis + (1.0 - motion.radialContraction * k) * turned;
}

Scene
DeformScene(const Scene & scene, double k, const HeartModel & heart, const CardiacMotionParameters & motion)
{
  motion.Validate();
  if (!(k >= 0 && k <= 1))
  {
    std::ostringstream s;
    s << "DeformScene: contraction must be in [0, 1], got " << k;
    throw std::invalid_argument(s.str());
  }
  const auto deform = [&](const Eigen::Vector3d & x) { return DeformPoint(x, k, heart, motion); };
  // Tangents by central differences of the deformation, a step small against the heart and large
  // against round-off.
  const auto mapTangent = [&](const Eigen::Vector3d & x, const Eigen::Vector3d & t)
  {
    const double h = 1e-3;
    const double n = t.norm();
    if (n == 0)
    {
      return t;
    }
    const Eigen::Vector3d u = t / n;
    return Eigen::Vector3d(n * (deform(x + h * u) - deform(x - h * u)) / (2 * h));
  };
  Scene out = scene;
  for (auto & object : out.objects)
  {
    for (auto & cylinder : object.cylinders)
    {
      TrajectorySpec & t = cylinder.trajectory;
      if (t.type == TrajectorySpec::Type::Hermite)
      {
        t.t0 = mapTangent(t.p0, t.t0);
        t.t1 = mapTangent(t.p1, t.t1);
        t.p0 = deform(t.p0);
        t.p1 = deform(t.p1);
      }
      else
      {
        for (auto & p : t.points)
        {
          p = deform(p);
        }
      }
    }
  }
  return out;
}

} // namespace vdrr
