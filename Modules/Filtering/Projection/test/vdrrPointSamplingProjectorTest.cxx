#include "vdrrPointSamplingProjector.h"
#include "vdrrProjectorTestScenes.h"
#include "vdrrSectionIndex.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace vdrr;
using namespace vdrr::test;

namespace
{

SideOnError
SideOn(double delta)
{
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(delta);
  // Within 2ρ of the silhouette the droplets' blur (ρ) dominates by construction.
  return SideOnCylinderError(*projector, 2 * projector->GetEffectiveDropletRadius(), 10);
}

} // namespace

// Documentation/Method.md §7: the weighted droplet sum estimates the line integral. Its error on one ray is a
// lattice quadrature error of the droplet kernel, whose mean falls with δ (measured 0.61%, 0.36%,
// 0.22% at δ = 0.2, 0.1, 0.05) while single pixels keep a residue of about 1% from the kernel's
// sqrt edge; hence the per-pixel bounds of 3% at δ = 0.1 (r/20) and 2% at δ = 0.05, and the
// requirement that the mean error falls as δ is halved.
TEST(PointSamplingProjector, SideOnCylinderMatchesClosedFormAndConverges)
{
  const SideOnError coarse = SideOn(0.2);
  const SideOnError medium = SideOn(0.1);
  const SideOnError fine = SideOn(0.05);
  EXPECT_GT(fine.pixels, 20);
  EXPECT_LT(medium.maxRelative, 0.03);
  EXPECT_LT(fine.maxRelative, 0.02);
  EXPECT_LT(medium.meanRelative, coarse.meanRelative);
  EXPECT_LT(fine.meanRelative, medium.meanRelative);
  std::cout << "side-on mean relative error: delta 0.2 " << coarse.meanRelative << ", 0.1 " << medium.meanRelative
            << ", 0.05 " << fine.meanRelative << " (max " << coarse.maxRelative << ", " << medium.maxRelative << ", "
            << fine.maxRelative << ")\n";
}

// In a (nearly) parallel beam Σ p · pixel area (at the object) = μ · volume (Documentation/Method.md §7). The
// pixel pitch (0.13 mm at the object, as for the coronary views) is below the droplet diameter and
// incommensurate with δ: a pixel grid much coarser than a droplet samples each footprint at a few
// fixed offsets and the identity then holds only to about 1%.
TEST(PointSamplingProjector, ParallelBeamConservesMuTimesVolume)
{
  const double mu = 0.03;
  const double r0 = 3, r1 = 2, length = 20;
  const CompiledScene scene(OneObject({ StraightCylinder("frustum", { -10, 0, 0 }, { 10, 0, 0 }, r0, r1, mu) }),
                            Sections(0.5));
  const double sod = 1.0e5, sid = sod + 50;
  const ProjectionGeometry geometry({ PAView(221, 221, 0.13, sid, sod) });
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(0.1);
  const std::vector<float> image = Render(*projector, scene, geometry, 2);
  double sum = 0;
  for (float p : image)
  {
    sum += p;
  }
  const double magnification = sid / sod;
  const double pixelAreaAtObject = 0.13 * 0.13 / (magnification * magnification);
  const double volume = M_PI * length * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
  const double latticeVolume = static_cast<double>(projector->GetStatistics().samplesAccepted) * 1e-3;
  EXPECT_NEAR(sum * pixelAreaAtObject, mu * volume, 0.01 * mu * volume);
  EXPECT_NEAR(sum * pixelAreaAtObject, mu * latticeVolume, 0.005 * mu * latticeVolume);
}

namespace
{
/** Lattice points in the union of the rendered sections, counted by brute force over all sections. */
std::uint64_t
BruteForceUnionCount(const CompiledScene & scene, double delta)
{
  Eigen::AlignedBox3d box = scene.Bounds();
  std::uint64_t count = 0;
  const Eigen::Vector3d lo = (box.min() / delta).array().floor();
  const Eigen::Vector3d hi = (box.max() / delta).array().ceil();
  for (double k = lo.z(); k <= hi.z(); ++k)
    for (double j = lo.y(); j <= hi.y(); ++j)
      for (double i = lo.x(); i <= hi.x(); ++i)
      {
        const Eigen::Vector3d x(i * delta, j * delta, k * delta);
        for (const Section & s : scene.Sections())
        {
          if (s.Contains(x))
          {
            ++count;
            break;
          }
        }
      }
  return count;
}
} // namespace

// Documentation/Method.md §6: every lattice point of the union is rendered exactly once.
TEST(PointSamplingProjector, OverlappingUnionRendersEachLatticePointOnce)
{
  const double delta = 0.25;
  const CompiledScene scene(BranchingUnion(), Sections(1.0));
  const ProjectionGeometry geometry({ PAView(33, 33, 2.0) });
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(delta);
  Render(*projector, scene, geometry, 2);
  const std::uint64_t expected = BruteForceUnionCount(scene, delta);
  EXPECT_EQ(projector->GetStatistics().samplesAccepted, expected);

  // The debugging mode without exclusion counts the overlaps again.
  projector->SetExclusion(false);
  Render(*projector, scene, geometry, 2);
  EXPECT_GT(projector->GetStatistics().samplesAccepted, expected + expected / 20);
}

// Objects combine by first-wins priority: a second object overlapping the first adds only its own part.
TEST(PointSamplingProjector, LaterObjectsAddOnlyWhatEarlierOnesLeft)
{
  const double delta = 0.25;
  Scene scene = BranchingUnion();
  Scene second = OneObject({ StraightCylinder("crossing", { 0, -15, 0 }, { 0, 15, 0 }, 2, 2, 0.05) });
  scene.objects.push_back(second.objects[0]);
  const CompiledScene compiled(scene, Sections(1.0));
  const ProjectionGeometry geometry({ PAView(33, 33, 2.0) });
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(delta);
  Render(*projector, compiled, geometry, 2);
  EXPECT_EQ(projector->GetStatistics().samplesAccepted, BruteForceUnionCount(compiled, delta));
}

namespace
{
/** Lattice points satisfying `inside`, over the scene bounds. */
template<typename TPredicate>
std::uint64_t
BruteForceCount(const CompiledScene & scene, double delta, TPredicate inside)
{
  const Eigen::Vector3d lo = (scene.Bounds().min() / delta).array().floor();
  const Eigen::Vector3d hi = (scene.Bounds().max() / delta).array().ceil();
  std::uint64_t count = 0;
  for (double k = lo.z(); k <= hi.z(); ++k)
    for (double j = lo.y(); j <= hi.y(); ++j)
      for (double i = lo.x(); i <= hi.x(); ++i)
        count += inside(Eigen::Vector3d(i * delta, j * delta, k * delta)) ? 1 : 0;
  return count;
}

bool
InCylinder(const CompiledScene & scene, int c, const Eigen::Vector3d & x)
{
  const auto [first, last] = scene.CylinderSections(c);
  for (int s = first; s < last; ++s)
    if (scene.Sections()[s].Contains(x))
      return true;
  return false;
}
} // namespace

TEST(PointSamplingProjector, IntersectionAndDifferenceRenderExactlyTheirPoints)
{
  const double delta = 0.25;
  using Op = CsgExpression::Op;
  const auto a = StraightCylinder("a", { -12, 0, 0 }, { 12, 0, 0 }, 3, 3, 0.02);
  const auto b = StraightCylinder("b", { 0, -12, 0 }, { 0, 12, 0 }, 2.5, 2.5, 0.04);
  const ProjectionGeometry geometry({ PAView(33, 33, 2.0) });
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(delta);

  const CompiledScene intersection(
    OneObject({ a, b }, CsgExpression::Make(Op::Intersection, { CsgExpression::Leaf("a"), CsgExpression::Leaf("b") })),
    Sections(1.0));
  Render(*projector, intersection, geometry, 2);
  const auto inBoth = [&](const Eigen::Vector3d & x)
  { return InCylinder(intersection, 0, x) && InCylinder(intersection, 1, x); };
  EXPECT_EQ(projector->GetStatistics().samplesAccepted, BruteForceCount(intersection, delta, inBoth));
  EXPECT_GT(projector->GetStatistics().samplesAccepted, 1000u);

  const CompiledScene difference(
    OneObject({ a, b }, CsgExpression::Make(Op::Difference, { CsgExpression::Leaf("a"), CsgExpression::Leaf("b") })),
    Sections(1.0));
  Render(*projector, difference, geometry, 2);
  const auto aNotB = [&](const Eigen::Vector3d & x)
  { return InCylinder(difference, 0, x) && !InCylinder(difference, 1, x); };
  EXPECT_EQ(projector->GetStatistics().samplesAccepted, BruteForceCount(difference, delta, aNotB));
}

// The result does not depend on the number of threads: bit-identical stacks.
TEST(PointSamplingProjector, BitIdenticalAcrossThreadCounts)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  DetectorSpec detector;
  detector.size = { 96, 80 };
  detector.spacing = Eigen::Vector2d(0.8, 0.8);
  CArmAngles lao;
  lao.primaryDeg = 30;
  lao.secondaryDeg = 20;
  const ProjectionGeometry geometry({ PAView(96, 80, 0.8), ProjectionView::FromCArm("LAO30CRA20", lao, detector) });
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(0.2);
  projector->SetMaximumPointsPerBatch(200000); // several batches
  const auto one = Render(*projector, scene, geometry, 1);
  const auto two = Render(*projector, scene, geometry, 2);
  const auto eight = Render(*projector, scene, geometry, 8);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(0, std::memcmp(one.data(), two.data(), one.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(one.data(), eight.data(), one.size() * sizeof(float)));
  double sum = 0;
  for (float p : one)
    sum += p;
  EXPECT_GT(sum, 0);
}

// Several views in one pass give each view exactly what rendering it alone gives.
TEST(PointSamplingProjector, MultiViewEqualsSingleViews)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  DetectorSpec detector;
  detector.size = { 64, 64 };
  detector.spacing = Eigen::Vector2d(1.0, 1.0);
  std::vector<ProjectionView> views;
  for (double primary : { -40.0, 0.0, 55.0 })
  {
    CArmAngles a;
    a.primaryDeg = primary;
    a.secondaryDeg = primary / 3;
    views.push_back(ProjectionView::FromCArm("v", a, detector));
  }
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(0.2);
  const auto all = Render(*projector, scene, ProjectionGeometry(views), 2);
  for (std::size_t v = 0; v < views.size(); ++v)
  {
    const auto single = Render(*projector, scene, ProjectionGeometry({ views[v] }), 2);
    EXPECT_EQ(0, std::memcmp(single.data(), all.data() + v * single.size(), single.size() * sizeof(float)))
      << "view " << v;
  }
}

TEST(PointSamplingProjector, RejectsBadParameters)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  const ProjectionGeometry geometry({ PAView(8, 8, 1.0) });
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(-1);
  EXPECT_THROW(Render(*projector, scene, geometry, 1), std::invalid_argument);
  projector->SetDelta(std::nan(""));
  EXPECT_THROW(Render(*projector, scene, geometry, 1), std::invalid_argument);
  projector->SetDelta(1e-4);
  EXPECT_GT(projector->EstimateSamples(scene), 1e12); // refused by applications before any work
}
