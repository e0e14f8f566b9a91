#ifndef vdrrEllipsoid_h
#define vdrrEllipsoid_h

#include "vdrrEigen.h"
#include "vdrrRayInterval.h"

namespace vdrr
{

/** \class Ellipsoid
 * \brief A solid ellipsoid: centre, three orthonormal axes (the columns of `axes`) and semi-axes.
 *
 * A solid in pbrt's sense: its bounds, an inside test and the interval of a ray inside it, with
 * nothing about what renders it (density, material), so that anatomy (the thorax's lungs, heart
 * and diaphragm domes) and any later scene object share one shape. */
class Ellipsoid
{
public:
  Ellipsoid() = default;
  Ellipsoid(const Eigen::Vector3d & centre, const Eigen::Matrix3d & axes, const Eigen::Vector3d & semiAxes);

  /** Where the line origin + t·direction (direction of unit length) is inside: the roots of a
   * quadratic in t. Not clipped to t >= 0 (RayInterval::Clipped). */
  RayInterval Intersect(const Eigen::Vector3d & origin, const Eigen::Vector3d & direction) const;
  bool Contains(const Eigen::Vector3d & point) const;
  /** The smallest axis-aligned box holding the ellipsoid. */
  Eigen::AlignedBox3d Bounds() const;

  const Eigen::Vector3d & Centre() const { return m_Centre; }
  const Eigen::Matrix3d & Axes() const { return m_Axes; }
  const Eigen::Vector3d & SemiAxes() const { return m_SemiAxes; }

private:
  Eigen::Vector3d m_Centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d m_Axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d m_SemiAxes = Eigen::Vector3d::Ones();
  /** Rows are axis_k / a_k: maps p − centre to the unit-sphere frame. */
  Eigen::Matrix3d m_ToUnit = Eigen::Matrix3d::Identity();
};

} // namespace vdrr

#endif
