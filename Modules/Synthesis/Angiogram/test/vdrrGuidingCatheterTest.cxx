// The guiding catheter: its path from the ostium up the aorta, its two objects on the material
// seam, and what it does to a rendered frame (its own stacks and label, not in the vessel mask,
// the vessels' iodine untouched).

#include "vdrrGuidingCatheter.h"

#include "vdrrAngiogramSequenceRenderer.h"
#include "vdrrAngiogramTestViews.h"
#include "vdrrInputError.h"
#include "vdrrMaterials.h"
#include "vdrrSceneJson.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

vdrr::AngiogramSettings
Still(bool catheter)
{
  vdrr::AngiogramSettings settings = vdrr::test::WaterSlabSettings();
  settings.imaging.noise = false;
  settings.catheter.enabled = catheter;
  return settings;
}

} // namespace

TEST(GuidingCatheter, TheCentrelineLeavesTheOstiumAndClimbsTheAorta)
{
  const Eigen::Vector3d ostium(10, -5, 20);
  const Eigen::Vector3d direction = Eigen::Vector3d(1, 0.3, -0.2).normalized();
  vdrr::CatheterParameters catheter;
  const std::vector<Eigen::Vector3d> points = vdrr::CatheterCentreline(ostium, direction, catheter);
  ASSERT_GE(points.size(), 10u);
  // The tip sits engagementMm into the vessel.
  EXPECT_LT((points.front() - (ostium + catheter.engagementMm * direction)).norm(), 1e-12);
  // It rises to the arch, then comes down the descending aorta past its start.
  double top = -1e9;
  for (const auto & p : points)
  {
    top = std::max(top, p.z());
  }
  EXPECT_GT(top, ostium.z() + 0.8 * catheter.ascendingLengthMm);
  EXPECT_LT(points.back().z(), top - catheter.descendingLengthMm + 1);
  // The descending aorta lies behind (+y) and to the left (+x) of the ascending one.
  EXPECT_GT(points.back().y(), ostium.y() + 20);
  // No kinks: consecutive chords turn by less than 75 degrees and are 4-40 mm long.
  for (std::size_t k = 1; k + 1 < points.size(); ++k)
  {
    const Eigen::Vector3d a = points[k] - points[k - 1];
    const Eigen::Vector3d b = points[k + 1] - points[k];
    EXPECT_GT(a.normalized().dot(b.normalized()), std::cos(75 * M_PI / 180)) << "at point " << k;
    EXPECT_GT(b.norm(), 4.0);
    EXPECT_LT(b.norm(), 40.0);
  }
}

TEST(GuidingCatheter, LumenOfIodineInsideAWallOfSteel)
{
  const vdrr::Scene vessels = vdrr::test::Coronaries();
  vdrr::CatheterParameters catheter;
  catheter.french = 6;
  const std::vector<vdrr::SceneObject> objects = vdrr::GuidingCatheter(vessels, 0, catheter, 350);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, vdrr::CatheterLumenName);
  EXPECT_EQ(*objects[0].material, "iodine");
  EXPECT_DOUBLE_EQ(*objects[0].mu, 1e-4 * 350);
  EXPECT_EQ(objects[1].name, vdrr::CatheterWallName);
  EXPECT_EQ(*objects[1].material, "iron");
  EXPECT_DOUBLE_EQ(*objects[1].mu, 0.1 * catheter.braidFraction * vdrr::NominalDensity(vdrr::Material::Iron));
  // 6 F is 2 mm across; the lumen 0.89 of it.
  EXPECT_DOUBLE_EQ(objects[1].cylinders[0].radius.MaximumRadius(), 1.0);
  EXPECT_DOUBLE_EQ(objects[0].cylinders[0].radius.MaximumRadius(), 0.89);
  EXPECT_THROW(vdrr::GuidingCatheter(vessels, 100000, catheter, 350), std::invalid_argument);
  catheter.french = 12;
  EXPECT_THROW(vdrr::GuidingCatheter(vessels, 0, catheter, 350), vdrr::InputError);
}

TEST(GuidingCatheter, AFrameShowsItWithItsOwnLabelOutsideTheVesselMask)
{
  const auto geometry = vdrr::test::CoronaryViews(96, 1.5);
  const vdrr::Scene vessels = vdrr::test::Coronaries();
  const vdrr::AngiogramSequenceRenderer with(Still(true), geometry);
  const vdrr::AngiogramSequenceRenderer without(Still(false), geometry);
  const vdrr::AngiogramFrameScene scene = with.FilledVessels(vessels);
  ASSERT_TRUE(scene.devices);
  ASSERT_EQ(scene.devices->Materials().size(), 2u);
  EXPECT_TRUE(scene.vessels.Materials().empty());
  const vdrr::AngiogramSequenceFrame a = with.RenderFrame(scene);
  const vdrr::AngiogramSequenceFrame b = without.RenderFrame(without.FilledVessels(vessels));
  const int firstDevice = static_cast<int>(vessels.NumberOfCylinders());
  const std::size_t n = 96 * 96;
  for (unsigned v = 0; v < 2; ++v)
  {
    // The vessels' iodine is the same with the catheter and without it: the catheter is laid over
    // them in a pass of its own, its lumen a stack of its own.
    for (std::size_t i = 0; i < n; ++i)
    {
      ASSERT_EQ(a.rendered.iodine->GetBufferPointer()[v * n + i], b.rendered.iodine->GetBufferPointer()[v * n + i]);
    }
    std::size_t catheterPixels = 0;
    std::size_t darker = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const unsigned short label = a.labels[v].labels->GetBufferPointer()[i];
      if (label > firstDevice)
      {
        ++catheterPixels;
        darker += a.rendered.transmission->GetBufferPointer()[v * n + i] <
                  b.rendered.transmission->GetBufferPointer()[v * n + i];
      }
      // The mask is the vessels', catheter in front or not.
      EXPECT_EQ(a.labels[v].mask->GetBufferPointer()[i], b.labels[v].mask->GetBufferPointer()[i]);
    }
    // The catheter crosses the field (2 mm wide, 1.5 mm pixels: a line of pixels), and where it is
    // the first thing a ray meets the image is darker than without it.
    EXPECT_GT(catheterPixels, 40u) << "view " << v;
    EXPECT_EQ(darker, catheterPixels) << "view " << v;
  }
}

TEST(Guidewire, FollowsTheLongestPathWithATungstenTip)
{
  const vdrr::Scene vessels = vdrr::test::Coronaries();
  const vdrr::VesselTree tree(vdrr::CompiledScene(vessels, vdrr::SceneGeometryOptions()));
  const std::vector<Eigen::Vector3d> path = vdrr::LongestPathCentreline(vessels, tree, 2, 3);
  ASSERT_GE(path.size(), 10u);
  double length = 0;
  for (std::size_t k = 1; k < path.size(); ++k)
  {
    const double step = (path[k] - path[k - 1]).norm();
    EXPECT_GT(step, 0.9) << k;
    // 2 mm along a vessel; at a junction the child starts off its parent's centreline, inside the
    // parent's lumen (a radius of at most 2.5 mm here).
    EXPECT_LT(step, 2 + 2.5) << k;
    // It never doubles back.
    if (k + 1 < path.size())
    {
      EXPECT_GT((path[k] - path[k - 1]).dot(path[k + 1] - path[k]), 0) << k;
    }
    length += step;
  }
  // As long as the farthest end is from its root, less the 3 mm margin (to the sampling step).
  double farthest = 0;
  for (const auto & b : tree.Branches())
  {
    farthest = std::max(farthest, b.distanceFromRoot + b.length);
  }
  EXPECT_NEAR(length, farthest - 3, 2.5);

  vdrr::GuidewireParameters wire;
  const std::vector<vdrr::SceneObject> objects = vdrr::Guidewire(vessels, tree, wire);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(*objects[0].material, "iron");
  EXPECT_EQ(*objects[1].material, "tungsten");
  EXPECT_DOUBLE_EQ(*objects[1].mu, 0.1 * wire.fill * vdrr::NominalDensity(vdrr::Material::Tungsten));
  // The tip is the last ~30 mm and joins the wire.
  const auto & tip = objects[1].cylinders[0].trajectory.points;
  const auto & body = objects[0].cylinders[0].trajectory.points;
  EXPECT_EQ(body.back(), tip.front());
  double tipLength = 0;
  for (std::size_t k = 1; k < tip.size(); ++k)
  {
    tipLength += (tip[k] - tip[k - 1]).norm();
  }
  EXPECT_NEAR(tipLength, wire.tipLengthMm, 2.1);
  wire.diameterMm = 0;
  EXPECT_THROW(vdrr::Guidewire(vessels, tree, wire), vdrr::InputError);
}

TEST(Guidewire, AFrameWithTheWireHasItsLabelsOutsideTheMask)
{
  const auto geometry = vdrr::test::CoronaryViews(96, 1.5);
  vdrr::AngiogramSettings settings = Still(false);
  settings.guidewire.enabled = true;
  const vdrr::AngiogramSequenceRenderer pipeline(settings, geometry);
  const vdrr::Scene vessels = vdrr::test::Coronaries();
  const vdrr::AngiogramFrameScene scene = pipeline.FilledVessels(vessels);
  ASSERT_TRUE(scene.devices);
  ASSERT_EQ(scene.devices->Materials().size(), 2u); // iron, tungsten
  const vdrr::AngiogramSequenceFrame frame = pipeline.RenderFrame(scene);
  // The wire runs inside the vessels, laid over them: the image is darker along it than without it,
  // and the vessel mask is the same (the vessel is the first thing its rays meet).
  const vdrr::AngiogramSequenceRenderer plain(Still(false), geometry);
  const vdrr::AngiogramSequenceFrame without = plain.RenderFrame(plain.FilledVessels(vessels));
  for (unsigned v = 0; v < 2; ++v)
  {
    const std::size_t n = 96 * 96;
    std::size_t darker = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      ASSERT_EQ(frame.labels[v].mask->GetBufferPointer()[i], without.labels[v].mask->GetBufferPointer()[i]);
      darker += frame.rendered.transmission->GetBufferPointer()[v * n + i] <
                without.rendered.transmission->GetBufferPointer()[v * n + i];
    }
    EXPECT_GT(darker, 30u) << "view " << v;
  }
}
