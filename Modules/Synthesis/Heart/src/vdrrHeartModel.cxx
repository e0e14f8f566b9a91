#include "vdrrHeartModel.h"

#include "vdrrValueRange.h"

#include <cmath>
#include <sstream>

namespace vdrr
{

namespace
{

/** The anterior direction in LPS. */
const Eigen::Vector3d Anterior(0, -1, 0);

std::string
Vector(const Eigen::Vector3d & v)
{
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

} // namespace

Eigen::Matrix3d
HeartModel::Axes() const
{
  const Eigen::Vector3d e0 = longAxis.normalized();
  const Eigen::Vector3d front = (Anterior - Anterior.dot(e0) * e0).normalized();
  Eigen::Matrix3d axes;
  axes.col(0) = e0;
  axes.col(1) = front;
  axes.col(2) = front.cross(e0);
  return axes;
}

void
HeartModel::Validate(const std::string & field) const
{
  if (!centre.allFinite())
  {
    throw InputError("", field + ".centre", "expected a finite point, got " + Vector(centre));
  }
  // Within about 0.6° of ±y the anterior direction cannot be made perpendicular to the long axis.
  if (!longAxis.allFinite() || !(longAxis.norm() > 0) || !(std::abs(longAxis.normalized().dot(Anterior)) < 0.99995))
  {
    throw InputError("",
                     field + ".long_axis",
                     "expected a non-zero direction not along the antero-posterior axis, got " + Vector(longAxis));
  }
  RequireEachInRange(field + ".semi_axes", semiAxes, ValueRange::Above(0), "a length", "mm");
}

} // namespace vdrr
