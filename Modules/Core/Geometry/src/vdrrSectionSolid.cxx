#include "vdrrSectionSolid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vdrr
{

namespace
{
/** Largest in-plane distance from the centre of an end face to its boundary (Documentation/Method.md §5).
 *
 * The face is the cut of the cone by the end plane, tilted by θ from the chord axis. A face point at
 * in-plane distance s has axial coordinate |w| <= s·sinθ and axis offset >= s·cosθ; it is inside the
 * cone only if s·cosθ <= r + |k|·s·sinθ, with k the radius slope. Hence s <= r / (cosθ − |k| sinθ),
 * which is the paper's r/cosθ when the radius is constant. A non-positive denominator means an
 * unbounded face (a section far too long for its bend and taper): reported as infinite. */
double
FaceExtent(double r, double cosTheta, double slope)
{
  const double sinTheta = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
  const double denominator = cosTheta - std::abs(slope) * sinTheta;
  if (!(denominator > 1e-3))
  {
    return std::numeric_limits<double>::infinity();
  }
  return r / denominator;
}

/** Box of a disc with unit normal n and radius s: h = s·(√(1−nx²), √(1−ny²), √(1−nz²)). */
Eigen::Vector3d
DiscHalfExtent(const Eigen::Vector3d & n, double s)
{
  return s * (Eigen::Vector3d::Ones() - n.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
}
} // namespace

double
SectionSolid::AxisOffsetBound() const
{
  const double slope = (r2 - r1) / chord;
  return std::max(FaceExtent(r1, std::abs(n1.dot(axis)), slope), FaceExtent(r2, std::abs(n2.dot(axis)), slope));
}

Eigen::AlignedBox3d
SectionSolid::Bounds() const
{
  const double slope = (r2 - r1) / chord;
  const double s1 = FaceExtent(r1, std::abs(n1.dot(axis)), slope);
  const double s2 = FaceExtent(r2, std::abs(n2.dot(axis)), slope);
  // Round-off margin: relative to the scale of the coordinates.
  const double margin = 1e-9 * (1 + p1.cwiseAbs().maxCoeff() + p2.cwiseAbs().maxCoeff() + r1 + r2);
  const Eigen::Vector3d h1 = DiscHalfExtent(n1, s1).array() + margin;
  const Eigen::Vector3d h2 = DiscHalfExtent(n2, s2).array() + margin;
  Eigen::AlignedBox3d box(p1 - h1, p1 + h1);
  box.extend(Eigen::AlignedBox3d(p2 - h2, p2 + h2));
  return box;
}

} // namespace vdrr
