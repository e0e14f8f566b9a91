#include "vdrrVoxelProjector.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrProjectorTestScenes.h"
#include "vdrrSceneMembership.h"
#include "vdrrSceneVoxelizer.h"
#include "vdrrVesselProjectionImageFilter.h"

#include "itkImageRegionConstIterator.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <sstream>

using namespace vdrr;
using namespace vdrr::test;

namespace
{

itk::MultiThreaderBase::Pointer
Threader(unsigned workUnits)
{
  auto threader = itk::MultiThreaderBase::New();
  threader->SetMaximumNumberOfThreads(std::max(workUnits, threader->GetMaximumNumberOfThreads()));
  threader->SetNumberOfWorkUnits(workUnits);
  return threader;
}

double
SumOf(const std::vector<float> & image)
{
  double sum = 0;
  for (float p : image)
    sum += p;
  return sum;
}

/** Σ μ·h³ over the volume: the μ-weighted volume the voxels hold. */
double
MuVolume(const VoxelImageType & volume)
{
  double sum = 0;
  itk::ImageRegionConstIterator<VoxelImageType> it(&volume, volume.GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it)
    sum += it.Get();
  const auto s = volume.GetSpacing();
  return sum * s[0] * s[1] * s[2];
}

/** Within `band` of the silhouette the chord is a few voxels long and partial volume plus linear
 * interpolation blur the edge by construction. */
SideOnError
SideOn(double voxelSize, double band)
{
  auto projector = VoxelProjector::New();
  projector->SetVoxelSize(voxelSize);
  return SideOnCylinderError(*projector, band, 5);
}

} // namespace

// The caster returns Σ μ(sample)·Δs with Δs the distance between its samples (one per voxel plane),
// already p = Σ μ·L: no calibration factor. Its error on a ray is that of the partial-volume voxels
// and of linear interpolation between them; measured on the same 81 pixels (away from the
// silhouette by r/5): max 4.8%, 1.3%, 0.32% and mean 0.99%, 0.23%, 0.12% at h = r/5, r/10, r/20.
// Hence the bounds 2% at h = r/10 and 0.5% at h = r/20, and a mean error that falls as h halves.
TEST(VoxelProjector, SideOnCylinderMatchesClosedFormAndConverges)
{
  const double band = 0.4;
  const SideOnError coarse = SideOn(0.4, band);
  const SideOnError medium = SideOn(0.2, band);
  const SideOnError fine = SideOn(0.1, band);
  EXPECT_GT(fine.pixels, 50);
  EXPECT_EQ(coarse.pixels, fine.pixels);
  EXPECT_LT(medium.maxRelative, 0.02);
  EXPECT_LT(fine.maxRelative, 0.005);
  EXPECT_LT(medium.meanRelative, coarse.meanRelative);
  EXPECT_LT(fine.meanRelative, medium.meanRelative);
  std::cout << "side-on mean relative error: h 0.4 " << coarse.meanRelative << ", 0.2 " << medium.meanRelative
            << ", 0.1 " << fine.meanRelative << " (max " << coarse.maxRelative << ", " << medium.maxRelative << ", "
            << fine.maxRelative << ")\n";
}

// In a (nearly) parallel beam Σ p · pixel area (at the object) = μ · volume. Measured 0.28% at
// h = 0.4 and 0.12% at h = 0.2, mostly the partial-volume estimate of the volume itself (which
// the voxels hold to the same 0.27% and 0.12%).
TEST(VoxelProjector, ParallelBeamConservesMuTimesVolume)
{
  const double mu = 0.03;
  const double r0 = 3, r1 = 2, length = 20;
  const CompiledScene scene(OneObject({ StraightCylinder("frustum", { -10, 0, 0 }, { 10, 0, 0 }, r0, r1, mu) }),
                            Sections(0.5));
  const double sod = 1.0e5, sid = sod + 50;
  const ProjectionGeometry geometry({ PAView(221, 221, 0.13, sid, sod) });
  auto projector = VoxelProjector::New();
  projector->SetVoxelSize(0.2);
  const std::vector<float> image = Render(*projector, scene, geometry, 2);
  const double magnification = sid / sod;
  const double pixelAreaAtObject = 0.13 * 0.13 / (magnification * magnification);
  const double volume = M_PI * length * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
  EXPECT_NEAR(SumOf(image) * pixelAreaAtObject, mu * volume, 0.02 * mu * volume);
  EXPECT_NEAR(SumOf(image) * pixelAreaAtObject, mu * volume, 0.005 * mu * volume); // what it does today
  const VoxelImageType::Pointer voxels = VoxelizeScene(scene, 0.2, 3, Threader(2));
  EXPECT_NEAR(MuVolume(*voxels), mu * volume, 0.005 * mu * volume);
}

namespace
{
bool
InCylinder(const CompiledScene & scene, int c, const Eigen::Vector3d & x)
{
  const auto [first, last] = scene.CylinderSections(c);
  for (int s = first; s < last; ++s)
    if (scene.Sections()[s].Contains(x))
      return true;
  return false;
}

/** μ at x by the rule of Documentation/Method.md §6 written out directly: the first object whose expression
 * contains x, and in it the first rendered cylinder that contains x. */
double
BruteForceMu(const CompiledScene & scene, const Eigen::Vector3d & x)
{
  for (const auto & object : scene.Objects())
  {
    const auto inside = [&](int c) { return InCylinder(scene, c, x); };
    if (!object.expression.Evaluate(inside))
      continue;
    for (int c : object.cylinders)
    {
      const auto [first, last] = scene.CylinderSections(c);
      if (first < last && scene.Sections()[first].rendered && inside(c))
        return scene.Cylinders()[c].Mu();
    }
  }
  return 0;
}

/** A union, then a difference overlapping it, then a cylinder crossing both: every rule at once. */
Scene
MixedScene()
{
  using Op = CsgExpression::Op;
  Scene scene = BranchingUnion();
  Scene difference =
    OneObject({ StraightCylinder("outer", { -6, -12, 0 }, { -6, 12, 0 }, 3, 3, 0.05),
                StraightCylinder("lumen", { -6, -14, 0 }, { -6, 14, 0 }, 1.5, 1.5, 0.07) },
              CsgExpression::Make(Op::Difference, { CsgExpression::Leaf("outer"), CsgExpression::Leaf("lumen") }));
  difference.objects[0].name = "pipe";
  scene.objects.push_back(difference.objects[0]);
  Scene crossing = OneObject({ StraightCylinder("crossing", { -15, 0, -8 }, { 15, 0, 8 }, 1.6, 1.6, 0.09) });
  crossing.objects[0].name = "crossing";
  scene.objects.push_back(crossing.objects[0]);
  return scene;
}
} // namespace

// SceneMembership::MuAt is the exactly-once, first-wins rule: compare it with the rule written out.
TEST(SceneMembership, MuAtFollowsFirstWinsAndCsg)
{
  const CompiledScene scene(MixedScene(), Sections(1.0));
  const SectionIndex index(scene.Sections());
  const SceneMembership membership(scene, index);
  const Eigen::AlignedBox3d box = scene.Bounds();
  std::uint64_t inside = 0, seen[4] = { 0, 0, 0, 0 };
  const double step = 0.37; // incommensurate with the section length and the cylinders
  for (double z = box.min().z(); z <= box.max().z(); z += step)
    for (double y = box.min().y(); y <= box.max().y(); y += step)
      for (double x = box.min().x(); x <= box.max().x(); x += step)
      {
        const Eigen::Vector3d p(x, y, z);
        const double expected = BruteForceMu(scene, p);
        ASSERT_EQ(membership.MuAt(p), expected) << "at " << p.transpose();
        inside += expected > 0;
        for (int o = 0; o < 4; ++o)
          seen[o] += expected == std::vector<double> { 0.02, 0.03, 0.05, 0.09 }[o];
      }
  EXPECT_GT(inside, 10000u);
  for (int o = 0; o < 4; ++o)
    EXPECT_GT(seen[o], 100u) << "μ " << o;
}

// With one sample per voxel and h = δ the voxel centres are the point sampler's lattice points, so
// the occupied voxels are exactly the lattice points it renders, each with its cylinder's μ.
TEST(SceneVoxelizer, CentreSamplesAreThePointSamplersLattice)
{
  const double delta = 0.25;
  const CompiledScene scene(MixedScene(), Sections(1.0));
  auto sampler = PointSamplingProjector::New();
  sampler->SetDelta(delta);
  Render(*sampler, scene, ProjectionGeometry({ PAView(33, 33, 2.0) }), 2);
  VoxelizationStatistics statistics;
  const VoxelImageType::Pointer volume = VoxelizeScene(scene, delta, 1, Threader(2), &statistics);
  EXPECT_EQ(statistics.occupiedVoxels, sampler->GetStatistics().samplesAccepted);
  EXPECT_EQ(statistics.membershipTests, statistics.candidateVoxels);
  EXPECT_LT(statistics.candidateVoxels, statistics.voxels);
  // Every voxel holds the μ of one cylinder (or 0): nothing counted twice.
  itk::ImageRegionConstIterator<VoxelImageType> it(volume, volume->GetLargestPossibleRegion());
  std::uint64_t occupied = 0;
  for (; !it.IsAtEnd(); ++it)
  {
    const float v = it.Get();
    if (v != 0)
    {
      ++occupied;
      EXPECT_TRUE(v == 0.02f || v == 0.03f || v == 0.04f || v == 0.05f || v == 0.09f) << v;
    }
  }
  EXPECT_EQ(occupied, statistics.occupiedVoxels);
}

// The grid: voxel centres on the lattice h·(i, j, k), one empty voxel beyond the scene on every side.
TEST(SceneVoxelizer, GridCoversTheSceneWithAnEmptyMargin)
{
  const double h = 0.3;
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  const VoxelGrid grid = MakeVoxelGrid(scene, h);
  const VoxelImageType::Pointer volume = VoxelizeScene(scene, h, 2, Threader(2));
  const auto size = volume->GetLargestPossibleRegion().GetSize();
  for (unsigned a = 0; a < 3; ++a)
  {
    EXPECT_EQ(size[a], grid.size[a]);
    EXPECT_DOUBLE_EQ(volume->GetSpacing()[a], h);
    EXPECT_DOUBLE_EQ(volume->GetOrigin()[a], h * static_cast<double>(grid.first[a]));
    EXPECT_LE(grid.Box().min()[a] + h, scene.Bounds().min()[a]);
    EXPECT_GE(grid.Box().max()[a] - h, scene.Bounds().max()[a]);
  }
  EXPECT_TRUE(volume->GetDirection().GetVnlMatrix().is_identity());
  // The outer layer is empty.
  itk::ImageRegionConstIterator<VoxelImageType> it(volume, volume->GetLargestPossibleRegion());
  double outer = 0;
  for (; !it.IsAtEnd(); ++it)
  {
    const auto i = it.GetIndex();
    bool boundary = false;
    for (unsigned a = 0; a < 3; ++a)
      boundary = boundary || i[a] == 0 || static_cast<std::uint64_t>(i[a]) == size[a] - 1;
    if (boundary)
      outer += std::abs(it.Get());
  }
  EXPECT_EQ(outer, 0.0);
  EXPECT_GT(MuVolume(*volume), 0.0);
}

namespace
{
ProjectionGeometry
BranchingViews()
{
  DetectorSpec detector;
  detector.size = { 181, 121 };
  detector.spacing = Eigen::Vector2d(0.4, 0.4);
  CArmAngles lao;
  lao.primaryDeg = 30;
  lao.secondaryDeg = 20;
  return ProjectionGeometry({ PAView(181, 121, 0.4), ProjectionView::FromCArm("LAO30CRA20", lao, detector) });
}

Eigen::Vector2d
Centroid(const float * image, unsigned columns, unsigned rows)
{
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  double sum = 0;
  for (unsigned j = 0; j < rows; ++j)
    for (unsigned i = 0; i < columns; ++i)
    {
      const double p = image[j * columns + i];
      weighted += p * Eigen::Vector2d(i, j);
      sum += p;
    }
  return weighted / sum;
}
} // namespace

// Driven by the same geometry, the voxel image lines up with the point-sampling image pixel for
// pixel, in an asymmetric scene and an oblique view (a flipped or shifted detector would not).
// Measured (h = 0.2 against δ = 0.1): relative L1 1.7% and 1.1%, centroid shifts 0.05 and 0.04 pixel,
// of either sign as h and δ change (0.02 pixel at h = 0.1 against δ = 0.05): no systematic offset.
TEST(VoxelProjector, AgreesWithPointSamplingPixelForPixel)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  const ProjectionGeometry geometry = BranchingViews();
  auto sampler = PointSamplingProjector::New();
  sampler->SetDelta(0.1);
  const std::vector<float> reference = Render(*sampler, scene, geometry, 2);
  auto projector = VoxelProjector::New();
  projector->SetVoxelSize(0.2);
  const std::vector<float> image = Render(*projector, scene, geometry, 2);
  const std::size_t pixels = 181 * 121;
  for (std::size_t v = 0; v < 2; ++v)
  {
    double l1 = 0, norm = 0;
    for (std::size_t n = v * pixels; n < (v + 1) * pixels; ++n)
    {
      l1 += std::abs(image[n] - reference[n]);
      norm += std::abs(reference[n]);
    }
    EXPECT_LT(l1 / norm, 0.05) << "view " << v;
    const Eigen::Vector2d shift =
      Centroid(image.data() + v * pixels, 181, 121) - Centroid(reference.data() + v * pixels, 181, 121);
    EXPECT_LT(shift.norm(), 0.1) << "view " << v << ": centroid shift " << shift.transpose() << " pixels";
    std::cout << "view " << v << ": relative L1 " << l1 / norm << ", centroid shift " << shift.transpose()
              << " pixels\n";
  }
}

// Every voxel and every pixel is computed independently: bit-identical across thread counts.
TEST(VoxelProjector, BitIdenticalAcrossThreadCounts)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  DetectorSpec detector;
  detector.size = { 96, 80 };
  detector.spacing = Eigen::Vector2d(0.8, 0.8);
  const ProjectionGeometry geometry(
    { PAView(96, 80, 0.8), ProjectionView::FromCArm("RAO", CArmAngles { -35, 10 }, detector) });
  auto projector = VoxelProjector::New();
  projector->SetVoxelSize(0.3);
  projector->SetSupersampling(2);
  const auto one = Render(*projector, scene, geometry, 1);
  const auto three = Render(*projector, scene, geometry, 3);
  const auto eight = Render(*projector, scene, geometry, 8);
  EXPECT_EQ(0, std::memcmp(one.data(), three.data(), one.size() * sizeof(float)));
  EXPECT_EQ(0, std::memcmp(one.data(), eight.data(), one.size() * sizeof(float)));
  EXPECT_GT(SumOf(one), 0);
  const VoxelImageType::Pointer a = VoxelizeScene(scene, 0.3, 2, Threader(1));
  const VoxelImageType::Pointer b = VoxelizeScene(scene, 0.3, 2, Threader(5));
  EXPECT_EQ(0,
            std::memcmp(a->GetBufferPointer(),
                        b->GetBufferPointer(),
                        MakeVoxelGrid(scene, 0.3).NumberOfVoxels() * sizeof(float)));
}

// The statistics say what was done; the memory is the volume's.
TEST(VoxelProjector, StatisticsAndVolumeBytes)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  const ProjectionGeometry geometry({ PAView(64, 48, 1.0) });
  auto projector = VoxelProjector::New();
  projector->SetVoxelSize(0.4);
  Render(*projector, scene, geometry, 2);
  const VoxelizationStatistics & v = projector->GetVoxelizationStatistics();
  const VoxelGrid grid = MakeVoxelGrid(scene, 0.4);
  EXPECT_EQ(v.voxels, grid.NumberOfVoxels());
  EXPECT_EQ(v.membershipTests, v.candidateVoxels * 27);
  EXPECT_EQ(projector->GetVolumeBytes(), grid.NumberOfVoxels() * sizeof(float));
  EXPECT_EQ(projector->EstimateVolumeBytes(scene), projector->GetVolumeBytes());
  const ProjectorStatistics & s = projector->GetStatistics();
  EXPECT_EQ(s.samplesTested, v.membershipTests + projector->GetRaySamples());
  EXPECT_EQ(s.samplesAccepted, v.occupiedVoxels);
  EXPECT_EQ(s.sections, scene.Sections().size());
  EXPECT_GE(s.peakWorkingBytes, projector->GetVolumeBytes());
  // Rays through the volume take about (chord / h) samples each: at least one voxel plane per ray
  // for the pixels that see the scene, at most the volume's longest diagonal.
  EXPECT_GT(projector->GetRaySamples(), 64u * 48u);
  const double diagonal = grid.Box().sizes().norm() / 0.4;
  EXPECT_LT(static_cast<double>(projector->GetRaySamples()), 64 * 48 * diagonal);
  EXPECT_GE(projector->GetVoxelizationSeconds(), 0.0);
  EXPECT_GE(projector->GetProjectionSeconds(), 0.0);
  std::ostringstream print;
  projector->Print(print);
  EXPECT_NE(print.str().find("VoxelSize: 0.4"), std::string::npos);
  EXPECT_NE(print.str().find("Supersampling: 3"), std::string::npos);
}

// Through the ITK pipeline the voxel projector gives what calling it directly gives.
TEST(VoxelProjector, WorksInsideVesselProjectionImageFilter)
{
  auto scene = std::make_shared<const CompiledScene>(BranchingUnion(), Sections(0.5));
  const ProjectionGeometry geometry = BranchingViews();
  auto projector = VoxelProjector::New();
  projector->SetVoxelSize(0.4);
  projector->SetSupersampling(2);
  const auto direct = Render(*projector, *scene, geometry, 2);
  auto filter = VesselProjectionImageFilter::New();
  filter->SetScene(scene);
  filter->SetGeometry(geometry);
  filter->SetProjector(projector);
  filter->Update();
  EXPECT_EQ(0, std::memcmp(direct.data(), filter->GetOutput()->GetBufferPointer(), direct.size() * sizeof(float)));
}

TEST(VoxelProjector, RejectsBadParametersAndGeometry)
{
  const CompiledScene scene(BranchingUnion(), Sections(0.5));
  const ProjectionGeometry geometry({ PAView(8, 8, 1.0) });
  auto projector = VoxelProjector::New();
  projector->SetVoxelSize(-1);
  EXPECT_THROW(Render(*projector, scene, geometry, 1), std::invalid_argument);
  projector->SetVoxelSize(std::nan(""));
  EXPECT_THROW(Render(*projector, scene, geometry, 1), std::invalid_argument);
  projector->SetVoxelSize(0.5);
  projector->SetSupersampling(0);
  EXPECT_THROW(Render(*projector, scene, geometry, 1), std::invalid_argument);
  projector->SetSupersampling(17);
  EXPECT_THROW(Render(*projector, scene, geometry, 1), std::invalid_argument);
  projector->SetSupersampling(2);
  // The caster integrates the whole line: a source or a detector inside the volume is refused.
  EXPECT_THROW(Render(*projector, scene, ProjectionGeometry({ PAView(8, 8, 1.0, 1200, 3) }), 1), std::invalid_argument);
  EXPECT_THROW(Render(*projector, scene, ProjectionGeometry({ PAView(8, 8, 1.0, 801, 800) }), 1),
               std::invalid_argument);
  EXPECT_NO_THROW(Render(*projector, scene, geometry, 1));
  EXPECT_GT(projector->EstimateVolumeBytes(scene), 0u);
  projector->SetVoxelSize(1e-4);
  EXPECT_GT(projector->EstimateVolumeBytes(scene), 1e15); // refused by applications before any work
}

// A scene with nothing rendered projects to zeros.
TEST(VoxelProjector, EmptySceneProjectsToZero)
{
  using Op = CsgExpression::Op;
  const auto a = StraightCylinder("a", { -5, 0, 0 }, { 5, 0, 0 }, 1, 1, 0.02);
  const auto b = StraightCylinder("b", { -6, 0, 0 }, { 6, 0, 0 }, 2, 2, 0.02);
  // a \ b is empty: a lies inside b.
  const CompiledScene scene(
    OneObject({ a, b }, CsgExpression::Make(Op::Difference, { CsgExpression::Leaf("a"), CsgExpression::Leaf("b") })),
    Sections(0.5));
  auto projector = VoxelProjector::New();
  projector->SetVoxelSize(0.25);
  const auto image = Render(*projector, scene, ProjectionGeometry({ PAView(16, 16, 1.0) }), 2);
  EXPECT_EQ(SumOf(image), 0.0);
  EXPECT_EQ(projector->GetVoxelizationStatistics().occupiedVoxels, 0u);
}
