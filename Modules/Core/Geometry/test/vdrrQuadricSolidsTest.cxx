// The quadric solids (Ellipsoid, EllipticCylinder) against closed forms, and the interval algebra
// that combines their chords (vdrrRayInterval.h).
#include "vdrrEllipsoid.h"
#include "vdrrEllipticCylinder.h"
#include "vdrrRayInterval.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace vdrr;

TEST(QuadricSolids, EllipsoidChordsMatchClosedForms)
{
  const Eigen::Vector3d c(1, 2, 3);
  const Ellipsoid aligned(c, Eigen::Matrix3d::Identity(), Eigen::Vector3d(30, 20, 10));
  // Along x at y offset 5: 2a·√(1 − y²/b²).
  EXPECT_NEAR(aligned.Intersect(c + Eigen::Vector3d(-100, 5, 0), Eigen::Vector3d::UnitX()).Length(),
              2 * 30 * std::sqrt(1 - 25.0 / 400),
              1e-9);
  EXPECT_TRUE(aligned.Intersect(c + Eigen::Vector3d(-100, 20.5, 0), Eigen::Vector3d::UnitX()).IsEmpty());

  const Eigen::Matrix3d axes = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d semi(60, 45, 40);
  const Ellipsoid rotated(c, axes, semi);
  // Along the first axis, offset along the second: 2a₁·√(1 − (δ/a₂)²).
  const double offset = 17;
  const Eigen::Vector3d origin = c - 200 * axes.col(0) + offset * axes.col(1);
  EXPECT_NEAR(rotated.Intersect(origin, axes.col(0)).Length(), 2 * 60 * std::sqrt(1 - std::pow(offset / 45, 2)), 1e-9);
  // Through the centre in any direction d: 2 / √(Σ (d·e_k)²/a_k²).
  const Eigen::Vector3d d = Eigen::Vector3d(0.3, -0.8, 0.52).normalized();
  double q = 0;
  for (int k = 0; k < 3; ++k)
    q += std::pow(d.dot(axes.col(k)) / semi[k], 2);
  const RayInterval through = rotated.Intersect(c - 500 * d, d);
  EXPECT_NEAR(through.Length(), 2 / std::sqrt(q), 1e-9);
  EXPECT_NEAR(0.5 * (through.lo + through.hi), 500, 1e-9);
  EXPECT_TRUE(rotated.Contains(c));
  EXPECT_FALSE(rotated.Contains(c + 61 * axes.col(0)));
}

TEST(QuadricSolids, CappedEllipticCylinderChordsMatchClosedForms)
{
  const EllipticCylinder cylinder(Eigen::Vector2d(-25, 35), Eigen::Vector2d(170, 120), -300, 300);
  // Across the axis along y at x offset 40 from the centre: 2b·√(1 − x²/a²).
  EXPECT_NEAR(cylinder.Intersect(Eigen::Vector3d(15, 900, 10), -Eigen::Vector3d::UnitY()).Length(),
              2 * 120 * std::sqrt(1 - 1600.0 / (170 * 170)),
              1e-9);
  // Along the axis: the caps, 2H.
  EXPECT_NEAR(cylinder.Intersect(Eigen::Vector3d(0, 0, -1000), Eigen::Vector3d::UnitZ()).Length(), 600, 1e-9);
  EXPECT_TRUE(cylinder.Intersect(Eigen::Vector3d(200, 0, -1000), Eigen::Vector3d::UnitZ()).IsEmpty());
  // Oblique through the centre in the xz plane: 2·min(a/sinθ, H/cosθ), once through the side and
  // once through the caps.
  const Eigen::Vector3d centre(-25, 35, 0);
  for (const double theta : { 0.1, 0.3, 1.2 })
  {
    const Eigen::Vector3d d(std::sin(theta), 0, std::cos(theta));
    const double expected = 2 * std::min(170 / std::sin(theta), 300 / std::cos(theta));
    EXPECT_NEAR(cylinder.Intersect(centre - 2000 * d, d).Length(), expected, 1e-9) << theta;
  }
  // From inside, clipped to the ray: a.
  EXPECT_NEAR(cylinder.Intersect(centre, Eigen::Vector3d::UnitX()).Clipped(0, 1e9).Length(), 170, 1e-9);
  // Parallel to the caps but outside them.
  EXPECT_TRUE(cylinder.Intersect(Eigen::Vector3d(-1000, 0, 301), Eigen::Vector3d::UnitX()).IsEmpty());
}

TEST(RayInterval, LengthOfDifference)
{
  EXPECT_DOUBLE_EQ(LengthOfDifference({ { 0, 10 } }, { { 2, 3 }, { 2.5, 4 } }), 8);
  EXPECT_DOUBLE_EQ(LengthOfDifference({ { 0, 10 }, { 5, 12 } }, { { -1, 1 } }), 11);
  EXPECT_DOUBLE_EQ(LengthOfDifference({ { 0, 10 } }, { { -5, 20 } }), 0);
  EXPECT_DOUBLE_EQ(LengthOfDifference({ { 3, 1 } }, {}), 0);
}

TEST(QuadricSolids, BoundsHoldTheSolidTightly)
{
  const Eigen::Vector3d c(1, 2, 3);
  const Eigen::Matrix3d axes = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Ellipsoid ellipsoid(c, axes, Eigen::Vector3d(60, 45, 40));
  const Eigen::AlignedBox3d box = ellipsoid.Bounds();
  // Every surface point lies in the box, and along each world axis some point reaches its face.
  Eigen::Vector3d reach = Eigen::Vector3d::Zero();
  for (int i = 0; i < 200; ++i)
  {
    for (int j = 0; j <= 100; ++j)
    {
      const double phi = 2 * 3.14159265358979323846 * i / 200, theta = 3.14159265358979323846 * j / 100;
      const Eigen::Vector3d s(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      const Eigen::Vector3d p = c + axes * (Eigen::Vector3d(60, 45, 40).cwiseProduct(s));
      EXPECT_TRUE(box.exteriorDistance(p) < 1e-9);
      reach = reach.cwiseMax((p - c).cwiseAbs());
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_NEAR(reach[k], 0.5 * box.sizes()[k], 0.5);
  }
  EXPECT_TRUE(box.center().isApprox(c));

  const EllipticCylinder cylinder(Eigen::Vector2d(-25, 35), Eigen::Vector2d(170, 120), -300, 300);
  EXPECT_EQ(cylinder.Bounds().min(), Eigen::Vector3d(-195, -85, -300));
  EXPECT_EQ(cylinder.Bounds().max(), Eigen::Vector3d(145, 155, 300));
}
