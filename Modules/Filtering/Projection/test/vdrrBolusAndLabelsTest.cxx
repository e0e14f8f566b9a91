// A contrast bolus (μ times a muScale profile along each cylinder) in every projector, and the
// exact projector's per-pixel labels: depth of the first point in the scene and the cylinder that
// gives it its μ.
#include "vdrrExactProjector.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrProjectorTestScenes.h"
#include "vdrrSceneMembership.h"
#include "vdrrSectionIndex.h"
#include "vdrrVesselProjectionImageFilter.h"
#include "vdrrVoxelProjector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

using namespace vdrr;
using namespace vdrr::test;
using Op = CsgExpression::Op;

namespace
{
constexpr double Mu = 0.02;
constexpr double R = 2;

/** A straight cylinder along x from −10 to 10 (L = 20, sections of 0.5 mm: 40 of them). */
CylinderSpec
AlongX(const std::string & name, const std::optional<RadiusProfile> & muScale, double mu = Mu, double r = R)
{
  CylinderSpec c = StraightCylinder(name, { -10, 0, 0 }, { 10, 0, 0 }, r, r, mu);
  c.muScale = muScale;
  return c;
}

/** 0 on the first half (x < 0), 1 on the second: the knots straddle the section boundary at x = 0,
 * so the mid-distance samples are 0 and 1 on either side of it and the step is exact. */
RadiusProfile
Step()
{
  return RadiusProfile({ { 0.49, 0.0 }, { 0.51, 1.0 } }, ProfileParameter::Distance);
}

/** 0 at x = −10 rising linearly to 1 at x = 10. */
RadiusProfile
Ramp()
{
  return RadiusProfile({ { 0.0, 0.0 }, { 1.0, 1.0 } }, ProfileParameter::Distance);
}

/** The ramp as the sections render it: its value at the middle of the 0.5 mm section holding x. */
double
RampAt(double x)
{
  const double z = x + 10;
  return (std::floor(z / 0.5) * 0.5 + 0.25) / 20;
}

struct Labels
{
  std::vector<float> integrals, depth;
  std::vector<std::int32_t> cylinder;
};

/** Line integrals and both labels of the given views. */
Labels
RenderLabels(Projector & projector,
             const CompiledScene & scene,
             const ProjectionGeometry & geometry,
             unsigned workUnits)
{
  const auto & d = geometry.View(0).Detector();
  const std::size_t n = static_cast<std::size_t>(d.size[0]) * d.size[1] * geometry.NumberOfViews();
  Labels l;
  l.integrals.assign(n, 0.0f);
  l.depth.assign(n, 123.0f); // the projector must write every pixel
  l.cylinder.assign(n, 77);
  auto threader = itk::MultiThreaderBase::New();
  threader->SetMaximumNumberOfThreads(std::max(workUnits, threader->GetMaximumNumberOfThreads()));
  threader->SetNumberOfWorkUnits(workUnits);
  ProjectionTarget target;
  target.lineIntegrals = l.integrals.data();
  target.firstHitDepth = l.depth.data();
  target.firstHitCylinder = l.cylinder.data();
  target.threader = threader;
  projector.Project(scene, geometry, target);
  return l;
}

/** Labels along single rays (one 1×1 view each). */
Labels
RayLabels(const CompiledScene & scene, const std::vector<Ray> & rays, unsigned workUnits = 2)
{
  std::vector<ProjectionView> views;
  for (const Ray & r : rays)
  {
    views.push_back(RayView(r.source, r.end));
  }
  auto projector = ExactProjector::New();
  return RenderLabels(*projector, scene, ProjectionGeometry(views), workUnits);
}

/** The depth output is float: it must be the closed form rounded to float (the projector computes
 * it in double, exact to round-off). */
::testing::AssertionResult
DepthIs(float actual, double expected)
{
  const float rounded = static_cast<float>(expected);
  const double ulp = std::nextafter(rounded, std::numeric_limits<float>::infinity()) - rounded;
  if (std::abs(static_cast<double>(actual) - expected) <= 0.5 * ulp + 1e-9)
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "depth " << actual << ", expected " << expected;
}
} // namespace

// ---------------------------------------------------------------------------------------------
// The bolus.

// A step 0 → 1 at the middle: rays across the right half see the full chord, across the left half
// nothing, along the axis half the unscaled integral, and an oblique ray through the centre half
// its chord. A constant scale folds into μ (the one-μ fast path) and scales exactly.
TEST(Bolus, StepHalvesTheIntegralClosedForm)
{
  const CompiledScene plain(OneObject({ AlongX("c", {}) }), Sections(0.5));
  const CompiledScene step(OneObject({ AlongX("c", Step()) }), Sections(0.5));
  const CompiledScene half(OneObject({ AlongX("c", RadiusProfile(0.5)) }), Sections(0.5));
  const double alpha = 50 * M_PI / 180;
  const std::vector<Ray> rays = {
    Through({ 3.3, 0.7, 0 }, { 0, 0, 1 }),                            // right half, across
    Through({ -3.3, 0.7, 0 }, { 0, 0, 1 }),                           // left half, across
    Through({ 0, 0.3, 0 }, { 1, 0, 0 }),                              // along the axis
    Through({ 0, 0, 0 }, { std::cos(alpha), std::sin(alpha), 0 }),    // oblique, through x = 0
    Through({ 0.6, 0, 0 }, { std::cos(alpha), 0, -std::sin(alpha) }), // oblique, off centre
  };
  const double across = 2 * Mu * std::sqrt(R * R - 0.7 * 0.7);
  const double chord = 2 * R / std::sin(alpha);
  // The off-centre oblique ray crosses the axis at x = 0.6 and spends cos α·t of its length on
  // either side: it leaves the cylinder at x = 0.6 ± R/tan α.
  const double offRight = (0.6 + R / std::tan(alpha)) / std::cos(alpha);
  const std::vector<double> unscaled = Integrals(plain, rays);
  const std::vector<double> stepped = Integrals(step, rays);
  const std::vector<double> halved = Integrals(half, rays);
  const std::vector<double> expectedPlain = { across, across, Mu * 20, Mu * chord, Mu * chord };
  const std::vector<double> expectedStep = { across, 0, Mu * 10, Mu * chord / 2, Mu * offRight };
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(Near(unscaled[n], expectedPlain[n], 1e-6)) << "unscaled, ray " << n;
    EXPECT_TRUE(Near(stepped[n], expectedStep[n], 1e-6)) << "step, ray " << n;
    EXPECT_TRUE(Near(halved[n], 0.5 * expectedPlain[n], 1e-6)) << "constant 0.5, ray " << n;
  }
  EXPECT_TRUE(Near(stepped[2], 0.5 * unscaled[2], 1e-6));
}

// A linear ramp 0 → 1: piecewise constant per section, so a ray across sees the scale of its
// section's middle and the ray along the axis the midpoint sum, which is exact for a linear profile.
TEST(Bolus, RampIsPiecewiseConstantPerSection)
{
  const CompiledScene ramp(OneObject({ AlongX("c", Ramp()) }), Sections(0.5));
  std::vector<Ray> rays = { Through({ 0, -0.4, 0.2 }, { 1, 0, 0 }) };
  std::vector<double> expected = { Mu * 10 };
  for (double x : { -9.6, -3.1, 0.2, 4.4, 9.9 })
  {
    rays.push_back(Through({ x, 0.5, 0 }, { 0, 0, 1 }));
    expected.push_back(2 * Mu * std::sqrt(R * R - 0.25) * RampAt(x));
  }
  const std::vector<double> got = Integrals(ramp, rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_TRUE(Near(got[n], expected[n], 1e-6)) << "ray " << n;
  }
}

// Priority and CSG with a bolus: where a uniform cylinder comes first it keeps its μ; a difference
// removes the subtracted part of the bolus cylinder, weighted by the scale that part would have had.
TEST(Bolus, PriorityAndCsgWeightEachSection)
{
  const double mu2 = 0.05;
  // Crossing cylinder along y at x = 5 (r = 2): covers x ∈ [3, 7] of the axis, all on the right half.
  const auto cross = StraightCylinder("cross", { 5, -10, 0 }, { 5, 10, 0 }, 2, 2, mu2);
  const Ray axis = Through({ 0, 0, 0 }, { 1, 0, 0 });
  // Cross first (one object, then as two objects): it claims [3, 7].
  {
    const CompiledScene scene(OneObject({ cross, AlongX("c", Step()) }), Sections(0.5));
    EXPECT_TRUE(Near(Integrals(scene, { axis })[0], mu2 * 4 + Mu * (10 - 4), 1e-6));
    Scene two = OneObject({ cross });
    two.objects.push_back(OneObject({ AlongX("c", Step()) }).objects[0]);
    two.objects[1].name = "bolus";
    EXPECT_TRUE(Near(Integrals(CompiledScene(two, Sections(0.5)), { axis })[0], mu2 * 4 + Mu * (10 - 4), 1e-6));
  }
  // The bolus cylinder first: it keeps [0, 10] at scale 1 and gives its empty left half away.
  {
    const CompiledScene scene(OneObject({ AlongX("c", Step()), cross }), Sections(0.5));
    EXPECT_TRUE(Near(Integrals(scene, { axis })[0], Mu * 10, 1e-6));
  }
  // c minus a narrower crossing cylinder (r = 1 at x = 5: [4, 6], section boundaries of c), ramped:
  // μ·(∫ z/20 over [0, 20] minus ∫ over z ∈ [14, 16]) = μ·(10 − 1.5).
  {
    const auto hole = StraightCylinder("hole", { 5, -10, 0 }, { 5, 10, 0 }, 1, 1, mu2);
    const auto leaves = std::vector<CsgExpression> { CsgExpression::Leaf("c"), CsgExpression::Leaf("hole") };
    const CompiledScene scene(OneObject({ AlongX("c", Ramp()), hole }, CsgExpression::Make(Op::Difference, leaves)),
                              Sections(0.5));
    EXPECT_TRUE(Near(Integrals(scene, { axis })[0], Mu * (10 - 1.5), 1e-6));
    // And the intersection: just [4, 6].
    const CompiledScene both(OneObject({ AlongX("c", Ramp()), hole }, CsgExpression::Make(Op::Intersection, leaves)),
                             Sections(0.5));
    EXPECT_TRUE(Near(Integrals(both, { axis })[0], Mu * 1.5, 1e-6));
  }
}

// The point sampler, the voxel projector's membership and the exact projector agree on a scaled
// scene (the branching union with a ramp on the trunk and a step on a branch).
TEST(Bolus, PointSamplingAndMembershipAgreeWithExact)
{
  Scene scene = BranchingUnion();
  scene.objects[0].cylinders[0].muScale = RadiusProfile({ { 0.0, 0.2 }, { 1.0, 1.0 } }, ProfileParameter::Distance);
  scene.objects[0].cylinders[1].muScale = RadiusProfile({ { 0.4, 1.0 }, { 0.42, 0.0 } }, ProfileParameter::Distance);
  const CompiledScene compiled(scene, Sections(0.5));
  const CompiledScene unscaled(BranchingUnion(), Sections(0.5));
  DetectorSpec detector;
  detector.size = { 128, 96 };
  detector.spacing = Eigen::Vector2d(0.5, 0.5);
  CArmAngles lao;
  lao.primaryDeg = 35;
  lao.secondaryDeg = 25;
  const ProjectionGeometry geometry({ ProjectionView::FromCArm("LAO35CRA25", lao, detector) });
  auto exact = ExactProjector::New();
  exact->SetSupersampling(2);
  auto sampled = PointSamplingProjector::New();
  sampled->SetDelta(0.1);
  const auto reference = Render(*exact, compiled, geometry, 2);
  const auto estimate = Render(*sampled, compiled, geometry, 2);
  const auto full = Render(*exact, unscaled, geometry, 2);
  EXPECT_LT(RelativeL1(estimate, reference), 0.03);
  double sumExact = 0, sumSampled = 0, sumFull = 0;
  for (std::size_t i = 0; i < reference.size(); ++i)
  {
    sumExact += reference[i];
    sumSampled += estimate[i];
    sumFull += full[i];
  }
  EXPECT_NEAR(sumSampled, sumExact, 0.01 * sumExact);
  EXPECT_LT(sumExact, 0.9 * sumFull); // the bolus did change the image
  // Membership (what the voxeliser samples) gives μ·muScale of the section that renders the point.
  const SectionIndex index(compiled.Sections());
  const SceneMembership membership(compiled, index);
  int checked = 0;
  for (const Section & s : compiled.Sections())
  {
    const Eigen::Vector3d mid = 0.5 * (s.p1 + s.p2);
    const int rendering = membership.RenderingSection(mid);
    ASSERT_GE(rendering, 0);
    const Section & r = compiled.Sections()[rendering];
    EXPECT_DOUBLE_EQ(membership.MuAt(mid), compiled.Cylinders()[r.cylinder].Mu() * r.muScale);
    checked += r.muScale != 1 ? 1 : 0;
  }
  EXPECT_GT(checked, 50);
}

TEST(Bolus, BitIdenticalAcrossThreadCounts)
{
  Scene scene = BranchingUnion();
  scene.objects[0].cylinders[0].muScale = Ramp();
  scene.objects[0].cylinders[2].muScale = Step();
  const CompiledScene compiled(scene, Sections(0.5));
  const ProjectionGeometry geometry({ PAView(64, 48, 0.8) });
  auto projector = ExactProjector::New();
  projector->SetSupersampling(2);
  const auto one = Render(*projector, compiled, geometry, 1);
  const auto four = Render(*projector, compiled, geometry, 4);
  EXPECT_EQ(0, std::memcmp(one.data(), four.data(), one.size() * sizeof(float)));
  auto bvh = ExactProjector::New();
  bvh->SetSupersampling(2);
  bvh->SetCandidateSearch(ExactProjector::CandidateSearch::Bvh);
  const auto viaBvh = Render(*bvh, compiled, geometry, 3);
  EXPECT_EQ(0, std::memcmp(one.data(), viaBvh.data(), one.size() * sizeof(float)));
}

// ---------------------------------------------------------------------------------------------
// Labels.

// Depth of the first hit against closed forms: a ray across the cylinder enters its wall at
// z = −√(R² − b²); a ray along the axis enters through the end face x = −10; an oblique ray
// through the axis enters where its distance from the axis reaches R.
TEST(FirstHit, DepthMatchesClosedForms)
{
  const CompiledScene scene(OneObject({ AlongX("c", {}) }), Sections(0.5));
  const double b = 0.9, alpha = 35 * M_PI / 180;
  const std::vector<Ray> rays = {
    Through({ 2.2, b, 0 }, { 0, 0, 1 }),
    Through({ 0, 0.4, -0.3 }, { 1, 0, 0 }),
    Through({ 1.3, 0, 0 }, { std::cos(alpha), 0, std::sin(alpha) }),
  };
  const Labels l = RayLabels(scene, rays);
  // Through() starts each ray 800 mm before its point x.
  EXPECT_TRUE(DepthIs(l.depth[0], 800 - std::sqrt(R * R - b * b)));
  EXPECT_TRUE(DepthIs(l.depth[1], 800 - 10));
  EXPECT_TRUE(DepthIs(l.depth[2], 800 - R / std::sin(alpha)));
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_EQ(l.cylinder[n], 0) << "ray " << n;
    EXPECT_GT(l.integrals[n], 0) << "ray " << n;
  }
}

// Two overlapping cylinders: the label is the one the ray meets first, whatever the priority;
// where both start at the same point (identical cylinders) it is the first in priority order.
TEST(FirstHit, FrontCylinderAlongTheRayAndPriorityOnTies)
{
  const auto a = StraightCylinder("a", { -12, 0, 0 }, { 12, 0, 0 }, 3, 3, 0.02);
  const auto b = StraightCylinder("b", { 0, -12, 0 }, { 0, 12, 0 }, 2.5, 2.5, 0.05);
  const std::vector<Ray> rays = {
    Through({ 0, 0, 0 }, { 0, 0, 1 }),   // meets a (r 3) before b (r 2.5)
    Through({ 0, 0, 1.1 }, { 0, 1, 0 }), // along b: its end face at y = −12 comes first
    Through({ 0, 0, 0.2 }, { 1, 0, 0 }), // along a: its end face at x = −12
    Through({ 30, 30, 0 }, { 0, 0, 1 }), // misses
  };
  const std::vector<double> depths = { 800 - 3, 800 - 12, 800 - 12, 0 };
  for (const bool aFirst : { true, false })
  {
    const int ia = aFirst ? 0 : 1, ib = aFirst ? 1 : 0;
    const std::vector<int> labels = { ia, ib, ia, -1 };
    Scene scene = aFirst ? OneObject({ a, b }) : OneObject({ b, a });
    Scene sameMu = aFirst ? OneObject({ a, b }) : OneObject({ b, a });
    sameMu.objects[0].cylinders[0].mu = sameMu.objects[0].cylinders[1].mu = 0.03; // the one-μ fast path
    Scene twoObjects = scene;
    twoObjects.objects.push_back(twoObjects.objects[0]);
    twoObjects.objects[0].cylinders.pop_back();
    twoObjects.objects[1].cylinders.erase(twoObjects.objects[1].cylinders.begin());
    twoObjects.objects[1].name = "second";
    // An intersection with a box-like third cylinder containing everything keeps the same labels
    // through the general (CSG) path.
    Scene csg = scene;
    csg.objects[0].cylinders.push_back(StraightCylinder("all", { 0, 0, -20 }, { 0, 0, 20 }, 19, 19, 0.01));
    csg.objects[0].expression =
      CsgExpression::Make(Op::Intersection,
                          { CsgExpression::Make(Op::Union, { CsgExpression::Leaf("a"), CsgExpression::Leaf("b") }),
                            CsgExpression::Leaf("all") });
    for (const Scene * s : { &scene, &sameMu, &twoObjects, &csg })
    {
      const CompiledScene compiled(*s, Sections(0.5));
      const Labels l = RayLabels(compiled, rays);
      for (std::size_t n = 0; n < rays.size(); ++n)
      {
        EXPECT_EQ(l.cylinder[n], labels[n]) << "a first " << aFirst << ", ray " << n;
        EXPECT_TRUE(DepthIs(l.depth[n], depths[n])) << "a first " << aFirst << ", ray " << n;
      }
    }
  }
  // Identical cylinders: both enter at the same point; the first in priority wins, in every path.
  const auto twin = StraightCylinder("twin", { -12, 0, 0 }, { 12, 0, 0 }, 3, 3, 0.07);
  for (const bool general : { false, true })
  {
    Scene s = OneObject({ a, twin });
    if (general)
    {
      s.objects[0].expression =
        CsgExpression::Make(Op::Intersection, { CsgExpression::Leaf("a"), CsgExpression::Leaf("twin") });
    }
    const Labels l = RayLabels(CompiledScene(s, Sections(0.5)), { rays[0], rays[2] });
    EXPECT_EQ(l.cylinder[0], 0);
    EXPECT_EQ(l.cylinder[1], 0);
  }
}

// A difference: the first hit skips the subtracted part. c along x minus a cylinder along y whose
// axis is at z = −2 (r 2.5): the ray up the z axis is inside c for z ∈ [−2, 2] and inside the
// subtracted part for z ∈ [−4.5, 0.5], so its first point is z = 0.5; the union starts at −4.5.
TEST(FirstHit, DifferenceSkipsTheSubtractedPart)
{
  const auto c = AlongX("c", {});
  const auto hole = StraightCylinder("hole", { 0, -12, -2 }, { 0, 12, -2 }, 2.5, 2.5, 0.05);
  const auto leaves = std::vector<CsgExpression> { CsgExpression::Leaf("c"), CsgExpression::Leaf("hole") };
  const Ray up = Through({ 0, 0, 0 }, { 0, 0, 1 });
  const CompiledScene difference(OneObject({ c, hole }, CsgExpression::Make(Op::Difference, leaves)), Sections(0.5));
  const Labels d = RayLabels(difference, { up });
  EXPECT_EQ(d.cylinder[0], 0);
  EXPECT_TRUE(DepthIs(d.depth[0], 800 + 0.5));
  EXPECT_TRUE(Near(d.integrals[0], Mu * 1.5, 1e-6));
  const CompiledScene united(OneObject({ c, hole }), Sections(0.5));
  const Labels u = RayLabels(united, { up });
  EXPECT_EQ(u.cylinder[0], 1);
  EXPECT_TRUE(DepthIs(u.depth[0], 800 - 4.5));
  // A later object behind the difference: still the difference's point (z = 0.5 < 3).
  Scene behind = OneObject({ c, hole }, CsgExpression::Make(Op::Difference, leaves));
  behind.objects.push_back(OneObject({ StraightCylinder("far", { -5, 0, 4 }, { 5, 0, 4 }, 1, 1, 0.01) }).objects[0]);
  behind.objects[1].name = "far";
  const Labels b = RayLabels(CompiledScene(behind, Sections(0.5)), { up });
  EXPECT_EQ(b.cylinder[0], 0);
  EXPECT_TRUE(DepthIs(b.depth[0], 800 + 0.5));
}

// The labels describe the lumen, not the contrast: a bolus that has not arrived (scale 0) leaves
// the label and depth as they were while the line integral drops.
TEST(FirstHit, IgnoresTheBolus)
{
  const std::vector<Ray> rays = { Through({ -3.3, 0.7, 0 }, { 0, 0, 1 }), Through({ 0, 0.3, 0 }, { 1, 0, 0 }) };
  const Labels plain = RayLabels(CompiledScene(OneObject({ AlongX("c", {}) }), Sections(0.5)), rays);
  const Labels step = RayLabels(CompiledScene(OneObject({ AlongX("c", Step()) }), Sections(0.5)), rays);
  const Labels empty = RayLabels(CompiledScene(OneObject({ AlongX("c", RadiusProfile(0.0)) }), Sections(0.5)), rays);
  for (std::size_t n = 0; n < rays.size(); ++n)
  {
    EXPECT_EQ(step.depth[n], plain.depth[n]);
    EXPECT_EQ(step.cylinder[n], 0);
    EXPECT_EQ(empty.depth[n], plain.depth[n]);
    EXPECT_EQ(empty.cylinder[n], 0);
    EXPECT_EQ(empty.integrals[n], 0.0f);
  }
  EXPECT_EQ(step.integrals[0], 0.0f);
  EXPECT_TRUE(Near(step.integrals[1], 0.5 * plain.integrals[1], 1e-6));
}

// On whole detectors: misses are 0 / −1 and hits have a label exactly where the line integral is
// positive (k = 1); the labels are the pixel-centre ray's whatever the supersampling, and the same
// for any number of threads and either candidate search.
TEST(FirstHit, WholeViewsAreConsistentAndDeterministic)
{
  // The branching union, then a CSG object (a cylinder with a notch cut out of it): both label paths.
  Scene scene = BranchingUnion();
  scene.objects.push_back(
    OneObject({ StraightCylinder("apart", { -18, 0, 10 }, { 18, 0, 10 }, 2, 2, 0.03),
                StraightCylinder("notch", { 0, -10, 11 }, { 0, 10, 11 }, 1.5, 1.5, 0.05) },
              CsgExpression::Make(Op::Difference, { CsgExpression::Leaf("apart"), CsgExpression::Leaf("notch") }))
      .objects[0]);
  scene.objects[1].name = "notched";
  const CompiledScene compiled(scene, Sections(0.5));
  DetectorSpec detector;
  detector.size = { 72, 56 };
  detector.spacing = Eigen::Vector2d(0.9, 0.9);
  CArmAngles lao;
  lao.primaryDeg = 30;
  lao.secondaryDeg = 20;
  const ProjectionGeometry geometry({ PAView(72, 56, 0.9), ProjectionView::FromCArm("LAO30CRA20", lao, detector) });
  auto projector = ExactProjector::New();
  const Labels one = RenderLabels(*projector, compiled, geometry, 1);
  const std::vector<float> integralsOnly = Render(*projector, compiled, geometry, 1);
  EXPECT_EQ(0, std::memcmp(one.integrals.data(), integralsOnly.data(), integralsOnly.size() * sizeof(float)));
  int hits = 0, misses = 0;
  std::vector<int> perCylinder(compiled.Cylinders().size(), 0);
  for (std::size_t i = 0; i < one.integrals.size(); ++i)
  {
    if (one.integrals[i] > 0)
    {
      ++hits;
      ASSERT_GE(one.cylinder[i], 0);
      ASSERT_LT(one.cylinder[i], static_cast<int>(compiled.Cylinders().size()));
      ++perCylinder[one.cylinder[i]];
      EXPECT_GT(one.depth[i], 700);
      EXPECT_LT(one.depth[i], 900);
    }
    else
    {
      ++misses;
      EXPECT_EQ(one.cylinder[i], -1);
      EXPECT_EQ(one.depth[i], 0.0f);
    }
  }
  EXPECT_GT(hits, 200);
  EXPECT_GT(misses, 200);
  for (std::size_t c = 0; c < 4; ++c)
  {
    EXPECT_GT(perCylinder[c], 0) << "cylinder " << c;
  }
  EXPECT_EQ(perCylinder[4], 0); // the notch is only subtracted
  const Labels four = RenderLabels(*projector, compiled, geometry, 4);
  EXPECT_EQ(0, std::memcmp(one.depth.data(), four.depth.data(), one.depth.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(one.cylinder.data(), four.cylinder.data(), one.cylinder.size() * sizeof(std::int32_t)));
  projector->SetSupersampling(3);
  const Labels k3 = RenderLabels(*projector, compiled, geometry, 4);
  EXPECT_EQ(0, std::memcmp(one.depth.data(), k3.depth.data(), one.depth.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(one.cylinder.data(), k3.cylinder.data(), one.cylinder.size() * sizeof(std::int32_t)));
  auto bvh = ExactProjector::New();
  bvh->SetCandidateSearch(ExactProjector::CandidateSearch::Bvh);
  bvh->SetSupersampling(2);
  const Labels viaBvh = RenderLabels(*bvh, compiled, geometry, 2);
  EXPECT_EQ(0, std::memcmp(one.depth.data(), viaBvh.depth.data(), one.depth.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(one.cylinder.data(), viaBvh.cylinder.data(), one.cylinder.size() * sizeof(std::int32_t)));
}

TEST(FirstHit, OtherProjectorsRefuse)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  const ProjectionGeometry geometry({ PAView(8, 8, 1.0) });
  auto sampled = PointSamplingProjector::New();
  EXPECT_THROW(RenderLabels(*sampled, scene, geometry, 1), std::invalid_argument);
  auto voxel = VoxelProjector::New();
  EXPECT_THROW(RenderLabels(*voxel, scene, geometry, 1), std::invalid_argument);
}

// Through the filter: the labels are outputs 1 and 2 only while requested; output 0 is the same
// stack with or without them, and the labels equal the projector's.
TEST(FirstHit, VesselProjectionImageFilterOutputs)
{
  auto scene = std::make_shared<const CompiledScene>(BranchingUnion(), Sections(0.5));
  const ProjectionGeometry geometry({ PAView(40, 30, 1.5) });
  auto projector = ExactProjector::New();
  auto filter = VesselProjectionImageFilter::New();
  filter->SetScene(scene);
  filter->SetGeometry(geometry);
  filter->SetProjector(projector);
  filter->SetNumberOfWorkUnits(2);
  EXPECT_FALSE(filter->GetComputeLabels());
  EXPECT_EQ(filter->GetNumberOfIndexedOutputs(), 1u);
  EXPECT_EQ(filter->GetFirstHitDepthOutput(), nullptr);
  EXPECT_EQ(filter->GetFirstHitCylinderOutput(), nullptr);
  filter->Update();
  auto * const stack = filter->GetOutput();
  const std::vector<float> plain(filter->GetOutput()->GetBufferPointer(),
                                 filter->GetOutput()->GetBufferPointer() + 40 * 30);

  filter->ComputeLabelsOn();
  EXPECT_EQ(filter->GetNumberOfIndexedOutputs(), 3u);
  filter->Update();
  auto * output = filter->GetOutput();
  EXPECT_EQ(output, stack); // the default output is still output 0, the same object
  EXPECT_EQ(output, filter->GetOutput(0));
  EXPECT_EQ(0, std::memcmp(plain.data(), output->GetBufferPointer(), plain.size() * sizeof(float)));
  auto * depth = filter->GetFirstHitDepthOutput();
  auto * cylinder = filter->GetFirstHitCylinderOutput();
  ASSERT_NE(depth, nullptr);
  ASSERT_NE(cylinder, nullptr);
  EXPECT_EQ(depth->GetLargestPossibleRegion(), output->GetLargestPossibleRegion());
  EXPECT_EQ(cylinder->GetBufferedRegion(), output->GetBufferedRegion());
  EXPECT_EQ(cylinder->GetSpacing(), output->GetSpacing());
  EXPECT_EQ(depth->GetOrigin(), output->GetOrigin());
  const Labels direct = RenderLabels(*projector, *scene, geometry, 1);
  EXPECT_EQ(0, std::memcmp(direct.depth.data(), depth->GetBufferPointer(), direct.depth.size() * sizeof(float)));
  EXPECT_EQ(
    0,
    std::memcmp(direct.cylinder.data(), cylinder->GetBufferPointer(), direct.cylinder.size() * sizeof(std::int32_t)));
  int labelled = 0;
  for (std::int32_t c : direct.cylinder)
    labelled += c >= 0 ? 1 : 0;
  EXPECT_GT(labelled, 20);

  // A projector without labels fails the update with an ITK exception.
  auto sampled = PointSamplingProjector::New();
  sampled->SetDelta(0.2);
  filter->SetProjector(sampled);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);

  filter->SetProjector(projector);
  filter->ComputeLabelsOff();
  EXPECT_EQ(filter->GetNumberOfIndexedOutputs(), 1u);
  EXPECT_EQ(filter->GetFirstHitDepthOutput(), nullptr);
  filter->Update();
  EXPECT_EQ(0, std::memcmp(plain.data(), filter->GetOutput()->GetBufferPointer(), plain.size() * sizeof(float)));
}
