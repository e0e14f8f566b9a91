#include "vdrrEllipticCylinder.h"

#include "vdrrQuadraticInterval.h"

#include <algorithm>
#include <limits>

namespace vdrr
{

EllipticCylinder::EllipticCylinder(const Eigen::Vector2d & centreXY,
                                   const Eigen::Vector2d & semiAxes,
                                   double zMin,
                                   double zMax)
  : m_Centre(centreXY)
  , m_SemiAxes(semiAxes)
  , m_ZMin(zMin)
  , m_ZMax(zMax)
{
}

RayInterval
EllipticCylinder::Intersect(const Eigen::Vector3d & origin, const Eigen::Vector3d & direction) const
{
  constexpr double infinity = std::numeric_limits<double>::infinity();
  RayInterval side { -infinity, infinity };
  const Eigen::Vector2d q0((origin.x() - m_Centre.x()) / m_SemiAxes.x(), (origin.y() - m_Centre.y()) / m_SemiAxes.y());
  const Eigen::Vector2d qd(direction.x() / m_SemiAxes.x(), direction.y() / m_SemiAxes.y());
  const double a = qd.squaredNorm();
  if (a > 0)
  {
    side = QuadraticInterval(a, 2 * q0.dot(qd), q0.squaredNorm() - 1);
  }
  else if (q0.squaredNorm() > 1)
  {
    return RayInterval { 0, 0 }; // parallel to the axis, outside
  }
  RayInterval slab { -infinity, infinity };
  if (direction.z() != 0)
  {
    const double t1 = (m_ZMin - origin.z()) / direction.z();
    const double t2 = (m_ZMax - origin.z()) / direction.z();
    slab = RayInterval { std::min(t1, t2), std::max(t1, t2) };
  }
  else if (origin.z() < m_ZMin || origin.z() > m_ZMax)
  {
    return RayInterval { 0, 0 };
  }
  return side.Clipped(slab.lo, slab.hi);
}

bool
EllipticCylinder::Contains(const Eigen::Vector3d & point) const
{
  const double x = (point.x() - m_Centre.x()) / m_SemiAxes.x();
  const double y = (point.y() - m_Centre.y()) / m_SemiAxes.y();
  return x * x + y * y <= 1 && point.z() >= m_ZMin && point.z() <= m_ZMax;
}

Eigen::AlignedBox3d
EllipticCylinder::Bounds() const
{
  return Eigen::AlignedBox3d(Eigen::Vector3d(m_Centre.x() - m_SemiAxes.x(), m_Centre.y() - m_SemiAxes.y(), m_ZMin),
                             Eigen::Vector3d(m_Centre.x() + m_SemiAxes.x(), m_Centre.y() + m_SemiAxes.y(), m_ZMax));
}

} // namespace vdrr
