#include "vdrrVesselTree.h"
#include "vdrrSceneJson.h"

#include <gtest/gtest.h>

namespace
{

vdrr::CylinderSpec
Straight(const std::string & name, const Eigen::Vector3d & a, const Eigen::Vector3d & b, double r)
{
  vdrr::CylinderSpec c;
  c.name = name;
  c.trajectory.type = vdrr::TrajectorySpec::Type::Centreline;
  c.trajectory.points = { a, 0.5 * (a + b), b };
  c.radius = vdrr::RadiusProfile(r);
  return c;
}

} // namespace

TEST(VesselTree, ParentsAndDistancesOfATBranch)
{
  vdrr::Scene scene;
  vdrr::SceneObject tree;
  tree.name = "tree";
  tree.mu = 0.01;
  tree.cylinders.push_back(Straight("trunk", { 0, 0, 0 }, { 40, 0, 0 }, 2));
  tree.cylinders.push_back(Straight("branch", { 25, 0.5, 0 }, { 25, 30, 0 }, 1));
  tree.cylinders.push_back(Straight("twig", { 25, 20, 0.2 }, { 45, 20, 0 }, 0.6));
  tree.cylinders.push_back(Straight("island", { 0, 60, 0 }, { 10, 60, 0 }, 1));
  scene.objects.push_back(tree);
  const vdrr::CompiledScene compiled(scene, {});
  const vdrr::VesselTree vessels(compiled);
  const auto & b = vessels.Branches();
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0].parent, -1);
  EXPECT_EQ(b[1].parent, 0);
  EXPECT_NEAR(b[1].junctionDistance, 25.0, 0.25);
  EXPECT_NEAR(b[1].distanceFromRoot, 25.0, 0.25);
  EXPECT_EQ(b[2].parent, 1);
  // The twig leaves the branch about 19.5 mm along it, 25 mm from the root along the trunk.
  EXPECT_NEAR(b[2].distanceFromRoot, 25.0 + 19.5, 0.5);
  EXPECT_EQ(b[3].parent, -1);
  EXPECT_NEAR(vessels.DistanceFromRoot(2, 10.0), b[2].distanceFromRoot + 10.0, 1e-12);
  EXPECT_NEAR(vessels.MaximumDistance(), b[2].distanceFromRoot + b[2].length, 1e-12);
}

TEST(VesselTree, EveryCylinderOfTheCoronaryTreeButTheLeftMainHasAParent)
{
  const auto file = vdrr::ReadSceneFile(std::string(VDRR_DATA_DIR) + "/Scenes/lca.scene.json");
  const vdrr::CompiledScene compiled(file.scene, {});
  const vdrr::VesselTree vessels(compiled);
  int roots = 0;
  for (const auto & b : vessels.Branches())
  {
    roots += b.parent < 0 ? 1 : 0;
    EXPECT_LT(b.parent, b.cylinder);
    EXPECT_GE(b.distanceFromRoot, 0.0);
  }
  EXPECT_EQ(roots, 1);
  EXPECT_EQ(vessels.Branches().front().parent, -1);
}
