#ifndef vdrrGeometryTestHelpers_h
#define vdrrGeometryTestHelpers_h

// Shared pieces of the Core/Geometry tests: seeded random geometry and an exact helix.

#include "vdrrGeneralizedCylinder.h"
#include "vdrrScene.h"
#include "vdrrSection.h"
#include "vdrrTrajectory.h"

#include "vdrrEigen.h"
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace vdrr
{
namespace testing
{

/** Fixed seeds, so that a failure can be replayed. */
using Rng = std::mt19937_64;

inline double
Uniform(Rng & rng, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Eigen::Vector3d
UniformInBox(Rng & rng, const Eigen::Vector3d & lo, const Eigen::Vector3d & hi)
{
  return Eigen::Vector3d(Uniform(rng, lo.x(), hi.x()), Uniform(rng, lo.y(), hi.y()), Uniform(rng, lo.z(), hi.z()));
}

inline Eigen::Vector3d
RandomUnit(Rng & rng)
{
  std::normal_distribution<double> g;
  Eigen::Vector3d v(g(rng), g(rng), g(rng));
  while (v.norm() < 1e-6)
  {
    v = Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  return v.normalized();
}

/** Two unit vectors completing n to an orthonormal basis. */
inline void
PerpendicularBasis(const Eigen::Vector3d & n, Eigen::Vector3d & e1, Eigen::Vector3d & e2)
{
  Eigen::Index least = 0;
  n.cwiseAbs().minCoeff(&least);
  e1 = (Eigen::Vector3d::Unit(least) - n(least) * n).normalized();
  e2 = n.cross(e1);
}

/** A section filled in by hand, as MakeSections would: unit end normals,
 * the chord axis, and the major axis along majorHint made perpendicular to it (any perpendicular
 * where the hint lies along the axis). */
inline Section
MakeSection(const Eigen::Vector3d & p1,
            const Eigen::Vector3d & n1,
            const Eigen::Vector3d & p2,
            const Eigen::Vector3d & n2,
            double r1,
            double r2,
            double ratio = 1,
            const Eigen::Vector3d & majorHint = Eigen::Vector3d::UnitZ())
{
  Section s;
  s.p1 = p1;
  s.n1 = n1.normalized();
  s.p2 = p2;
  s.n2 = n2.normalized();
  s.chord = (p2 - p1).norm();
  s.axis = (p2 - p1) / s.chord;
  s.r1 = r1;
  s.r2 = r2;
  s.ratio = ratio;
  Eigen::Vector3d m = majorHint - majorHint.dot(s.axis) * s.axis;
  if (m.norm() < 1e-3)
  {
    Eigen::Vector3d e2;
    PerpendicularBasis(s.axis, m, e2);
  }
  s.major = m.normalized();
  s.minor = s.axis.cross(s.major);
  return s;
}

/** A random hermite cylinder: chord 5–30 mm, end tangents within about 70 degrees of the chord and
 * 0.3–2 times its length, a tapered radius profile of 2–4 knots along distance or parameter, and a
 * circle or an ellipse of random ratio and angle. */
inline CylinderSpec
RandomHermiteCylinder(Rng & rng, const std::string & name)
{
  CylinderSpec c;
  c.name = name;
  c.trajectory.type = TrajectorySpec::Type::Hermite;
  c.trajectory.p0 = UniformInBox(rng, Eigen::Vector3d::Constant(-20), Eigen::Vector3d::Constant(20));
  const Eigen::Vector3d dir = RandomUnit(rng);
  const double length = Uniform(rng, 5, 30);
  c.trajectory.p1 = c.trajectory.p0 + length * dir;
  c.trajectory.t0 = Uniform(rng, 0.3, 2.0) * length * (dir + Uniform(rng, 0, 2.5) * RandomUnit(rng)).normalized();
  c.trajectory.t1 = Uniform(rng, 0.3, 2.0) * length * (dir + Uniform(rng, 0, 2.5) * RandomUnit(rng)).normalized();
  const int knots = std::uniform_int_distribution<int>(2, 4)(rng);
  std::vector<std::pair<double, double>> k;
  for (int i = 0; i < knots; ++i)
  {
    k.emplace_back(static_cast<double>(i) / (knots - 1), Uniform(rng, 0.3, 4.0));
  }
  c.radius = RadiusProfile(k, Uniform(rng, 0, 1) < 0.5 ? ProfileParameter::Distance : ProfileParameter::Parameter);
  if (Uniform(rng, 0, 1) < 0.5)
  {
    c.section.shape = CrossSectionSpec::Shape::Ellipse;
    c.section.ratio = Uniform(rng, 0.2, 1.0);
    c.section.angleDeg = Uniform(rng, 0, 180);
  }
  return c;
}

/** Sections of a random hermite cylinder. Random tangents can make a curve bend too sharply for its
 * section length, which MakeSections rightly rejects; such draws are redrawn and counted. */
inline std::vector<Section>
RandomCylinderSections(Rng & rng, double sectionLength, int & rejected)
{
  for (;;)
  {
    const CylinderSpec spec = RandomHermiteCylinder(rng, "random");
    try
    {
      return GeneralizedCylinder(spec, 0.02, sectionLength).MakeSections();
    }
    catch (const std::invalid_argument &)
    {
      ++rejected;
    }
  }
}

/** An exact circular helix t(u) = (R cos φ, R sin φ, c φ), φ = 2π·turns·u, whose Frenet frame and
 * torsion are known in closed form: the reference for the rotation-minimising frame. */
class HelixTrajectory : public Trajectory
{
public:
  HelixTrajectory(double radius, double pitchPerTurn, double turns)
    : m_R(radius)
    , m_C(pitchPerTurn / (2 * M_PI))
    , m_Phi(2 * M_PI * turns)
  {
  }

  Eigen::Vector3d Evaluate(double u) const override
  {
    const double p = m_Phi * u;
    return { m_R * std::cos(p), m_R * std::sin(p), m_C * p };
  }
  Eigen::Vector3d Derivative(double u) const override
  {
    const double p = m_Phi * u;
    return m_Phi * Eigen::Vector3d(-m_R * std::sin(p), m_R * std::cos(p), m_C);
  }
  /** Principal normal: towards the axis. */
  Eigen::Vector3d FrenetNormal(double u) const
  {
    const double p = m_Phi * u;
    return { -std::cos(p), -std::sin(p), 0 };
  }
  double Torsion() const { return m_C / (m_R * m_R + m_C * m_C); }
  /** Arc length per unit parameter. */
  double Speed() const { return m_Phi * std::sqrt(m_R * m_R + m_C * m_C); }

private:
  double m_R, m_C, m_Phi;
};

} // namespace testing
} // namespace vdrr

#endif
