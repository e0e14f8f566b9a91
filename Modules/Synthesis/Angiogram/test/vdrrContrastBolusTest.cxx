#include "vdrrContrastBolus.h"
#include "vdrrInputError.h"

#include <gtest/gtest.h>

TEST(ContrastBolus, ArrivesFillsAndWashesOut)
{
  vdrr::BolusParameters bolus;
  bolus.dispersion = 0;
  // At the front's midpoint the concentration is half the peak, wherever it is along the tree.
  EXPECT_NEAR(vdrr::BolusConcentration(bolus, 0, bolus.arrivalTime), 0.5 * bolus.peakConcentration, 1e-9);
  EXPECT_NEAR(
    vdrr::BolusConcentration(bolus, 60, bolus.arrivalTime + 60 / bolus.velocity), 0.5 * bolus.peakConcentration, 1e-9);
  // Well before arrival: nothing; during the plateau: the peak; after: exponential washout.
  EXPECT_LT(vdrr::BolusConcentration(bolus, 100, 0), 1e-6 * bolus.peakConcentration);
  const double plateau = bolus.arrivalTime + 1.0;
  EXPECT_NEAR(vdrr::BolusConcentration(bolus, 0, plateau), bolus.peakConcentration, 1e-6 * bolus.peakConcentration);
  const double end = bolus.arrivalTime + bolus.injectionDuration;
  const double later = vdrr::BolusConcentration(bolus, 0, end + bolus.washoutTime);
  EXPECT_NEAR(later / vdrr::BolusConcentration(bolus, 0, end), std::exp(-1.0), 1e-6);
  // Downstream the curve is the same, later.
  EXPECT_NEAR(vdrr::BolusConcentration(bolus, 75, plateau + 0.5), vdrr::BolusConcentration(bolus, 0, plateau), 1e-9);
}

TEST(ContrastBolus, ProfilesFollowTheTree)
{
  vdrr::Scene scene;
  vdrr::SceneObject object;
  object.name = "tree";
  object.mu = 1;
  vdrr::CylinderSpec trunk;
  trunk.name = "trunk";
  trunk.trajectory.type = vdrr::TrajectorySpec::Type::Centreline;
  trunk.trajectory.points = { { 0, 0, 0 }, { 50, 0, 0 }, { 100, 0, 0 } };
  trunk.radius = vdrr::RadiusProfile(2);
  object.cylinders.push_back(trunk);
  scene.objects.push_back(object);
  const vdrr::CompiledScene compiled(scene, {});
  const vdrr::VesselTree tree(compiled);
  vdrr::BolusParameters bolus;
  bolus.dispersion = 0;
  const double t = bolus.arrivalTime + 50 / bolus.velocity; // the front is half-way
  const vdrr::Scene filled = vdrr::ApplyBolus(scene, tree, bolus, t);
  const auto & c = filled.objects[0].cylinders[0];
  ASSERT_TRUE(c.mu.has_value());
  EXPECT_NEAR(*c.mu, 1e-4 * bolus.peakConcentration, 1e-15); // iodine g/cm² per mm at the peak
  ASSERT_TRUE(c.muScale.has_value());
  EXPECT_NEAR(c.muScale->Evaluate(0.0), vdrr::BolusConcentration(bolus, 0, t) / bolus.peakConcentration, 1e-12);
  EXPECT_NEAR(c.muScale->Evaluate(0.5), 0.5, 1e-9);
  EXPECT_LT(c.muScale->Evaluate(1.0), 1e-3);
  // Sections carry the profile at their middle.
  const vdrr::CompiledScene rendered(filled, {});
  const auto & sections = rendered.Sections();
  EXPECT_GT(sections.front().muScale, 0.99);
  EXPECT_LT(sections.back().muScale, 0.01);

  bolus.velocity = -1;
  EXPECT_THROW(vdrr::ApplyBolus(scene, tree, bolus, t), vdrr::InputError);
}
