// Sections, their interior test and their bounds (Documentation/Method.md §4–5).

#include "vdrrSection.h"
#include "vdrrGeneralizedCylinder.h"
#include "vdrrGeometryTestHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace
{
using vdrr::Section;
using vdrr::testing::MakeSection;
using vdrr::testing::PerpendicularBasis;
using vdrr::testing::RandomUnit;
using vdrr::testing::Rng;
using vdrr::testing::Uniform;
using vdrr::testing::UniformInBox;

/** A section with strongly tilted end planes and a taper as steep as the tilts allow while the
 * section stays bounded (Documentation/Method.md §5: beyond that the cylinder code rejects it). */
Section
RandomExtremeSection(Rng & rng)
{
  const Eigen::Vector3d p1 = UniformInBox(rng, Eigen::Vector3d::Constant(-100), Eigen::Vector3d::Constant(100));
  const Eigen::Vector3d a = RandomUnit(rng);
  const double chord = Uniform(rng, 0.05, 3);
  Eigen::Vector3d e1, e2;
  PerpendicularBasis(a, e1, e2);
  double steepest = 1e9;
  auto tilt = [&](double maxDeg)
  {
    const double theta = Uniform(rng, 0, maxDeg) * M_PI / 180, psi = Uniform(rng, 0, 2 * M_PI);
    if (theta > 0)
    {
      steepest = std::min(steepest, (std::cos(theta) - 2e-3) / std::sin(theta));
    }
    return Eigen::Vector3d(std::cos(theta) * a + std::sin(theta) * (std::cos(psi) * e1 + std::sin(psi) * e2));
  };
  const Eigen::Vector3d n1 = tilt(75), n2 = tilt(75);
  const double slope = Uniform(rng, -1, 1) * std::min(steepest, 20.0);
  const double r1 = Uniform(rng, 0, 5);
  const double r2 = std::max(0.0, r1 + slope * chord);
  const double ratio = Uniform(rng, 0, 1) < 0.5 ? 1.0 : Uniform(rng, 0.1, 1);
  return MakeSection(p1, n1, p1 + chord * a, n2, r1, r2, ratio, RandomUnit(rng));
}

/** Finds, by bisection along x0 + t·v, the last point inside the section (x0 must be inside):
 * a point on its boundary, within 1e-14 of it. */
Eigen::Vector3d
LastInside(const Section & s, const Eigen::Vector3d & x0, const Eigen::Vector3d & v, double reach)
{
  double lo = 0, hi = reach;
  for (int it = 0; it < 80; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    (s.Contains(x0 + mid * v) ? lo : hi) = mid;
  }
  return x0 + lo * v;
}

/** Every sampled point that the section contains must lie in its box; returns the number of points
 * the section contained. Uniform samples fill a box 1.5 times as large as Bounds(); boundary samples
 * are bisected from the chord's midpoint in random directions and along random rays of the two end
 * planes, which reach the rims of the end faces where the box is tight. */
long
CheckBoundsContainInterior(const Section & s,
                           Rng & rng,
                           int uniformSamples,
                           int boundarySamples,
                           long & checked,
                           std::string & firstFailure)
{
  const Eigen::AlignedBox3d box = s.Bounds();
  EXPECT_TRUE(box.sizes().allFinite());
  const Eigen::Vector3d grow = 0.25 * box.sizes() + Eigen::Vector3d::Constant(0.05);
  const Eigen::Vector3d lo = box.min() - grow, hi = box.max() + grow;
  long inside = 0;
  auto check = [&](const Eigen::Vector3d & x)
  {
    ++checked;
    if (!s.Contains(x))
    {
      return;
    }
    ++inside;
    if (!box.contains(x) && firstFailure.empty())
    {
      std::ostringstream m;
      m.precision(17);
      m << "point " << x.transpose() << " inside section p1 = " << s.p1.transpose() << " p2 = " << s.p2.transpose()
        << " n1 = " << s.n1.transpose() << " n2 = " << s.n2.transpose() << " r = " << s.r1 << ", " << s.r2 << " ratio "
        << s.ratio << " but outside its box " << box.min().transpose() << " .. " << box.max().transpose();
      firstFailure = m.str();
    }
  };
  for (int k = 0; k < uniformSamples; ++k)
  {
    check(UniformInBox(rng, lo, hi));
  }
  const Eigen::Vector3d mid = 0.5 * (s.p1 + s.p2);
  const double reach = 2 * (box.sizes().norm() + 1);
  for (int k = 0; k < boundarySamples; ++k)
  {
    if (s.Contains(mid))
    {
      check(LastInside(s, mid, RandomUnit(rng), reach));
    }
    // Rays in the plane of each end face, just on the inner side of it.
    Eigen::Vector3d e1, e2;
    const double psi = Uniform(rng, 0, 2 * M_PI);
    PerpendicularBasis(s.n1, e1, e2);
    const Eigen::Vector3d start1 = s.p1 + 1e-12 * s.n1;
    if (s.Contains(start1))
    {
      check(LastInside(s, start1, std::cos(psi) * e1 + std::sin(psi) * e2, reach));
    }
    PerpendicularBasis(s.n2, e1, e2);
    const Eigen::Vector3d start2 = s.p2 - 1e-12 * s.n2;
    if (s.Contains(start2))
    {
      check(LastInside(s, start2, std::cos(psi) * e1 + std::sin(psi) * e2, reach));
    }
  }
  return inside;
}
} // namespace

TEST(Section, ContainsMatchesTheSolidOnAStraightSection)
{
  // Along x from 0 to 2, radius 1 -> 0.5, end planes perpendicular: the solid is a truncated cone.
  Rng rng(301);
  for (double ratio : { 1.0, 0.4 })
  {
    const Section s = MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 }, { 1, 0, 0 }, 1, 0.5, ratio, { 0, 1, 0 });
    ASSERT_LE((s.major - Eigen::Vector3d::UnitY()).norm(), 1e-15);
    long agree = 0, inside = 0, onSurface = 0;
    const long samples = 200000;
    for (long k = 0; k < samples; ++k)
    {
      const Eigen::Vector3d x = UniformInBox(rng, { -0.5, -1.2, -1.2 }, { 2.5, 1.2, 1.2 });
      const double r = 1 - 0.25 * x.x();
      const double a = r, b = ratio * r;
      const double q = (x.y() / a) * (x.y() / a) + (x.z() / b) * (x.z() / b);
      if (std::abs(q - 1) < 1e-9)
      {
        ++onSurface; // on the lateral surface within round-off: either answer is right
        continue;
      }
      const bool expected = x.x() >= 0 && x.x() < 2 && q < 1;
      agree += s.Contains(x) == expected;
      inside += expected;
    }
    EXPECT_EQ(agree + onSurface, samples) << "ratio " << ratio;
    EXPECT_LT(onSurface, 10);
    EXPECT_GT(inside, 10000);
  }
}

TEST(Section, CorrectedInteriorTestAdmitsTheInside)
{
  // Documentation/Method.md §4: the printed (x - p2)·t2 > 0 cannot hold together with being between the end
  // planes; the corrected (x - p2)·n2 < 0 does.
  const Eigen::Vector3d p1(1, 2, 3), p2(4, 6, 3); // chord 5, along (0.6, 0.8, 0)
  const Eigen::Vector3d a = (p2 - p1).normalized();
  const Section s = MakeSection(p1, a, p2, a, 2, 1.5);
  const Eigen::Vector3d middle = 0.5 * (p1 + p2);
  EXPECT_TRUE(s.Contains(middle));
  EXPECT_FALSE((middle - p2).dot(s.n2) > 0) << "the misprinted condition rejects the middle of the axis";
  for (double w : { 0.0, 1e-9, 1.0, 2.5, 4.0, 5.0 - 1e-9 })
  {
    const Eigen::Vector3d x = p1 + w * a;
    EXPECT_TRUE(s.Contains(x)) << "w = " << w;
    EXPECT_FALSE((x - p2).dot(s.n2) > 0) << "w = " << w;
  }
  // Half-open: p1's plane belongs to the section, p2's does not.
  EXPECT_TRUE(s.Contains(p1));
  EXPECT_FALSE(s.Contains(p2));
  EXPECT_FALSE(s.Contains(p2 + 1e-9 * s.n2)) << "just beyond p2";
  EXPECT_FALSE(s.Contains(p1 - 1e-9 * s.n1)) << "just before p1";
  EXPECT_TRUE(s.Contains(p2 - 1e-9 * s.n2)) << "just before p2";
  // Just outside and inside the radius, mid-way.
  const Eigen::Vector3d side = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(s.Contains(middle + 1.75 * (1 - 1e-9) * side));
  EXPECT_FALSE(s.Contains(middle + 1.75 * (1 + 1e-9) * side));

  // The same on every section of a bent cylinder: the midpoint of each chord is inside.
  vdrr::CylinderSpec spec;
  spec.name = "bent";
  spec.trajectory.p0 = Eigen::Vector3d(0, 0, 0);
  spec.trajectory.p1 = Eigen::Vector3d(10, 5, 2);
  spec.trajectory.t0 = Eigen::Vector3d(0, 15, 0);
  spec.trajectory.t1 = Eigen::Vector3d(15, 0, 5);
  spec.radius = vdrr::RadiusProfile({ { 0, 1.0 }, { 1, 0.4 } }, vdrr::ProfileParameter::Distance);
  for (const Section & b : vdrr::GeneralizedCylinder(spec, 0.02, 0.3).MakeSections())
  {
    const Eigen::Vector3d m = 0.5 * (b.p1 + b.p2);
    EXPECT_TRUE(b.Contains(m));
    EXPECT_FALSE((m - b.p2).dot(b.n2) > 0);
    EXPECT_FALSE(b.Contains(b.p2 + 1e-9 * b.n2));
    EXPECT_FALSE(b.Contains(b.p1 - 1e-9 * b.n1));
  }
}

TEST(Section, ZeroRadiusContainsNothing)
{
  const Section s = MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, 0, 0);
  EXPECT_FALSE(s.Contains({ 0.5, 0, 0 }));
  EXPECT_EQ(s.RadiusAt(0.5), 0);
  // Tapering to zero: the radius is linear and never negative.
  const Section t = MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, 1, 0);
  EXPECT_DOUBLE_EQ(t.RadiusAt(0.25), 0.75);
  EXPECT_EQ(t.RadiusAt(2), 0);
  EXPECT_TRUE(t.Contains({ 0.5, 0.49, 0 }));
  EXPECT_FALSE(t.Contains({ 0.5, 0.51, 0 }));
}

TEST(Section, BoundsOfAStraightDiscAreTheMethodFormula)
{
  // Documentation/Method.md §5: a disc of radius r with unit normal n has half extent r·sqrt(1 - n_k²).
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 2) / 3;
  const Section s = MakeSection({ 0, 0, 0 }, n, 1e-6 * n, n, 3, 3);
  const Eigen::AlignedBox3d box = s.Bounds();
  for (int k = 0; k < 3; ++k)
  {
    const double h = 3 * std::sqrt(1 - n[k] * n[k]);
    EXPECT_NEAR(box.max()[k], h + std::max(0.0, 1e-6 * n[k]), 1e-8);
    EXPECT_NEAR(box.min()[k], -h + std::min(0.0, 1e-6 * n[k]), 1e-8);
  }
}

TEST(Section, InteriorLiesInsideBoundsForRandomCylinders)
{
  // Documentation/Method.md §5: "a test must show that no interior point lies outside the box".
  Rng rng(302);
  int rejected = 0, sections = 0;
  long checked = 0, inside = 0;
  std::string failure;
  for (int c = 0; c < 120; ++c)
  {
    const double d = Uniform(rng, 0.2, 1.5);
    for (const Section & s : vdrr::testing::RandomCylinderSections(rng, d, rejected))
    {
      ++sections;
      inside += CheckBoundsContainInterior(s, rng, 600, 10, checked, failure);
    }
  }
  EXPECT_TRUE(failure.empty()) << failure;
  EXPECT_GT(checked, 2000000);
  EXPECT_GT(inside, checked / 20);
  EXPECT_LT(rejected, 120) << "random cylinders were meant to be mostly valid";
  RecordProperty("sections", sections);
  RecordProperty("points_checked", std::to_string(checked));
  RecordProperty("points_inside", std::to_string(inside));
  RecordProperty("cylinders_redrawn", rejected);
}

TEST(Section, InteriorLiesInsideBoundsForExtremeSections)
{
  // End planes tilted by up to 75 degrees, tapers up to 100:1 over the chord, far from the origin.
  Rng rng(303);
  long checked = 0, inside = 0;
  std::string failure;
  for (int k = 0; k < 3000; ++k)
  {
    inside += CheckBoundsContainInterior(RandomExtremeSection(rng), rng, 200, 20, checked, failure);
  }
  EXPECT_TRUE(failure.empty()) << failure;
  EXPECT_GT(inside, checked / 50);
  RecordProperty("points_checked", std::to_string(checked));
}

TEST(Section, ConsecutiveSectionsNeverBothClaimAPoint)
{
  // Documentation/Method.md §4: the shared plane at p_{i+1} belongs to section i+1 only; near it every point of
  // the tube belongs to exactly one of the two.
  Rng rng(304);
  int rejected = 0;
  long tested = 0, onPlane = 0, both = 0, interiorNearPlane = 0, exactlyOne = 0, joints = 0, tightJoints = 0;
  for (int c = 0; c < 150; ++c)
  {
    const auto sections = vdrr::testing::RandomCylinderSections(rng, Uniform(rng, 0.2, 1.5), rejected);
    for (std::size_t i = 0; i + 1 < sections.size(); ++i)
    {
      const Section & a = sections[i];
      const Section & b = sections[i + 1];
      ASSERT_EQ(a.p2, b.p1);
      ASSERT_EQ(a.n2, b.n1);
      Eigen::Vector3d e1, e2;
      PerpendicularBasis(a.n2, e1, e2);
      const double r = std::min({ a.r2, b.r1 });
      const double minor = r * std::min(a.ratio, b.ratio);
      const double scale = std::min(a.chord, b.chord);
      // Where the bend is tighter than the tube (curvature radius below the radius), the end planes
      // of a section cross inside the tube and the sections no longer tile it near the inner
      // side: points there lie behind a's first plane or beyond b's last one. D0 and D2 are the
      // distances, within the shared plane, from the shared centre to the lines where a's first
      // and b's last plane cut it; the no-gap check needs both beyond the sampled offsets.
      auto cut = [](double height, double cosine)
      {
        const double sine = std::sqrt(std::max(0.0, 1 - cosine * cosine));
        return sine > 0 ? height / sine : std::numeric_limits<double>::infinity();
      };
      const double D0 = cut((a.p2 - a.p1).dot(a.n1), a.n1.dot(a.n2));
      const double D2 = cut((b.p2 - b.p1).dot(b.n2), b.n1.dot(b.n2));
      const bool regular = std::min(D0, D2) > 1.3 * std::max(a.r2, b.r1);
      tightJoints += !regular;
      ++joints;
      for (int k = 0; k < 200; ++k)
      {
        const double psi = Uniform(rng, 0, 2 * M_PI);
        const double rho = Uniform(rng, 0, 1.3 * r);
        double h = 0;
        switch (k % 4)
        {
          case 0:
            h = 0; // on the plane up to the round-off of building the point
            break;
          case 1:
            h = Uniform(rng, -1, 1) * 1e-12 * scale;
            break;
          case 2:
            h = Uniform(rng, -1, 1) * 1e-6 * scale;
            break;
          default:
            h = Uniform(rng, -0.2, 0.2) * scale;
        }
        const Eigen::Vector3d x = a.p2 + rho * (std::cos(psi) * e1 + std::sin(psi) * e2) + h * a.n2;
        const bool inA = a.Contains(x), inB = b.Contains(x);
        ++tested;
        onPlane += k % 4 == 0;
        both += inA && inB;
        // Well inside both cross-sections and close to the plane: no gap either, wherever the
        // neighbouring end planes do not cut the shared plane within the tube.
        if (regular && rho < 0.5 * minor && std::abs(h) <= 1e-6 * scale)
        {
          ++interiorNearPlane;
          exactlyOne += inA != inB;
        }
      }
      // The shared centre itself, exactly: section i+1's.
      EXPECT_FALSE(a.Contains(a.p2));
      EXPECT_TRUE(b.Contains(b.p1));
    }
  }
  EXPECT_EQ(both, 0);
  EXPECT_EQ(exactlyOne, interiorNearPlane);
  EXPECT_GT(interiorNearPlane, 10000);
  EXPECT_LT(tightJoints, joints / 10);
  RecordProperty("points_tested", std::to_string(tested));
  RecordProperty("joints", std::to_string(joints));
  RecordProperty("joints_bent_tighter_than_the_tube", std::to_string(tightJoints));
}

TEST(Section, SharedPlaneOnTheLatticeBelongsToTheLaterSection)
{
  // Axis-aligned end planes exactly on lattice coordinates: the points of the plane x = 1 (exact
  // in floating point) belong to the second section only.
  const Section a = MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, 1, 1);
  const Section b = MakeSection({ 1, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 }, { 1, 0, 0 }, 1, 1);
  const double delta = 0.125;
  for (int j = -8; j <= 8; ++j)
  {
    for (int k = -8; k <= 8; ++k)
    {
      const Eigen::Vector3d x(1, j * delta, k * delta);
      const bool inTube = x.y() * x.y() + x.z() * x.z() <= 1;
      EXPECT_FALSE(a.Contains(x));
      EXPECT_EQ(b.Contains(x), inTube) << x.transpose();
    }
  }
}
