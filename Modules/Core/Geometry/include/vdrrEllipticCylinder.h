#ifndef vdrrEllipticCylinder_h
#define vdrrEllipticCylinder_h

#include "vdrrEigen.h"
#include "vdrrRayInterval.h"

namespace vdrr
{

/** \class EllipticCylinder
 * \brief A solid elliptic cylinder along the z axis, capped by the planes z = zMin and z = zMax.
 *
 * A solid like Ellipsoid (bounds, inside test, ray interval, nothing about what renders it): the
 * thorax phantom's body, and any other trunk-like shape. */
class EllipticCylinder
{
public:
  EllipticCylinder() = default;
  EllipticCylinder(const Eigen::Vector2d & centreXY, const Eigen::Vector2d & semiAxes, double zMin, double zMax);

  /** Where the line origin + t·direction (direction of unit length) is inside: the side's
   * quadratic clipped to the slab between the caps. Not clipped to t >= 0. */
  RayInterval Intersect(const Eigen::Vector3d & origin, const Eigen::Vector3d & direction) const;
  bool Contains(const Eigen::Vector3d & point) const;
  /** The smallest axis-aligned box holding the cylinder. */
  Eigen::AlignedBox3d Bounds() const;

  const Eigen::Vector2d & CentreXY() const { return m_Centre; }
  const Eigen::Vector2d & SemiAxes() const { return m_SemiAxes; }
  double ZMin() const { return m_ZMin; }
  double ZMax() const { return m_ZMax; }

private:
  Eigen::Vector2d m_Centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d m_SemiAxes = Eigen::Vector2d::Ones();
  double m_ZMin = -1;
  double m_ZMax = 1;
};

} // namespace vdrr

#endif
