#include "vdrrEllipsoid.h"

#include "vdrrQuadraticInterval.h"

namespace vdrr
{

Ellipsoid::Ellipsoid(const Eigen::Vector3d & centre, const Eigen::Matrix3d & axes, const Eigen::Vector3d & semiAxes)
  : m_Centre(centre)
  , m_Axes(axes)
  , m_SemiAxes(semiAxes)
{
  for (int k = 0; k < 3; ++k)
  {
    m_ToUnit.row(k) = axes.col(k).transpose() / semiAxes[k];
  }
}

RayInterval
Ellipsoid::Intersect(const Eigen::Vector3d & origin, const Eigen::Vector3d & direction) const
{
  // In the frame where the ellipsoid is the unit sphere the line stays a line: |q0 + t·qd|² = 1.
  const Eigen::Vector3d q0 = m_ToUnit * (origin - m_Centre);
  const Eigen::Vector3d qd = m_ToUnit * direction;
  return QuadraticInterval(qd.squaredNorm(), 2 * q0.dot(qd), q0.squaredNorm() - 1);
}

bool
Ellipsoid::Contains(const Eigen::Vector3d & point) const
{
  return (m_ToUnit * (point - m_Centre)).squaredNorm() <= 1;
}

Eigen::AlignedBox3d
Ellipsoid::Bounds() const
{
  // The support of x ↦ c + Σ_k a_k·s_k·e_k (|s| <= 1) along world axis i is √(Σ_k (a_k·e_k,i)²).
  const Eigen::Vector3d half = (m_Axes * m_SemiAxes.asDiagonal()).rowwise().norm();
  return Eigen::AlignedBox3d(m_Centre - half, m_Centre + half);
}

} // namespace vdrr
