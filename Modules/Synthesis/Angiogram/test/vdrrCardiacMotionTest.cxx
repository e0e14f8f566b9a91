#include "vdrrCardiacMotion.h"

#include <gtest/gtest.h>

TEST(CardiacMotion, ContractionIsPeriodicAndPeaksAtEndSystole)
{
  vdrr::CardiacMotionParameters motion;
  const double period = 60 / motion.heartRate;
  EXPECT_NEAR(vdrr::CardiacContraction(motion, 0), 0, 1e-12);
  EXPECT_NEAR(vdrr::CardiacContraction(motion, motion.systoleFraction * period), 1, 1e-12);
  EXPECT_NEAR(vdrr::CardiacContraction(motion, 2.3 * period), vdrr::CardiacContraction(motion, 0.3 * period), 1e-9);
  for (double t = 0; t < 2 * period; t += 0.01)
  {
    const double k = vdrr::CardiacContraction(motion, t);
    EXPECT_GE(k, 0);
    EXPECT_LE(k, 1);
  }
}

TEST(CardiacMotion, TheApexStaysAndTheBaseDescends)
{
  const vdrr::HeartModel heart;
  vdrr::CardiacMotionParameters motion;
  const Eigen::Vector3d apex = heart.Apex();
  EXPECT_LT((vdrr::DeformPoint(apex, 1, heart, motion) - apex).norm(), 1e-12);
  const Eigen::Vector3d base = heart.centre - heart.semiAxes[0] * heart.LongAxisDirection();
  const Eigen::Vector3d moved = vdrr::DeformPoint(base, 1, heart, motion);
  EXPECT_NEAR((moved - apex).norm(), (1 - motion.longitudinalShortening) * 2 * heart.semiAxes[0], 1e-9);
  // Nothing moves at end diastole.
  const Eigen::Vector3d x(30, -20, 10);
  EXPECT_LT((vdrr::DeformPoint(x, 0, heart, motion) - x).norm(), 1e-12);
}

TEST(CardiacMotion, DeformedScenesKeepRadiiAndMoveTangents)
{
  vdrr::Scene scene;
  vdrr::SceneObject object;
  object.name = "o";
  object.mu = 1;
  vdrr::CylinderSpec h;
  h.name = "h";
  h.trajectory.p0 = { 40, 0, 0 };
  h.trajectory.p1 = { 40, 30, 0 };
  h.trajectory.t0 = { 0, 30, 0 };
  h.trajectory.t1 = { 0, 30, 0 };
  h.radius = vdrr::RadiusProfile(1.5);
  object.cylinders.push_back(h);
  scene.objects.push_back(object);
  const vdrr::HeartModel heart;
  const vdrr::CardiacMotionParameters motion;
  const vdrr::Scene moved = vdrr::DeformScene(scene, 0.8, heart, motion);
  const auto & t = moved.objects[0].cylinders[0].trajectory;
  EXPECT_LT((t.p0 - vdrr::DeformPoint(h.trajectory.p0, 0.8, heart, motion)).norm(), 1e-12);
  // The tangent is the deformation's derivative: compare with a finite difference along the curve.
  const Eigen::Vector3d step = 1e-4 * h.trajectory.t0;
  const Eigen::Vector3d expected = (vdrr::DeformPoint(h.trajectory.p0 + step, 0.8, heart, motion) -
                                    vdrr::DeformPoint(h.trajectory.p0 - step, 0.8, heart, motion)) /
                                   2e-4;
  EXPECT_LT((t.t0 - expected).norm(), 1e-6 * expected.norm());
  EXPECT_EQ(moved.objects[0].cylinders[0].radius.Knots(), h.radius.Knots());
  EXPECT_THROW(vdrr::DeformScene(scene, 1.5, heart, motion), std::invalid_argument);
}
