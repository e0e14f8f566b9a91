#ifndef vdrrQuadraticInterval_h
#define vdrrQuadraticInterval_h

#include "vdrrRayInterval.h"

#include <cmath>
#include <utility>

namespace vdrr
{

/** Where a t² + b t + c < 0: the interval between the roots, the inside of a quadric solid along a
 * ray when a > 0 (empty when there are no two distinct roots or a <= 0). The roots come from the
 * form that does not cancel (Numerical Recipes' q = −(b + sgn(b)√Δ)/2), since the rays start about
 * a metre from the quadrics they cross. */
inline RayInterval
QuadraticInterval(double a, double b, double c)
{
  const double discriminant = b * b - 4 * a * c;
  if (!(discriminant > 0) || !(a > 0))
  {
    return RayInterval { 0, 0 };
  }
  const double q = -0.5 * (b + std::copysign(std::sqrt(discriminant), b));
  double t1 = q / a;
  double t2 = q != 0 ? c / q : -t1;
  if (t1 > t2)
  {
    std::swap(t1, t2);
  }
  return RayInterval { t1, t2 };
}

} // namespace vdrr

#endif
