#include "vdrrExactProjector.h"
#include "vdrrGeometryTestHelpers.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrProjectorTestScenes.h"
#include "vdrrRaySection.h"
#include "vdrrSectionBvh.h"
#include "vdrrVesselProjectionImageFilter.h"

#include "itkCommand.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

using namespace vdrr;
using namespace vdrr::test;
using Op = CsgExpression::Op;
using vdrr::testing::MakeSection;

namespace
{

/** Interval of a ray in section s by marching Contains() (the reference for IntersectRaySection). */
double
MarchedLength(const Section & s, const Eigen::Vector3d & o, const Eigen::Vector3d & d, double t0, double t1, int steps)
{
  const double h = (t1 - t0) / steps;
  int inside = 0;
  for (int i = 0; i < steps; ++i)
  {
    inside += s.Contains(o + (t0 + (i + 0.5) * h) * d) ? 1 : 0;
  }
  return inside * h;
}

/** Sections with tilted end planes, tapers, ellipses, an apex inside the slab, a steep cone. */
std::vector<Section>
TestSections()
{
  return {
    MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 }, { 1, 0, 0 }, 1, 1, 1, { 0, 1, 0 }),
    MakeSection({ 0, 0, 0 }, { 1, 0.3, 0 }, { 2, 0.1, 0 }, { 1, -0.4, 0.2 }, 1.2, 0.7, 1, { 0, 1, 0 }),
    MakeSection({ 0, 0, 0 }, { 1, 0.2, -0.1 }, { 1.5, 0, 0.2 }, { 1, 0, 0.3 }, 1.0, 1.3, 0.5, { 0, 0.3, 1 }),
    // Apex at w = 0.5 inside the slab: the other nappe (w > 0.5) is outside the solid.
    MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, 1, -1, 1, { 0, 1, 0 }),
    // A steep cone (slope −3) with tilted planes and an ellipse.
    MakeSection({ 0, 0, 0 }, { 1, 0.1, 0 }, { 0.6, 0, 0 }, { 1, 0, -0.1 }, 1.5, -0.3, 0.7, { 0, 1, 1 }),
  };
}

} // namespace

// ---------------------------------------------------------------------------------------------
// The ray–section interval.

// A section's interval agrees with marching its own interior test (Section::Contains), for tilted
// end planes, tapers, ellipses, an apex inside the slab (only the nappe r >= 0 counts), rays steeper
// than the cone (a < 0) and origins inside the solid.
TEST(RaySection, AgreesWithTheInteriorTest)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> uniform(-1, 1);
  const auto unit = [&]()
  {
    Eigen::Vector3d v;
    do
    {
      v = Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
    } while (v.norm() < 0.1 || v.norm() > 1);
    return Eigen::Vector3d(v.normalized());
  };
  const std::vector<Section> sections = TestSections();
  int rays = 0, hits = 0;
  for (const Section & s : sections)
  {
    const Eigen::Vector3d centre = 0.5 * (s.p1 + s.p2);
    for (int n = 0; n < 300; ++n)
    {
      const Eigen::Vector3d d = unit();
      // Half the origins inside or near the solid, half well outside.
      const Eigen::Vector3d o =
        centre + (n % 2 ? 0.8 : 5.0) * Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
      const double tMax = 12;
      double tIn = 0, tOut = 0;
      const bool hit = IntersectRaySection(s, o, d, 0, tMax, tIn, tOut);
      const double marched = MarchedLength(s, o, d, 0, tMax, 120000);
      const double step = tMax / 120000;
      ++rays;
      if (hit)
      {
        ++hits;
        EXPECT_LE(0, tIn);
        EXPECT_LT(tIn, tOut);
        EXPECT_LE(tOut, tMax);
        EXPECT_NEAR(tOut - tIn, marched, 2.5 * step) << "ray " << n;
        // Points just inside the interval are inside the solid, points just outside are not.
        if (tOut - tIn > 4e-6)
        {
          EXPECT_TRUE(s.Contains(o + (tIn + 1e-6) * d));
          EXPECT_TRUE(s.Contains(o + (tOut - 1e-6) * d));
        }
        if (tIn > 1e-6)
        {
          EXPECT_FALSE(s.Contains(o + (tIn - 1e-6) * d));
        }
        if (tOut < tMax - 1e-6)
        {
          EXPECT_FALSE(s.Contains(o + (tOut + 1e-6) * d));
        }
      }
      else
      {
        EXPECT_LE(marched, 2.5 * step) << "ray " << n;
      }
    }
  }
  EXPECT_GT(hits, rays / 4);
}

// Closed forms for a cylinder section: chord 2√(r² − b²) across, chord length along the axis, a ray
// tangent to the surface, a source inside.
TEST(RaySection, ClosedFormsForACylinder)
{
  const double r = 2;
  const Section s = MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 5, 0, 0 }, { 1, 0, 0 }, r, r, 1, { 0, 1, 0 });
  double tIn, tOut;
  for (double b : { 0.0, 0.3, 1.0, 1.7, 1.99, 1.9999, 2 * (1 - 1e-8) })
  {
    ASSERT_TRUE(IntersectRaySection(s, Eigen::Vector3d(2.5, -900, b), Eigen::Vector3d(0, 1, 0), 0, 2000, tIn, tOut));
    EXPECT_TRUE(Near(tOut - tIn, 2 * std::sqrt(r * r - b * b), 1e-7)) << "b = " << b;
    EXPECT_TRUE(Near(0.5 * (tIn + tOut), 900, 1e-12));
  }
  // Tangent and beyond: nothing (or a single point).
  EXPECT_FALSE(IntersectRaySection(s, Eigen::Vector3d(2.5, -900, r), Eigen::Vector3d(0, 1, 0), 0, 2000, tIn, tOut));
  EXPECT_FALSE(
    IntersectRaySection(s, Eigen::Vector3d(2.5, -900, r * (1 + 1e-12)), Eigen::Vector3d(0, 1, 0), 0, 2000, tIn, tOut));
  // Along the axis, from far away and from inside; along the axis but outside the radius.
  ASSERT_TRUE(IntersectRaySection(s, Eigen::Vector3d(-700, 0.5, 0.5), Eigen::Vector3d(1, 0, 0), 0, 2000, tIn, tOut));
  EXPECT_TRUE(Near(tIn, 700, 1e-14));
  EXPECT_TRUE(Near(tOut, 705, 1e-14));
  ASSERT_TRUE(IntersectRaySection(s, Eigen::Vector3d(1, 0.5, 0.5), Eigen::Vector3d(1, 0, 0), 0, 2000, tIn, tOut));
  EXPECT_EQ(tIn, 0);
  EXPECT_TRUE(Near(tOut, 4, 1e-14));
  EXPECT_FALSE(IntersectRaySection(s, Eigen::Vector3d(-700, 2.5, 0), Eigen::Vector3d(1, 0, 0), 0, 2000, tIn, tOut));
  // A ray parallel to the end planes lying in the start plane belongs to the section, in the end
  // plane it does not (the half-open slab of Documentation/Method.md §4).
  EXPECT_TRUE(IntersectRaySection(s, Eigen::Vector3d(0, -900, 0), Eigen::Vector3d(0, 1, 0), 0, 2000, tIn, tOut));
  EXPECT_FALSE(IntersectRaySection(s, Eigen::Vector3d(5, -900, 0), Eigen::Vector3d(0, 1, 0), 0, 2000, tIn, tOut));
  // tMax short of the solid.
  EXPECT_FALSE(IntersectRaySection(s, Eigen::Vector3d(2.5, -900, 0), Eigen::Vector3d(0, 1, 0), 0, 897, tIn, tOut));
  // An elliptic section: chord 2a along the major axis, 2b along the minor one.
  const Section e = MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 5, 0, 0 }, { 1, 0, 0 }, 2, 2, 0.4, { 0, 1, 0 });
  ASSERT_TRUE(IntersectRaySection(e, Eigen::Vector3d(1, -900, 0), Eigen::Vector3d(0, 1, 0), 0, 2000, tIn, tOut));
  EXPECT_TRUE(Near(tOut - tIn, 4, 1e-10));
  ASSERT_TRUE(IntersectRaySection(e, Eigen::Vector3d(1, 0, -900), Eigen::Vector3d(0, 0, 1), 0, 2000, tIn, tOut));
  EXPECT_TRUE(Near(tOut - tIn, 1.6, 1e-10));
  ASSERT_TRUE(IntersectRaySection(e, Eigen::Vector3d(1, -900, 0.5), Eigen::Vector3d(0, 1, 0), 0, 2000, tIn, tOut));
  EXPECT_TRUE(Near(tOut - tIn, 4 * std::sqrt(1 - 0.25 / 0.64), 1e-10));
}

// The batched test (one vectorised lane per section) gives the scalar test's results bit for bit,
// including the lanes that pad the block and the sections whose apex meets the slab.
TEST(RaySection, BlockMatchesTheScalarTestBitForBit)
{
  std::vector<Section> sections = TestSections();
  sections.push_back(MakeSection({ 0, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, 0, 0, 1, { 0, 1, 0 })); // empty
  const CompiledScene bend(OneObject({ StraightCylinder("c", { 0, 0, 0 }, { 6, 3, 1 }, 1.5, 0.8, 0.02) }),
                           Sections(0.5));
  sections.insert(sections.end(), bend.Sections().begin(), bend.Sections().end());
  std::vector<RaySectionData> data;
  for (const Section & s : sections)
  {
    data.emplace_back(s);
  }
  std::mt19937 random(5);
  std::uniform_real_distribution<double> uniform(-1, 1);
  int hits = 0;
  for (int n = 0; n < 200; ++n)
  {
    const Eigen::Vector3d origin = n % 2
                                     ? Eigen::Vector3d(3 * uniform(random), 3 * uniform(random), 3 * uniform(random))
                                     : Eigen::Vector3d(300 * uniform(random), -800, 50 * uniform(random));
    std::vector<RaySectionOrigin> origins;
    RaySectionBlock block;
    // Blocks of every size up to all sections, so that every lane position and padding occurs.
    const std::size_t size = 1 + static_cast<std::size_t>(n) % sections.size();
    block.Resize(size);
    for (std::size_t i = 0; i < size; ++i)
    {
      origins.push_back(MakeRaySectionOrigin(data[i], origin));
      block.Set(i, data[i], origins[i], static_cast<int>(i));
    }
    ASSERT_EQ(block.Lanes() % 8, 0u);
    ASSERT_GE(block.Lanes(), size);
    const Eigen::Vector3d target = 0.5 * (sections[n % size].p1 + sections[n % size].p2) +
                                   Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
    const Eigen::Vector3d d = (target - origin).normalized();
    std::vector<double> tIn(block.Lanes()), tOut(block.Lanes());
    block.Intersect(d, 0, 2000, tIn.data(), tOut.data());
    for (std::size_t i = 0; i < block.Lanes(); ++i)
    {
      if (i >= size)
      {
        EXPECT_FALSE(tOut[i] > tIn[i]) << "padding lane " << i;
        continue;
      }
      EXPECT_EQ(block.Section(i), static_cast<int>(i));
      double a = 0, b = 0;
      const bool hit = IntersectRaySection(data[i], origins[i], d, 0, 2000, a, b);
      ASSERT_EQ(hit, tOut[i] > tIn[i]) << "ray " << n << ", section " << i;
      if (hit)
      {
        ++hits;
        EXPECT_EQ(0, std::memcmp(&a, &tIn[i], sizeof(double))) << "ray " << n << ", section " << i;
        EXPECT_EQ(0, std::memcmp(&b, &tOut[i], sizeof(double))) << "ray " << n << ", section " << i;
      }
    }
  }
  EXPECT_GT(hits, 100);
}

// ---------------------------------------------------------------------------------------------
// The BVH.

TEST(SectionBvh, ReturnsExactlyTheBoxesTheRayMeets)
{
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-30, 30);
  std::uniform_real_distribution<double> size(0.2, 4);
  std::vector<Eigen::AlignedBox3d> boxes;
  for (int i = 0; i < 3000; ++i)
  {
    const Eigen::Vector3d lo(uniform(random), uniform(random), uniform(random));
    boxes.emplace_back(lo, lo + Eigen::Vector3d(size(random), size(random), size(random)));
  }
  // Duplicates (coincident centroids) must not break the build.
  for (int i = 0; i < 40; ++i)
  {
    boxes.push_back(boxes[5]);
  }
  const SectionBvh bvh(boxes, 4);
  EXPECT_LE(bvh.Depth(), SectionBvh::MaximumDepth);
  EXPECT_GT(bvh.Nodes().size(), boxes.size() / 4);
  std::vector<int> items;
  for (const SectionBvh::Node & e : bvh.Entries())
    items.push_back(static_cast<int>(e.index));
  std::sort(items.begin(), items.end());
  for (std::size_t i = 0; i < items.size(); ++i)
  {
    ASSERT_EQ(items[i], static_cast<int>(i));
  }
  const auto meets =
    [](const Eigen::AlignedBox3d & b, const Eigen::Vector3d & o, const Eigen::Vector3d & d, double t0, double t1)
  {
    for (int a = 0; a < 3; ++a)
    {
      if (d[a] == 0)
      {
        if (o[a] < b.min()[a] || o[a] > b.max()[a])
          return false;
        continue;
      }
      double lo = (b.min()[a] - o[a]) / d[a];
      double hi = (b.max()[a] - o[a]) / d[a];
      if (lo > hi)
        std::swap(lo, hi);
      t0 = std::max(t0, lo);
      t1 = std::min(t1, hi);
    }
    return t0 <= t1;
  };
  std::size_t total = 0;
  for (int n = 0; n < 400; ++n)
  {
    // From outside or inside the cloud of boxes, aimed at a point inside it.
    const double reach = n % 3 == 0 ? 1.0 : 2.0;
    const Eigen::Vector3d o(uniform(random) * reach, uniform(random) * reach, uniform(random) * reach);
    Eigen::Vector3d d = Eigen::Vector3d(uniform(random), uniform(random), uniform(random)) - o;
    if (n % 10 == 0)
      d[n % 3] = 0; // parallel to a pair of box faces
    d.normalize();
    const double tMax = n % 2 ? 1e4 : 100;
    const std::vector<int> found = bvh.Intersect(o, d, 0, tMax);
    std::vector<int> expected;
    for (std::size_t i = 0; i < boxes.size(); ++i)
    {
      if (meets(boxes[i], o, d, 0, tMax))
        expected.push_back(static_cast<int>(i));
    }
    // The float boxes are rounded outward: they may add a box grazed within float round-off, never
    // lose one.
    EXPECT_TRUE(std::includes(found.begin(), found.end(), expected.begin(), expected.end())) << "ray " << n;
    EXPECT_LE(found.size(), expected.size() + 1) << "ray " << n;
    total += expected.size();
  }
  EXPECT_GT(total, 1000u); // the rays do meet boxes (about 5 each)
}

// ---------------------------------------------------------------------------------------------
// Closed-form line integrals through the projector.

// (a) A straight circular cylinder: a ray at distance b from the axis and angle φ to it has the chord
// 2√(r² − b²)/sin φ, here for a whole detector of rays around the side-on column.
TEST(ExactProjector, StraightCylinderMatchesClosedForm)
{
  const SideOnCylinder c(10);
  const double r = c.r, mu = c.mu;
  const Eigen::Vector3d & centre = c.centre;
  const Eigen::Vector3d & axis = c.axis;
  const Eigen::Vector3d & source = c.source;
  const CompiledScene & scene = c.scene;
  const ProjectionView & view = c.view;
  auto projector = ExactProjector::New();
  const std::vector<float> image = Render(*projector, scene, ProjectionGeometry({ view }), 2);
  int inside = 0;
  for (unsigned j = 0; j < 101; ++j)
  {
    for (unsigned i = 0; i < 31; ++i)
    {
      const Eigen::Vector3d d = (view.PixelCentre(i, j) - source).normalized();
      const Eigen::Vector3d m = d.cross(axis);
      const double b = std::abs((centre - source).dot(m)) / m.norm();
      const double exact = b < r ? 2 * mu * std::sqrt(r * r - b * b) / m.norm() : 0.0;
      EXPECT_TRUE(Near(image[j * 31 + i], exact, 1e-6, 1e-6 * 2 * mu * r)) << "pixel " << i << ", " << j;
      inside += exact > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(inside, 31 * 50);
  EXPECT_EQ(projector->GetStatistics().samplesTested, 31u * 101u);
  EXPECT_EQ(projector->GetStatistics().samplesAccepted, static_cast<std::uint64_t>(inside));
  EXPECT_EQ(projector->GetStatistics().sections, scene.Sections().size());
  EXPECT_GT(projector->GetStatistics().peakWorkingBytes, scene.Sections().size() * sizeof(RaySectionData));
}

// (b) A cone frustum along x, r(x) = r0 + k·x: along the axis μ·L; in the plane x = x0 across it
// 2μ√(r(x0)² − b²); a ray in a meridional plane crossing the axis at x_c with angle α has its ends
// where t·sin α = ±r(x_c + t·cos α), so L = 2 sin α · r(x_c) / (sin²α − k² cos²α).
TEST(ExactProjector, ConeFrustumMatchesClosedForms)
{
  const double r0 = 3, r1 = 1.5, length = 20, mu = 0.03;
  const double k = (r1 - r0) / length;
  const CompiledScene scene(OneObject({ StraightCylinder("frustum", { 0, 0, 0 }, { length, 0, 0 }, r0, r1, mu) }),
                            Sections(0.5));
  const auto radius = [&](double x) { return r0 + k * x; };
  std::vector<Ray> rays;
  std::vector<double> expected;
  rays.push_back(Through({ 10, 0, 0 }, { 1, 0, 0 }));
  expected.push_back(mu * length);
  rays.push_back(Through({ 10, 0.4, -0.7 }, { 1, 0, 0 }));
  expected.push_back(mu * length);
  for (double x0 : { 0.3, 4.1, 9.77, 15.2, 19.6 })
  {
    for (double b : { 0.0, 0.5, 1.2 })
    {
      rays.push_back(Through({ x0, 0, b }, { 0, 1, 0 }));
      expected.push_back(2 * mu * std::sqrt(radius(x0) * radius(x0) - b * b));
    }
  }
  for (double xc : { 6.0, 10.0, 13.5 })
  {
    for (double alphaDeg : { 35.0, 60.0, 90.0, 120.0 })
    {
      const double alpha = alphaDeg * M_PI / 180;
      const double sa = std::sin(alpha), ca = std::cos(alpha);
      // In the xy plane and, rotated about the axis, in a tilted meridional plane.
      for (double phi : { 0.0, 0.7 })
      {
        const Eigen::Vector3d d(ca, sa * std::cos(phi), sa * std::sin(phi));
        rays.push_back(Through({ xc, 0, 0 }, d));
        expected.push_back(mu * 2 * sa * radius(xc) / (sa * sa - k * k * ca * ca));
      }
    }
  }
  const std::vector<double> got = Integrals(scene, rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(Near(got[n], expected[n], 1e-6)) << "ray " << n;
  }
}

// (c) Two perpendicular cylinders: a along x (r 3), b along y (r 2.5), crossing at the origin.
TEST(ExactProjector, UnionCountsTheOverlapOnceWithTheFirstCylindersMu)
{
  const double ma = 0.02, mb = 0.05;
  const auto a = StraightCylinder("a", { -12, 0, 0 }, { 12, 0, 0 }, 3, 3, ma);
  const auto b = StraightCylinder("b", { 0, -12, 0 }, { 0, 12, 0 }, 2.5, 2.5, mb);
  const CompiledScene ab(OneObject({ a, b }), Sections(0.5));
  const CompiledScene ba(OneObject({ b, a }), Sections(0.5));
  const double h = 1.1;
  const std::vector<Ray> rays = {
    Through({ 0, 0, 0 }, { 1, 0, 0 }),   // along a's axis, through b
    Through({ 0, 0, 0 }, { 0, 0, 1 }),   // across both
    Through({ 0, 0, h }, { 0, 1, 0 }),   // along b at height h, through a
    Through({ 0, 0, 0.2 }, { 1, 0, 0 }), // along a, off its axis
  };
  const double inA = 2 * std::sqrt(9 - h * h);
  const std::vector<double> firstA = { ma * 24, ma * 6, ma * inA + mb * (24 - inA), ma * 24 };
  // b first: b takes its part of each ray (5 mm across it, 2√(6.25 − 0.2²) at z = 0.2).
  const std::vector<double> firstB = {
    mb * 5 + ma * 19, mb * 5 + ma * 1, mb * 24, mb * 2 * std::sqrt(6.21) + ma * (24 - 2 * std::sqrt(6.21))
  };
  const std::vector<double> gotA = Integrals(ab, rays);
  const std::vector<double> gotB = Integrals(ba, rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(Near(gotA[n], firstA[n], 1e-6)) << "a first, ray " << n;
    EXPECT_TRUE(Near(gotB[n], firstB[n], 1e-6)) << "b first, ray " << n;
  }
  // One μ for both: the union's length, without sorting out priorities (the uniform fast path).
  const CompiledScene same(OneObject({ a, StraightCylinder("b", { 0, -12, 0 }, { 0, 12, 0 }, 2.5, 2.5, ma) }),
                           Sections(0.5));
  const std::vector<double> gotSame = Integrals(same, rays);
  const std::vector<double> unionLength = { 24, 6, 24, 24 };
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(Near(gotSame[n], ma * unionLength[n], 1e-6)) << "one mu, ray " << n;
  }
  // The same union as two objects (priority between objects).
  Scene twoObjects = OneObject({ a });
  twoObjects.objects.push_back(OneObject({ b }).objects[0]);
  twoObjects.objects[1].name = "second";
  const std::vector<double> gotObjects = Integrals(CompiledScene(twoObjects, Sections(0.5)), rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(Near(gotObjects[n], firstA[n], 1e-6)) << "two objects, ray " << n;
  }
}

// (d) and (e): intersection and difference of the same two cylinders.
TEST(ExactProjector, IntersectionAndDifferenceMatchClosedForms)
{
  const double ma = 0.02, mb = 0.05;
  const auto a = StraightCylinder("a", { -12, 0, 0 }, { 12, 0, 0 }, 3, 3, ma);
  const auto b = StraightCylinder("b", { 0, -12, 0 }, { 0, 12, 0 }, 2.5, 2.5, mb);
  const auto leaves = std::vector<CsgExpression> { CsgExpression::Leaf("a"), CsgExpression::Leaf("b") };
  const CompiledScene intersection(OneObject({ a, b }, CsgExpression::Make(Op::Intersection, leaves)), Sections(0.5));
  const CompiledScene difference(OneObject({ a, b }, CsgExpression::Make(Op::Difference, leaves)), Sections(0.5));
  const CompiledScene reverse(
    OneObject({ a, b }, CsgExpression::Make(Op::Difference, { CsgExpression::Leaf("b"), CsgExpression::Leaf("a") })),
    Sections(0.5));

  std::vector<Ray> rays;
  std::vector<double> inter, diff, rev;
  // Along z at (x0, y0): in a for |z| <= √(9 − y0²), in b for |z| <= √(6.25 − x0²).
  for (const auto & [x0, y0] :
       std::vector<std::pair<double, double>> { { 0, 0 }, { 1, 0.5 }, { 2.2, 2.5 }, { 0.4, 2.9 }, { 2.4, 0.1 } })
  {
    rays.push_back(Through({ x0, y0, 0 }, { 0, 0, 1 }));
    const double la = 2 * std::sqrt(9 - y0 * y0);
    const double lb = 2 * std::sqrt(6.25 - x0 * x0);
    inter.push_back(ma * std::min(la, lb));
    diff.push_back(ma * std::max(0.0, la - lb));
    rev.push_back(mb * std::max(0.0, lb - la));
  }
  // Along x at (y0, z0): a over 24 mm, b over 2√(6.25 − z0²).
  for (const auto & [y0, z0] : std::vector<std::pair<double, double>> { { 0, 0 }, { 1.5, 1.2 }, { -0.3, 2.4 } })
  {
    rays.push_back(Through({ 0, y0, z0 }, { 1, 0, 0 }));
    const double lb = 2 * std::sqrt(6.25 - z0 * z0);
    inter.push_back(ma * lb);
    diff.push_back(ma * (24 - lb));
    rev.push_back(0);
  }
  const std::vector<double> gotI = Integrals(intersection, rays);
  const std::vector<double> gotD = Integrals(difference, rays);
  const std::vector<double> gotR = Integrals(reverse, rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(Near(gotI[n], inter[n], 1e-6)) << "intersection, ray " << n;
    EXPECT_TRUE(Near(gotD[n], diff[n], 1e-6)) << "a minus b, ray " << n;
    EXPECT_TRUE(Near(gotR[n], rev[n], 1e-6)) << "b minus a, ray " << n;
  }

  // A later object adds only what the earlier one's expression left: object 0 = a ∩ b, object 1 = a.
  Scene scene = OneObject({ a, b }, CsgExpression::Make(Op::Intersection, leaves));
  SceneObject second;
  second.name = "rest";
  second.cylinders = { StraightCylinder("a2", { -12, 0, 0 }, { 12, 0, 0 }, 3, 3, 0.07) };
  scene.objects.push_back(second);
  const std::vector<double> gotObjects = Integrals(CompiledScene(scene, Sections(0.5)), rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    const double la = n < 5 ? 2 * std::sqrt(9 - std::pow(rays[n].source.y(), 2)) : 24.0;
    EXPECT_TRUE(Near(gotObjects[n], inter[n] + 0.07 * (la - inter[n] / ma), 1e-6)) << "two objects, ray " << n;
  }
}

// Consecutive sections share their end planes: no gap and no double count, for rays along the axis,
// across it exactly in a shared plane, and nearly parallel to the planes.
TEST(ExactProjector, AbuttingSectionsHaveNoGapsOrOverlaps)
{
  const double r = 1.5, mu = 0.04, length = 20;
  const CompiledScene scene(OneObject({ StraightCylinder("c", { 0, 0, 0 }, { length, 0, 0 }, r, r, mu) }),
                            Sections(0.5));
  ASSERT_GE(scene.Sections().size(), 40u);
  std::vector<Ray> rays;
  std::vector<double> expected;
  rays.push_back(Through({ 10, 0, 0 }, { 1, 0, 0 }));
  expected.push_back(mu * length);
  rays.push_back(Through({ 10, 0.3, 0.2 }, { 1, 1e-5, 0 }));
  expected.push_back(mu * length * std::sqrt(1 + 1e-10));
  // Exactly in the shared plane of sections 19 and 20: its normal is (1, 0, 0).
  const Section & shared = scene.Sections()[20];
  ASSERT_EQ(shared.n1, Eigen::Vector3d(1, 0, 0));
  for (double b : { 0.0, 0.7, 1.4 })
  {
    rays.push_back({ Eigen::Vector3d(shared.p1.x(), -800, b), Eigen::Vector3d(shared.p1.x(), 400, b) });
    expected.push_back(2 * mu * std::sqrt(r * r - b * b));
  }
  // Nearly parallel to the end planes, crossing one shared plane over the whole chord.
  for (double epsilon : { 1e-15, 1e-12, 1e-9, 1e-6, 1e-3, 0.05 })
  {
    for (double b : { 0.0, 1.0 })
    {
      const Eigen::Vector3d d(epsilon, 1, 0);
      rays.push_back(Through({ shared.p1.x(), 0, b }, d));
      expected.push_back(2 * mu * std::sqrt(r * r - b * b) * d.norm());
    }
  }
  const std::vector<double> got = Integrals(scene, rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(Near(got[n], expected[n], 1e-6)) << "ray " << n;
  }
}

// A curved, tapered, elliptic cylinder (many sections with tilted shared planes): the exact integral
// equals a fine quadrature of the union of its sections' interiors along the ray, also for rays
// nearly parallel to an end plane.
TEST(ExactProjector, CurvedCylinderMatchesQuadratureOfItsSections)
{
  CylinderSpec c = StraightCylinder("bend", { 0, 0, 0 }, { 10, 10, 0 }, 2.0, 1.2, 0.05);
  c.trajectory.t0 = Eigen::Vector3d(25, 0, 0);
  c.trajectory.t1 = Eigen::Vector3d(0, 25, 5);
  c.section.shape = CrossSectionSpec::Shape::Ellipse;
  c.section.ratio = 0.6;
  c.section.angleDeg = 30;
  const CompiledScene scene(OneObject({ c }), Sections(0.5));
  ASSERT_GT(scene.Sections().size(), 20u);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(-1, 1);
  std::vector<Ray> rays;
  for (int n = 0; n < 24; ++n)
  {
    const Section & s = scene.Sections()[static_cast<std::size_t>(n) * scene.Sections().size() / 24];
    const Eigen::Vector3d x =
      0.5 * (s.p1 + s.p2) + 0.3 * Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
    const Eigen::Vector3d d = n % 3 == 0 ? Eigen::Vector3d(s.n1.cross(Eigen::Vector3d(0, 0, 1)) + 1e-7 * s.n1)
                                         : Eigen::Vector3d(uniform(random), uniform(random), uniform(random));
    rays.push_back(Through(x, d));
  }
  const std::vector<double> got = Integrals(scene, rays);
  const SectionBvh bvh(scene.Sections(), 4);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    const Eigen::Vector3d o = rays[n].source;
    const Eigen::Vector3d d = (rays[n].end - o).normalized();
    // Midpoint quadrature over t ∈ [770, 830], which holds the whole cylinder (it lies within 30 mm
    // of every point aimed at), testing only the sections whose boxes the ray meets.
    const std::vector<int> candidates = bvh.Intersect(o, d, 0, 1200);
    const int steps = 150000;
    const double h = 60.0 / steps;
    double length = 0;
    for (int i = 0; i < steps; ++i)
    {
      const Eigen::Vector3d x = o + (770 + (i + 0.5) * h) * d;
      for (int c : candidates)
      {
        if (scene.Sections()[c].Contains(x))
        {
          length += h;
          break;
        }
      }
    }
    EXPECT_GT(length, 0.5) << "ray " << n;
    EXPECT_NEAR(got[n], 0.05 * length, 0.05 * 8 * h) << "ray " << n;
  }
}

// A source inside a vessel: the integral is μ times the distance from the source to the exit.
TEST(ExactProjector, SourceInsideAVessel)
{
  const double r = 3, mu = 0.02;
  const CompiledScene scene(OneObject({ StraightCylinder("a", { -12, 0, 0 }, { 12, 0, 0 }, r, r, mu) }), Sections(0.5));
  const Eigen::Vector3d source(1.3, 0.5, -0.4);
  std::vector<Ray> rays;
  std::vector<double> expected;
  for (const Eigen::Vector3d & d :
       { Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.3, -0.5, 0.8), Eigen::Vector3d(1, 0.01, 0) })
  {
    const Eigen::Vector3d u = d.normalized();
    rays.push_back({ source, source + 500 * u });
    // |q + t·u⊥| = r with q the source's offset from the axis; along x the ray leaves at x = 12.
    const Eigen::Vector2d q(source.y(), source.z());
    const Eigen::Vector2d e(u.y(), u.z());
    const double a = e.squaredNorm(), b = q.dot(e), c = q.squaredNorm() - r * r;
    const double side = (-b + std::sqrt(b * b - a * c)) / a;
    const double end = u.x() > 0 ? (12 - source.x()) / u.x() : (u.x() < 0 ? (-12 - source.x()) / u.x() : 1e300);
    expected.push_back(mu * std::min(side, end));
  }
  const std::vector<double> got = Integrals(scene, rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(std::isfinite(got[n]));
    EXPECT_TRUE(Near(got[n], expected[n], 1e-6)) << "ray " << n;
  }
}

// ---------------------------------------------------------------------------------------------
// Threads, supersampling, agreement with point sampling.

namespace
{
/** The branching union and a CSG scene of several objects with different μ. */
std::vector<CompiledScene>
DeterminismScenes()
{
  std::vector<CompiledScene> scenes;
  scenes.emplace_back(BranchingUnion(), Sections(0.5));
  const auto a = StraightCylinder("a", { -12, 0, 0 }, { 12, 0, 0 }, 3, 2, 0.02);
  const auto b = StraightCylinder("b", { 0, -12, 0 }, { 0, 12, 3 }, 2.5, 2.5, 0.04);
  const auto c = StraightCylinder("c", { -5, -5, -5 }, { 6, 7, 8 }, 1.5, 2.5, 0.03);
  Scene scene = OneObject(
    { a, b, c },
    CsgExpression::Make(Op::Difference,
                        { CsgExpression::Make(Op::Union, { CsgExpression::Leaf("a"), CsgExpression::Leaf("b") }),
                          CsgExpression::Leaf("c") }));
  scene.objects.push_back(BranchingUnion().objects[0]);
  scene.objects[1].name = "tree";
  scenes.emplace_back(scene, Sections(0.5));
  return scenes;
}
} // namespace

TEST(ExactProjector, BitIdenticalAcrossThreadCountsAndRuns)
{
  DetectorSpec detector;
  detector.size = { 96, 80 };
  detector.spacing = Eigen::Vector2d(0.8, 0.8);
  CArmAngles lao;
  lao.primaryDeg = 30;
  lao.secondaryDeg = 20;
  const ProjectionGeometry geometry({ PAView(96, 80, 0.8), ProjectionView::FromCArm("LAO30CRA20", lao, detector) });
  for (const CompiledScene & scene : DeterminismScenes())
  {
    auto projector = ExactProjector::New();
    projector->SetSupersampling(2);
    const auto one = Render(*projector, scene, geometry, 1);
    const auto two = Render(*projector, scene, geometry, 2);
    const auto eight = Render(*projector, scene, geometry, 8);
    const auto again = Render(*projector, scene, geometry, 8);
    ASSERT_EQ(one.size(), two.size());
    EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(one.data(), eight.data(), one.size() * sizeof(float)));
    EXPECT_EQ(0, std::memcmp(one.data(), again.data(), one.size() * sizeof(float)));
    double sum = 0;
    for (float p : one)
      sum += p;
    EXPECT_GT(sum, 0);
    EXPECT_EQ(projector->GetStatistics().samplesTested, 2u * 96u * 80u * 4u);
    EXPECT_GT(projector->GetStatistics().samplesAccepted, 0u);
  }
}

// The two candidate searches (detector tiles of any size, BVH) find every section a ray meets, so
// the images are the same to the last bit; also with the source inside a vessel, where boxes reach
// behind the source and have no footprint on the detector.
TEST(ExactProjector, CandidateSearchesGiveIdenticalImages)
{
  DetectorSpec detector;
  detector.size = { 45, 37 };
  detector.spacing = Eigen::Vector2d(1.1, 1.1);
  CArmAngles rao;
  rao.primaryDeg = -25;
  rao.secondaryDeg = 15;
  std::vector<ProjectionView> views = { PAView(45, 37, 1.1), ProjectionView::FromCArm("RAO25CRA15", rao, detector) };
  // A source inside the trunk of the branching union, looking along it.
  views.push_back(
    ProjectionView::FromExplicit("inside", { -15, 0.5, 0.3 }, { 40, -20, -20 }, { 0, 1, 0 }, { 0, 0, 1 }, detector));
  const ProjectionGeometry geometry(views);
  for (const CompiledScene & scene : DeterminismScenes())
  {
    for (unsigned k : { 1u, 2u })
    {
      auto bvh = ExactProjector::New();
      bvh->SetCandidateSearch(ExactProjector::CandidateSearch::Bvh);
      bvh->SetSupersampling(k);
      const auto reference = Render(*bvh, scene, geometry, 2);
      double inside = 0;
      for (std::size_t i = 2 * 45 * 37; i < reference.size(); ++i)
        inside += reference[i];
      EXPECT_GT(inside, 0);
      for (unsigned tile : { 1u, 3u, 8u, 16u })
      {
        auto tiles = ExactProjector::New();
        tiles->SetTileSize(tile);
        tiles->SetSupersampling(k);
        const auto image = Render(*tiles, scene, geometry, 2);
        EXPECT_EQ(0, std::memcmp(reference.data(), image.data(), image.size() * sizeof(float)))
          << "tile " << tile << ", k " << k;
        EXPECT_EQ(tiles->GetStatistics().samplesAccepted, bvh->GetStatistics().samplesAccepted);
      }
    }
  }
}

// k×k rays per pixel average the line integral over the pixel: equal to the centre ray where the
// image is smooth, and at a silhouette exactly the mean of the k×k sub-pixel rays (which a k-times
// finer detector traces), strictly between the neighbours outside and inside.
TEST(ExactProjector, SupersamplingAveragesOverThePixel)
{
  const double r = 2, mu = 0.02;
  const CompiledScene scene(OneObject({ StraightCylinder("c", { -15, 0, 0 }, { 15, 0, 0 }, r, r, mu) }), Sections(0.5));
  // PA view: v runs along −z. Magnification 1.5 with 0.27 mm pixels: 0.18 mm at the cylinder, and
  // the silhouettes (3.0 mm from the detector centre) fall inside pixels ±11, not on their centres.
  const unsigned n = 41;
  const double spacing = 0.27;
  const ProjectionView coarse = PAView(n, n, spacing);
  const unsigned k = 4;
  DetectorSpec fineDetector;
  fineDetector.size = { n * k, n * k };
  fineDetector.spacing = Eigen::Vector2d(spacing / k, spacing / k);
  const double shift = 0.5 * spacing - 0.5 * spacing / k;
  const ProjectionView fine =
    ProjectionView::FromExplicit("fine",
                                 coarse.Source(),
                                 coarse.DetectorOrigin() - shift * coarse.UAxis() - shift * coarse.VAxis(),
                                 coarse.UAxis(),
                                 coarse.VAxis(),
                                 fineDetector);
  auto projector = ExactProjector::New();
  const auto centre = Render(*projector, scene, ProjectionGeometry({ coarse }), 2);
  const auto fineImage = Render(*projector, scene, ProjectionGeometry({ fine }), 2);
  projector->SetSupersampling(k);
  const auto averaged = Render(*projector, scene, ProjectionGeometry({ coarse }), 2);
  EXPECT_EQ(projector->GetStatistics().samplesTested, static_cast<std::uint64_t>(n) * n * k * k);

  int smooth = 0, edge = 0;
  for (unsigned j = 0; j < n; ++j)
  {
    for (unsigned i = 0; i < n; ++i)
    {
      double mean = 0;
      for (unsigned b = 0; b < k; ++b)
        for (unsigned a = 0; a < k; ++a)
          mean += fineImage[(j * k + b) * n * k + i * k + a];
      mean /= k * k;
      EXPECT_TRUE(Near(averaged[j * n + i], mean, 1e-6, 1e-9)) << "pixel " << i << ", " << j;
      // Distance at the object of the pixel centre's ray from the axis (z = 0), in object pixels.
      const Eigen::Vector3d x = coarse.PixelCentre(i, j);
      const double zAtAxis = x.z() * 800.0 / 1200.0;
      if (std::abs(zAtAxis) < 1.0)
      {
        ++smooth;
        EXPECT_TRUE(Near(averaged[j * n + i], centre[j * n + i], 1e-3)) << "pixel " << i << ", " << j;
      }
      // The last pixel whose centre ray meets the cylinder straddles the silhouette: its k×k average
      // lies strictly between its outer neighbour's (0) and its inner neighbour's.
      for (const int outward : { -1, 1 })
      {
        const int outer = static_cast<int>(j) + outward;
        const int inner = static_cast<int>(j) - outward;
        if (outer < 0 || inner < 0 || outer >= static_cast<int>(n) || inner >= static_cast<int>(n))
          continue;
        if (centre[j * n + i] > 0 && centre[outer * n + i] == 0)
        {
          ++edge;
          EXPECT_GT(averaged[j * n + i], 0);
          EXPECT_LT(averaged[j * n + i], averaged[inner * n + i]);
          EXPECT_LT(averaged[j * n + i], 0.9 * centre[j * n + i]); // part of the pixel misses
        }
      }
    }
  }
  EXPECT_GT(smooth, 100);
  EXPECT_EQ(edge, 2 * static_cast<int>(n));
}

// The point sampler converges to the exact integrals: on overlapping unions (no double counting, no
// missing regions) and on CSG, at δ = 0.1 on views where the vessels span many pixels.
TEST(ExactProjector, AgreesWithPointSampling)
{
  const auto a = StraightCylinder("a", { -12, 0, 0 }, { 12, 0, 0 }, 3, 3, 0.02);
  const auto b = StraightCylinder("b", { 0, -12, 0 }, { 0, 12, 0 }, 2.5, 2.5, 0.04);
  const auto leaves = std::vector<CsgExpression> { CsgExpression::Leaf("a"), CsgExpression::Leaf("b") };
  struct Case
  {
    const char * name;
    CompiledScene scene;
  };
  std::vector<Case> cases;
  cases.push_back({ "branching union", CompiledScene(BranchingUnion(), Sections(0.5)) });
  cases.push_back({ "intersection",
                    CompiledScene(OneObject({ a, b }, CsgExpression::Make(Op::Intersection, leaves)), Sections(0.5)) });
  cases.push_back(
    { "difference", CompiledScene(OneObject({ a, b }, CsgExpression::Make(Op::Difference, leaves)), Sections(0.5)) });
  DetectorSpec detector;
  detector.size = { 128, 96 };
  detector.spacing = Eigen::Vector2d(0.5, 0.5);
  CArmAngles lao;
  lao.primaryDeg = 35;
  lao.secondaryDeg = 25;
  const ProjectionGeometry geometry({ ProjectionView::FromCArm("LAO35CRA25", lao, detector) });
  for (const Case & c : cases)
  {
    auto exact = ExactProjector::New();
    exact->SetSupersampling(2);
    auto sampled = PointSamplingProjector::New();
    sampled->SetDelta(0.1);
    const auto reference = Render(*exact, c.scene, geometry, 2);
    const auto estimate = Render(*sampled, c.scene, geometry, 2);
    const double error = RelativeL1(estimate, reference);
    EXPECT_LT(error, 0.03) << c.name;
    double sumExact = 0, sumSampled = 0;
    for (std::size_t i = 0; i < reference.size(); ++i)
    {
      sumExact += reference[i];
      sumSampled += estimate[i];
    }
    // The totals (∝ μ·volume) agree more closely than the pixels: a double count or a missing
    // region would show here first.
    EXPECT_NEAR(sumSampled, sumExact, 0.01 * sumExact) << c.name;
    std::cout << c.name << ": relative L1 " << error << ", totals " << sumSampled << " / " << sumExact << '\n';
  }
}

TEST(ExactProjector, RejectsBadParametersAndPrints)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  const ProjectionGeometry geometry({ PAView(8, 8, 1.0) });
  auto projector = ExactProjector::New();
  projector->SetSupersampling(0);
  EXPECT_THROW(Render(*projector, scene, geometry, 1), std::invalid_argument);
  projector->SetSupersampling(1);
  projector->SetTileSize(0);
  EXPECT_THROW(Render(*projector, scene, geometry, 1), std::invalid_argument);
  projector->SetTileSize(8);
  projector->SetSupersampling(3);
  EXPECT_EQ(projector->GetSupersampling(), 3u);
  std::ostringstream os;
  projector->Print(os);
  EXPECT_NE(os.str().find("Supersampling: 3"), std::string::npos);
  // Progress is reported from the calling thread, ending at 1.
  std::vector<double> progress;
  std::vector<float> image(64, 0.0f);
  auto threader = itk::MultiThreaderBase::New();
  threader->SetNumberOfWorkUnits(2);
  ProjectionTarget target;
  target.lineIntegrals = image.data();
  target.threader = threader;
  target.progress = [&](double f) { progress.push_back(f); };
  projector->Project(scene, geometry, target);
  ASSERT_FALSE(progress.empty());
  EXPECT_DOUBLE_EQ(progress.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
}

// Through the ITK filter: same stack as the projector alone, progress rising to 1.
TEST(ExactProjector, WorksInsideVesselProjectionImageFilter)
{
  auto scene = std::make_shared<const CompiledScene>(BranchingUnion(), Sections(0.5));
  DetectorSpec detector;
  detector.size = { 40, 30 };
  detector.spacing = Eigen::Vector2d(1.5, 1.5);
  CArmAngles lao;
  lao.primaryDeg = 40;
  const ProjectionGeometry geometry({ PAView(40, 30, 1.5), ProjectionView::FromCArm("LAO40", lao, detector) });
  auto projector = ExactProjector::New();
  projector->SetSupersampling(2);
  auto filter = VesselProjectionImageFilter::New();
  filter->SetScene(scene);
  filter->SetGeometry(geometry);
  filter->SetProjector(projector);
  filter->SetNumberOfWorkUnits(2);
  std::vector<float> progress;
  auto observer = itk::CStyleCommand::New();
  observer->SetClientData(&progress);
  observer->SetCallback(
    [](itk::Object * caller, const itk::EventObject &, void * data)
    { static_cast<std::vector<float> *>(data)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress()); });
  filter->AddObserver(itk::ProgressEvent(), observer);
  filter->Update();
  ASSERT_FALSE(progress.empty());
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  const auto direct = Render(*projector, *scene, geometry, 1);
  ASSERT_EQ(filter->GetOutput()->GetBufferedRegion().GetNumberOfPixels(), direct.size());
  EXPECT_EQ(0, std::memcmp(direct.data(), filter->GetOutput()->GetBufferPointer(), direct.size() * sizeof(float)));
  float maximum = 0;
  for (float p : direct)
    maximum = std::max(maximum, p);
  EXPECT_GT(maximum, 0.05f);
}
