// Contrast refluxing into the aortic root: three nested iodine tubes beside the catheter's tip,
// rendered into the image but never into the labels.

#include "vdrrAorticReflux.h"

#include "vdrrAngiogramSequenceRenderer.h"
#include "vdrrAngiogramTestViews.h"
#include "vdrrContrastBolus.h"
#include "vdrrGeneralizedCylinder.h"
#include "vdrrGuidingCatheter.h"

#include <gtest/gtest.h>

TEST(AorticReflux, ThreeNestedIodineTubesAroundTheAorticRoot)
{
  const vdrr::Scene vessels = vdrr::test::Coronaries();
  EXPECT_TRUE(vdrr::AorticReflux(vessels, 0, 0, 300).empty());
  const std::vector<vdrr::SceneObject> cloud = vdrr::AorticReflux(vessels, 0, 0.2, 300);
  ASSERT_EQ(cloud.size(), 3u);
  const auto root = vdrr::MakeTrajectory(vessels.Cylinder(0).trajectory);
  const vdrr::AorticRootFrame aorta = vdrr::AorticRoot(root->Evaluate(0), root->Derivative(0));
  double previousRadius = 0;
  const double share[] = { 1.0, 0.6, 0.3 }; // core first: the innermost tube has priority
  for (std::size_t k = 0; k < 3; ++k)
  {
    const vdrr::SceneObject & layer = cloud[k];
    EXPECT_EQ(*layer.material, "iodine");
    EXPECT_NEAR(*layer.mu, vdrr::IodineMassThicknessPerMm * 300 * 0.2 * share[k], 1e-15);
    ASSERT_EQ(layer.cylinders.size(), 1u);
    const vdrr::CylinderSpec & tube = layer.cylinders[0];
    EXPECT_GT(tube.radius.MaximumRadius(), previousRadius); // each layer encloses the one before
    previousRadius = tube.radius.MaximumRadius();
    // Tear-shaped: narrow at both ends.
    EXPECT_LT(tube.radius.Evaluate(0), 0.5 * tube.radius.MaximumRadius());
    EXPECT_LT(tube.radius.Evaluate(1), 0.5 * tube.radius.MaximumRadius());
    // Along the ascending aorta from below the root's centre to 45 mm above it.
    const auto & axis = tube.trajectory.points;
    EXPECT_LT((axis.front() - aorta.centre).dot(aorta.ascending), 0);
    EXPECT_NEAR((axis.back() - aorta.centre).dot(aorta.ascending), 45, 1e-9);
  }
  EXPECT_THROW(vdrr::AorticReflux(vessels, -1, 0.2, 300), std::invalid_argument);
}

TEST(AorticReflux, DarkensTheImageButLabelsNothing)
{
  const auto geometry = vdrr::test::CoronaryViews(96, 1.5);
  const vdrr::Scene vessels = vdrr::test::Coronaries();
  vdrr::AngiogramSettings settings = vdrr::test::WaterSlabSettings();
  settings.imaging.noise = false;
  const vdrr::AngiogramSequenceRenderer plain(settings, geometry);
  settings.catheter.reflux = 0.3;
  const vdrr::AngiogramSequenceRenderer refluxing(settings, geometry);
  const vdrr::AngiogramFrameScene scene = refluxing.FilledVessels(vessels);
  ASSERT_TRUE(scene.reflux);
  EXPECT_FALSE(plain.FilledVessels(vessels).reflux);
  const vdrr::AngiogramSequenceFrame a = refluxing.RenderFrame(scene);
  const vdrr::AngiogramSequenceFrame b = plain.RenderFrame(plain.FilledVessels(vessels));
  const std::size_t n = 96 * 96;
  for (unsigned v = 0; v < 2; ++v)
  {
    std::size_t darker = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::size_t p = v * n + i;
      // The vessels' iodine, the mask, the label map and the depth are what they were.
      ASSERT_EQ(a.rendered.iodine->GetBufferPointer()[p], b.rendered.iodine->GetBufferPointer()[p]);
      ASSERT_EQ(a.labels[v].mask->GetBufferPointer()[i], b.labels[v].mask->GetBufferPointer()[i]);
      ASSERT_EQ(a.labels[v].labels->GetBufferPointer()[i], b.labels[v].labels->GetBufferPointer()[i]);
      ASSERT_EQ(a.labels[v].depth->GetBufferPointer()[i], b.labels[v].depth->GetBufferPointer()[i]);
      // The cloud only attenuates.
      const float with = a.rendered.transmission->GetBufferPointer()[p];
      const float without = b.rendered.transmission->GetBufferPointer()[p];
      EXPECT_LE(with, without);
      darker += with < 0.98f * without;
    }
    // A cloud of 24 mm across seen at 1.5 mm pixels: well over a hundred pixels darker by 2% or more.
    EXPECT_GT(darker, 100u) << "view " << v;
  }
}
