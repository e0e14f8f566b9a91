#ifndef vdrrSectionSolid_h
#define vdrrSectionSolid_h

#include "vdrrEigen.h"

namespace vdrr
{

/** \class SectionSolid
 * \brief The solid of one slice S_i = <p1, n1, C1, p2, n2, C2> of a generalised cylinder (Documentation/Method.md §4):
 * geometry only, apart from what renders it (vdrr::Section adds the cylinder, object, priority and
 * μ scale), as pbrt keeps a shape apart from its primitive.
 *
 * The solid is the cone about the chord axis a = (p2 - p1)/|p2 - p1| whose radius varies linearly
 * with the axial coordinate w = (x - p1)·a from r1 (w = 0) to r2 (w = |p2 - p1|), clipped by the
 * half-open slab (x - p1)·n1 >= 0 and (x - p2)·n2 < 0. Within one section the profile is
 * therefore linear in distance: the section length d is the geometric accuracy. An elliptic
 * cross-section has semi-axes (r, ratio·r) with its major axis at an angle from the frame vector
 * `normal`, itself perpendicular to a. The same solid is used by every projector: its inside test
 * here, its bounds here, and its ray interval in IntersectRaySection (vdrrRaySection.h), laid out
 * there for the exact projector's vectorised ray tests.
 */
struct SectionSolid
{
  Eigen::Vector3d p1, n1, p2, n2; ///< end centres and unit end normals (curve tangents)
  Eigen::Vector3d axis;           ///< unit chord direction a
  Eigen::Vector3d major;          ///< unit, perpendicular to axis: the ellipse's major axis
  Eigen::Vector3d minor;          ///< axis × major
  double chord = 0;               ///< |p2 - p1|
  double z1 = 0;                  ///< distance along the cylinder at p1
  double r1 = 0, r2 = 0;          ///< semi-major radius at the two ends
  double ratio = 1;               ///< semi-minor / semi-major

  /** Radius (semi-major) at axial coordinate w, linear and never negative. */
  double RadiusAt(double w) const
  {
    const double r = r1 + (r2 - r1) * (w / chord);
    return r > 0 ? r : 0;
  }

  /** The corrected interior test of Documentation/Method.md §4. */
  bool Contains(const Eigen::Vector3d & x) const
  {
    const Eigen::Vector3d d1 = x - p1;
    if (d1.dot(n1) < 0 || (x - p2).dot(n2) >= 0)
    {
      return false;
    }
    const double w = d1.dot(axis);
    const Eigen::Vector3d offset = d1 - w * axis;
    const double r = RadiusAt(w);
    if (r <= 0)
    {
      return false;
    }
    if (ratio == 1)
    {
      return offset.squaredNorm() <= r * r;
    }
    const double c = offset.dot(major);
    const double s = offset.dot(minor);
    const double b = ratio * r;
    return c * c * b * b + s * s * r * r <= r * r * b * b;
  }

  /** An upper bound on the distance from the chord axis of any point of the section: the larger
   * end-face extent (the solid is the convex hull of its two end faces). */
  double AxisOffsetBound() const;

  /** A box that provably contains the section (Documentation/Method.md §5, see the implementation). */
  Eigen::AlignedBox3d Bounds() const;
};

} // namespace vdrr

#endif
