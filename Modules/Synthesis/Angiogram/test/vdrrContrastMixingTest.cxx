// Inhomogeneous filling: each vessel's iodine scaled by a smooth random multiplier along it.
#include "vdrrContrastMixing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

namespace
{

/** Two straight vessels of 100 and 30 mm in one object. */
vdrr::Scene
TwoVessels()
{
  vdrr::Scene scene;
  vdrr::SceneObject object;
  object.name = "tree";
  object.mu = 0.03;
  for (const double length : { 100.0, 30.0 })
  {
    vdrr::CylinderSpec c;
    c.name = "vessel" + std::to_string(object.cylinders.size());
    c.trajectory.type = vdrr::TrajectorySpec::Type::Centreline;
    c.trajectory.points = { { 0, 0, 0 }, { 0.5 * length, 0, 0 }, { length, 0, 0 } };
    c.radius = vdrr::RadiusProfile(1.5);
    object.cylinders.push_back(c);
  }
  scene.objects.push_back(object);
  return scene;
}

} // namespace

TEST(ContrastMixing, VariesAlongEachVesselWithinTheAmplitude)
{
  const vdrr::Scene scene = TwoVessels();
  const double amplitude = 0.4;
  const vdrr::Scene mixed = vdrr::ApplyContrastMixing(scene, amplitude, 7, 1.0);
  ASSERT_EQ(mixed.objects.size(), 1u);
  for (std::size_t c = 0; c < 2; ++c)
  {
    const vdrr::CylinderSpec & cylinder = mixed.objects[0].cylinders[c];
    ASSERT_TRUE(cylinder.muScale.has_value());
    const auto & knots = cylinder.muScale->Knots();
    const double length = c == 0 ? 100 : 30;
    EXPECT_GE(knots.size(), static_cast<std::size_t>(length) + 1); // a knot every mm at most
    double lowest = 1, highest = 0;
    for (const auto & [s, m] : knots)
    {
      EXPECT_GE(m, 1 - amplitude - 1e-12);
      EXPECT_LE(m, 1 + 1e-12);
      lowest = std::min(lowest, m);
      highest = std::max(highest, m);
    }
    // Streaming: it varies along the vessel (wavelengths of 4-20 mm: several along 30 mm).
    EXPECT_GT(highest - lowest, 0.1 * amplitude) << cylinder.name;
    // Smooth: its slope is at most amplitude·(1/3)·2π/(4 mm) ≈ 0.52·amplitude per mm; allow twice that
    // for the linear interpolation between knots.
    for (std::size_t k = 1; k < knots.size(); ++k)
      EXPECT_LT(std::abs(knots[k].second - knots[k - 1].second),
                1.05 * amplitude * (knots[k].first - knots[k - 1].first) * length + 1e-9);
    // The geometry and μ stay as they were.
    EXPECT_EQ(cylinder.trajectory.points, scene.objects[0].cylinders[c].trajectory.points);
  }
  // The two vessels do not share one pattern.
  EXPECT_NE(mixed.objects[0].cylinders[0].muScale->Evaluate(0.5), mixed.objects[0].cylinders[1].muScale->Evaluate(0.5));
  EXPECT_EQ(mixed.objects[0].mu, scene.objects[0].mu);
}

TEST(ContrastMixing, SeededAndOffAtZero)
{
  const vdrr::Scene scene = TwoVessels();
  const vdrr::Scene a = vdrr::ApplyContrastMixing(scene, 0.3, 5);
  const vdrr::Scene b = vdrr::ApplyContrastMixing(scene, 0.3, 5);
  const vdrr::Scene c = vdrr::ApplyContrastMixing(scene, 0.3, 6);
  EXPECT_EQ(a.objects[0].cylinders[0].muScale->Knots(), b.objects[0].cylinders[0].muScale->Knots());
  EXPECT_NE(a.objects[0].cylinders[0].muScale->Knots(), c.objects[0].cylinders[0].muScale->Knots());
  // A cylinder's pattern depends on its index, not on the cylinders after it.
  vdrr::Scene first = scene;
  first.objects[0].cylinders.pop_back();
  EXPECT_EQ(vdrr::ApplyContrastMixing(first, 0.3, 5).objects[0].cylinders[0].muScale->Knots(),
            a.objects[0].cylinders[0].muScale->Knots());
  // Amplitude 0: every vessel evenly filled, no μ scale added.
  const vdrr::Scene even = vdrr::ApplyContrastMixing(scene, 0, 5);
  EXPECT_FALSE(even.objects[0].cylinders[0].muScale.has_value());
  EXPECT_THROW(vdrr::ApplyContrastMixing(scene, 1.0, 5), std::invalid_argument);
  EXPECT_THROW(vdrr::ApplyContrastMixing(scene, -0.1, 5), std::invalid_argument);
  EXPECT_THROW(vdrr::ApplyContrastMixing(scene, 0.3, 5, 0), std::invalid_argument);
}

TEST(ContrastMixing, MultipliesABolusScale)
{
  vdrr::Scene bolus = TwoVessels();
  // A bolus front half way along the first vessel: full before, a fifth after.
  bolus.objects[0].cylinders[0].muScale =
    vdrr::RadiusProfile({ { 0, 1 }, { 0.5, 1 }, { 0.55, 0.2 }, { 1, 0.2 } }, vdrr::ProfileParameter::Distance);
  const vdrr::Scene mixedBolus = vdrr::ApplyContrastMixing(bolus, 0.3, 9);
  const vdrr::Scene mixedOnly = vdrr::ApplyContrastMixing(TwoVessels(), 0.3, 9);
  const vdrr::RadiusProfile & both = *mixedBolus.objects[0].cylinders[0].muScale;
  const vdrr::RadiusProfile & alone = *mixedOnly.objects[0].cylinders[0].muScale;
  for (const double s : { 0.0, 0.2, 0.5, 0.55, 0.8, 1.0 }) // knots of both profiles
    EXPECT_NEAR(both.Evaluate(s), alone.Evaluate(s) * bolus.objects[0].cylinders[0].muScale->Evaluate(s), 1e-12) << s;
}
