// Per-material line-integral stacks: each material's share of p = Σ μ·L by the same CSG and
// first-wins rule as the total, from the exact and point-sampling projectors and through
// VesselProjectionImageFilter; the total is unchanged, bit for bit, by asking for them.
#include "vdrrExactProjector.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrProjectorTestScenes.h"
#include "vdrrVesselProjectionImageFilter.h"
#include "vdrrVoxelProjector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace vdrr;
using namespace vdrr::test;
using Op = CsgExpression::Op;

namespace
{

struct Stacks
{
  std::vector<float> total;
  std::vector<std::vector<float>> materials;
};

/** Run a projector directly with one stack per scene material. */
Stacks
RenderStacks(Projector & projector,
             const CompiledScene & scene,
             const ProjectionGeometry & geometry,
             unsigned workUnits)
{
  const auto & d = geometry.View(0).Detector();
  const std::size_t n = static_cast<std::size_t>(d.size[0]) * d.size[1] * geometry.NumberOfViews();
  Stacks s;
  s.total.assign(n, 0.0f);
  s.materials.assign(scene.Materials().size(), std::vector<float>(n, 0.0f));
  auto threader = itk::MultiThreaderBase::New();
  threader->SetMaximumNumberOfThreads(std::max(workUnits, threader->GetMaximumNumberOfThreads()));
  threader->SetNumberOfWorkUnits(workUnits);
  ProjectionTarget target;
  target.lineIntegrals = s.total.data();
  for (auto & stack : s.materials)
  {
    target.materialLineIntegrals.push_back(stack.data());
  }
  target.threader = threader;
  projector.Project(scene, geometry, target);
  return s;
}

/** `scene` with every object given a material, cycling through `names`; "" leaves one without. */
Scene
WithMaterials(Scene scene, const std::vector<std::string> & names)
{
  for (std::size_t o = 0; o < scene.objects.size(); ++o)
  {
    const std::string & name = names[o % names.size()];
    if (!name.empty())
    {
      scene.objects[o].material = name;
    }
  }
  return scene;
}

/** The branching union cut into three objects (trunk, upper, lower), as priority then matters. */
Scene
BranchingObjects()
{
  const Scene one = BranchingUnion();
  Scene scene;
  for (const CylinderSpec & c : one.objects[0].cylinders)
  {
    scene.objects.push_back(OneObject({ c }).objects[0]);
    scene.objects.back().name = c.name;
  }
  return scene;
}

/** A CSG object (a wide cylinder with a varying bolus, united with the trunk, minus the upper
 * branch), then a ramped bolus in the lower branch: the claims of ClaimAvailable and ClaimSections. */
Scene
CsgAndBolus()
{
  const Scene one = BranchingUnion();
  const CylinderSpec & trunk = one.objects[0].cylinders[0];
  const CylinderSpec & upper = one.objects[0].cylinders[1];
  CylinderSpec lower = one.objects[0].cylinders[2];
  lower.muScale = RadiusProfile({ { 0.0, 0.2 }, { 1.0, 1.5 } }, ProfileParameter::Distance);
  CylinderSpec wide = StraightCylinder("wide", { -8, -6, -1 }, { 8, 6, 1 }, 4, 4, 0.05);
  wide.muScale = RadiusProfile({ { 0.0, 1.0 }, { 0.5, 0.1 }, { 1.0, 2.0 } }, ProfileParameter::Distance);
  Scene scene = OneObject(
    { wide, trunk, upper },
    CsgExpression::Make(Op::Difference,
                        { CsgExpression::Make(Op::Union, { CsgExpression::Leaf("wide"), CsgExpression::Leaf("trunk") }),
                          CsgExpression::Leaf("upper") }));
  scene.objects.push_back(OneObject({ lower }).objects[0]);
  scene.objects.back().name = "lower";
  return scene;
}

/** Three tubes of one μ in two materials: the uniform-μ path, which must still split by priority. */
Scene
UniformMuTwoMaterials()
{
  Scene scene = BranchingObjects();
  for (auto & o : scene.objects)
  {
    o.cylinders[0].mu = 0.03;
  }
  return scene;
}

ProjectionGeometry
TwoViews()
{
  DetectorSpec detector;
  detector.size = { 40, 30 };
  detector.spacing = Eigen::Vector2d(1.5, 1.5);
  CArmAngles lao;
  lao.primaryDeg = 40;
  lao.secondaryDeg = 15;
  return ProjectionGeometry({ PAView(40, 30, 1.5), ProjectionView::FromCArm("LAO40", lao, detector) });
}

/** Σ stacks against the total: equal to round-off where every object has a material, never more
 * where some has none; returns the number of pixels the scene covers. */
int
ExpectStacksAddUp(const Stacks & s, bool everyObjectHasAMaterial, double relative)
{
  float maximum = 0;
  for (float p : s.total)
  {
    maximum = std::max(maximum, p);
  }
  int covered = 0;
  for (std::size_t i = 0; i < s.total.size(); ++i)
  {
    double sum = 0;
    for (const auto & stack : s.materials)
    {
      EXPECT_GE(stack[i], 0.0f) << i;
      sum += stack[i];
    }
    const double tolerance = relative * maximum;
    if (everyObjectHasAMaterial)
    {
      EXPECT_NEAR(sum, s.total[i], tolerance) << "pixel " << i;
    }
    else
    {
      EXPECT_LE(sum, s.total[i] + tolerance) << "pixel " << i;
    }
    covered += s.total[i] > 0 ? 1 : 0;
  }
  return covered;
}

} // namespace

// Asking for stacks leaves the total as it was, to the last bit, on every path of the integrator;
// the stacks add up to it.
TEST(MaterialStacks, ExactTotalIsUnchangedAndTheStacksAddUpToIt)
{
  const ProjectionGeometry geometry = TwoViews();
  struct Case
  {
    const char * name;
    Scene scene;
    std::vector<std::string> materials;
    std::size_t expectedMaterials;
  };
  const std::vector<Case> cases {
    { "one object, one material", BranchingUnion(), { "blood" }, 1 },
    { "objects, two materials", BranchingObjects(), { "blood", "copper" }, 2 },
    { "objects, one without", BranchingObjects(), { "blood", "", "iodine" }, 2 },
    { "CSG and bolus", CsgAndBolus(), { "soft_tissue", "blood" }, 2 },
    { "uniform mu, two materials", UniformMuTwoMaterials(), { "blood", "copper" }, 2 },
    { "uniform mu, one material", UniformMuTwoMaterials(), { "blood" }, 1 },
  };
  for (const Case & c : cases)
  {
    SCOPED_TRACE(c.name);
    const CompiledScene scene(WithMaterials(c.scene, c.materials), Sections(0.5));
    ASSERT_EQ(scene.Materials().size(), c.expectedMaterials);
    for (unsigned k : { 1u, 2u })
    {
      auto projector = ExactProjector::New();
      projector->SetSupersampling(k);
      const std::vector<float> plain = Render(*projector, CompiledScene(c.scene, Sections(0.5)), geometry, 2);
      const Stacks s = RenderStacks(*projector, scene, geometry, 2);
      EXPECT_EQ(0, std::memcmp(plain.data(), s.total.data(), plain.size() * sizeof(float))) << k;
      const bool all = std::find(c.materials.begin(), c.materials.end(), "") == c.materials.end();
      EXPECT_GT(ExpectStacksAddUp(s, all, 1e-6), 100);
      // And the stacks are the same on any number of threads.
      const Stacks one = RenderStacks(*projector, scene, geometry, 1);
      for (std::size_t m = 0; m < s.materials.size(); ++m)
      {
        EXPECT_EQ(0, std::memcmp(one.materials[m].data(), s.materials[m].data(), plain.size() * sizeof(float)));
      }
    }
  }
}

// Priority and a bolus, in closed form: a crossing wire of one material first, then a stepped bolus
// tube of another, along the tube's axis (as Bolus.PriorityAndCsgWeightEachSection has it).
TEST(MaterialStacks, FirstWinsGivesEachClaimToItsMaterial)
{
  const double mu = 0.02, mu2 = 0.05;
  CylinderSpec tube = StraightCylinder("c", { -10, 0, 0 }, { 10, 0, 0 }, 2, 2, mu);
  tube.muScale = RadiusProfile({ { 0.49, 0.0 }, { 0.51, 1.0 } }, ProfileParameter::Distance);
  Scene scene = OneObject({ StraightCylinder("cross", { 5, -10, 0 }, { 5, 10, 0 }, 2, 2, mu2) });
  scene.objects[0].material = "copper";
  scene.objects.push_back(OneObject({ tube }).objects[0]);
  scene.objects[1].name = "bolus";
  scene.objects[1].material = "iodine";
  const CompiledScene compiled(scene, Sections(0.5));
  const Ray axis = Through({ 0, 0, 0 }, { 1, 0, 0 });
  auto projector = ExactProjector::New();
  const Stacks s = RenderStacks(*projector, compiled, ProjectionGeometry({ RayView(axis.source, axis.end) }), 1);
  EXPECT_TRUE(Near(s.materials[0][0], mu2 * 4, 1e-6));       // the wire claims [3, 7]
  EXPECT_TRUE(Near(s.materials[1][0], mu * (10 - 4), 1e-6)); // the bolus the rest of [0, 10]
  EXPECT_TRUE(Near(s.total[0], mu2 * 4 + mu * 6, 1e-6));
}

// The point sampler splats each droplet into its section's material's stack too: the total is
// unchanged and the stacks add up to it (to float accumulation).
TEST(MaterialStacks, PointSamplingTotalIsUnchangedAndTheStacksAddUpToIt)
{
  const ProjectionGeometry geometry = TwoViews();
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(0.2);
  for (const auto & materials :
       { std::vector<std::string> { "blood", "copper" }, std::vector<std::string> { "blood", "", "iodine" } })
  {
    const CompiledScene scene(WithMaterials(BranchingObjects(), materials), Sections(0.5));
    const std::vector<float> plain = Render(*projector, CompiledScene(BranchingObjects(), Sections(0.5)), geometry, 2);
    const Stacks s = RenderStacks(*projector, scene, geometry, 2);
    EXPECT_EQ(0, std::memcmp(plain.data(), s.total.data(), plain.size() * sizeof(float)));
    EXPECT_GT(ExpectStacksAddUp(s, materials.size() == 2, 1e-5), 100);
    const Stacks one = RenderStacks(*projector, scene, geometry, 1);
    for (std::size_t m = 0; m < s.materials.size(); ++m)
    {
      EXPECT_EQ(0, std::memcmp(one.materials[m].data(), s.materials[m].data(), plain.size() * sizeof(float)));
    }
  }
}

TEST(MaterialStacks, TheVoxelProjectorAndAWrongNumberOfStacksAreRefused)
{
  const CompiledScene scene(WithMaterials(BranchingObjects(), { "blood", "copper" }), Sections(0.5));
  const ProjectionGeometry geometry({ PAView(8, 8, 1.0) });
  auto voxel = VoxelProjector::New();
  EXPECT_FALSE(voxel->CanComputeMaterialStacks());
  try
  {
    RenderStacks(*voxel, scene, geometry, 1);
    FAIL() << "no exception";
  }
  catch (const std::invalid_argument & e)
  {
    EXPECT_NE(std::string(e.what()).find("voxel projector cannot compute per-material line integrals: "),
              std::string::npos)
      << e.what();
  }
  auto exact = ExactProjector::New();
  EXPECT_TRUE(exact->CanComputeMaterialStacks());
  std::vector<float> total(64), one(64);
  ProjectionTarget target;
  target.lineIntegrals = total.data();
  target.materialLineIntegrals = { one.data() };
  EXPECT_THROW(exact->Project(scene, geometry, target), std::invalid_argument);
  auto sampled = PointSamplingProjector::New();
  EXPECT_TRUE(sampled->CanComputeMaterialStacks());
  EXPECT_THROW(sampled->Project(scene, geometry, target), std::invalid_argument);
}

// Through the filter: the stacks follow the labels (outputs 1 + m, or 3 + m with labels), exist
// only while asked for, equal the projector's, and output 0 is the same either way. A projector
// that cannot make them fails the update before any work.
TEST(MaterialStacks, VesselProjectionImageFilterOutputs)
{
  auto plainScene = std::make_shared<const CompiledScene>(BranchingObjects(), Sections(0.5));
  auto scene =
    std::make_shared<const CompiledScene>(WithMaterials(BranchingObjects(), { "blood", "copper" }), Sections(0.5));
  const ProjectionGeometry geometry({ PAView(40, 30, 1.5) });
  auto projector = ExactProjector::New();
  auto filter = VesselProjectionImageFilter::New();
  filter->SetScene(plainScene);
  filter->SetGeometry(geometry);
  filter->SetProjector(projector);
  filter->SetNumberOfWorkUnits(2);
  filter->Update();
  const std::vector<float> plain(filter->GetOutput()->GetBufferPointer(),
                                 filter->GetOutput()->GetBufferPointer() + 40 * 30);

  // Stacks on, but a scene without materials: none.
  filter->ComputeMaterialStacksOn();
  EXPECT_EQ(filter->GetNumberOfMaterialStackOutputs(), 0u);
  EXPECT_EQ(filter->GetNumberOfIndexedOutputs(), 1u);
  EXPECT_EQ(filter->GetMaterialStackOutput(0), nullptr);

  // A scene with two: outputs 1 and 2.
  filter->SetScene(scene);
  ASSERT_EQ(filter->GetNumberOfMaterialStackOutputs(), 2u);
  EXPECT_EQ(filter->GetNumberOfIndexedOutputs(), 3u);
  EXPECT_EQ(filter->GetMaterialStackOutput(0), filter->GetOutput(1));
  EXPECT_EQ(filter->GetMaterialStackOutput(1), filter->GetOutput(2));
  EXPECT_EQ(filter->GetMaterialStackOutput(2), nullptr);
  filter->Update();
  EXPECT_EQ(0, std::memcmp(plain.data(), filter->GetOutput()->GetBufferPointer(), plain.size() * sizeof(float)));
  const Stacks direct = RenderStacks(*projector, *scene, geometry, 1);
  for (unsigned m = 0; m < 2; ++m)
  {
    const auto * stack = filter->GetMaterialStackOutput(m);
    EXPECT_EQ(stack->GetLargestPossibleRegion(), filter->GetOutput()->GetLargestPossibleRegion());
    EXPECT_EQ(stack->GetSpacing(), filter->GetOutput()->GetSpacing());
    EXPECT_EQ(stack->GetOrigin(), filter->GetOutput()->GetOrigin());
    EXPECT_EQ(0, std::memcmp(direct.materials[m].data(), stack->GetBufferPointer(), plain.size() * sizeof(float)));
  }

  // With labels too: the labels are outputs 1 and 2, the stacks 3 and 4.
  filter->ComputeLabelsOn();
  EXPECT_EQ(filter->GetNumberOfIndexedOutputs(), 5u);
  EXPECT_EQ(filter->GetMaterialStackOutput(0), filter->GetOutput(3));
  EXPECT_EQ(filter->GetMaterialStackOutput(1), filter->GetOutput(4));
  filter->Update();
  ASSERT_NE(filter->GetFirstHitCylinderOutput(), nullptr);
  EXPECT_EQ(0, std::memcmp(plain.data(), filter->GetOutput()->GetBufferPointer(), plain.size() * sizeof(float)));
  for (unsigned m = 0; m < 2; ++m)
  {
    EXPECT_EQ(0,
              std::memcmp(direct.materials[m].data(),
                          filter->GetMaterialStackOutput(m)->GetBufferPointer(),
                          plain.size() * sizeof(float)));
  }
  filter->ComputeLabelsOff();

  // The voxel projector cannot: the update fails before the projector runs.
  auto voxel = VoxelProjector::New();
  voxel->SetVoxelSize(0.5);
  filter->SetProjector(voxel);
  EXPECT_THROW(filter->Update(), itk::ExceptionObject);
  EXPECT_EQ(voxel->GetStatistics().sections, 0u);

  // Off again: output 0 alone.
  filter->SetProjector(projector);
  filter->ComputeMaterialStacksOff();
  EXPECT_EQ(filter->GetNumberOfIndexedOutputs(), 1u);
  EXPECT_EQ(filter->GetMaterialStackOutput(0), nullptr);
  filter->Update();
  EXPECT_EQ(0, std::memcmp(plain.data(), filter->GetOutput()->GetBufferPointer(), plain.size() * sizeof(float)));
}
