// Trajectories (Documentation/Method.md §1): the cubic Hermite curve and the centreline through points.

#include "vdrrTrajectory.h"
#include "vdrrGeneralizedCylinder.h"
#include "vdrrGeometryTestHelpers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace
{
using vdrr::testing::Rng;
using vdrr::testing::Uniform;
using vdrr::testing::UniformInBox;

/** Central difference; for a cubic its error is exactly h²/6·|t'''|. */
Eigen::Vector3d
CentralDifference(const vdrr::Trajectory & t, double u, double h)
{
  return (t.Evaluate(u + h) - t.Evaluate(u - h)) / (2 * h);
}

vdrr::HermiteTrajectory
RandomHermite(Rng & rng)
{
  const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-50), hi = Eigen::Vector3d::Constant(50);
  return vdrr::HermiteTrajectory(
    UniformInBox(rng, lo, hi), UniformInBox(rng, lo, hi), UniformInBox(rng, lo, hi), UniformInBox(rng, lo, hi));
}

/** A random walk of n points with steps of 0.5–8 mm. */
std::vector<Eigen::Vector3d>
RandomWalk(Rng & rng, int n)
{
  std::vector<Eigen::Vector3d> p { UniformInBox(rng, Eigen::Vector3d::Constant(-10), Eigen::Vector3d::Constant(10)) };
  for (int k = 1; k < n; ++k)
  {
    p.push_back(p.back() + Uniform(rng, 0.5, 8) * vdrr::testing::RandomUnit(rng));
  }
  return p;
}
} // namespace

TEST(HermiteTrajectory, InterpolatesEndPointsAndEndTangents)
{
  Rng rng(101);
  for (int trial = 0; trial < 200; ++trial)
  {
    const vdrr::HermiteTrajectory t = RandomHermite(rng);
    EXPECT_LE((t.Evaluate(0) - t.P0()).norm(), 1e-12);
    EXPECT_LE((t.Evaluate(1) - t.P1()).norm(), 1e-12);
    EXPECT_LE((t.Derivative(0) - t.T0()).norm(), 1e-12);
    EXPECT_LE((t.Derivative(1) - t.T1()).norm(), 1e-12);
  }
}

TEST(HermiteTrajectory, MatchesTheBasisFunctionsOfMethodSection1)
{
  // Independent evaluation of t(u) = h00 P0 + h10 T0 + h01 P1 + h11 T1 at u = 1/4, where
  // h00 = 27/32, h10 = 9/64, h01 = 5/32, h11 = -3/64.
  const Eigen::Vector3d p0(1, 2, 3), p1(-4, 5, 0.5), t0(10, 0, -2), t1(0, 7, 3);
  const vdrr::HermiteTrajectory t(p0, p1, t0, t1);
  const Eigen::Vector3d expected = 27.0 / 32 * p0 + 9.0 / 64 * t0 + 5.0 / 32 * p1 - 3.0 / 64 * t1;
  EXPECT_LE((t.Evaluate(0.25) - expected).norm(), 1e-13);
}

TEST(HermiteTrajectory, DerivativeMatchesFiniteDifferences)
{
  Rng rng(102);
  for (int trial = 0; trial < 200; ++trial)
  {
    const vdrr::HermiteTrajectory t = RandomHermite(rng);
    for (int s = 0; s < 20; ++s)
    {
      const double u = Uniform(rng, 0.001, 0.999);
      const Eigen::Vector3d fd = CentralDifference(t, u, 1e-5);
      const Eigen::Vector3d d = t.Derivative(u);
      // Truncation h²/6·|t'''| ≈ 1e-10·(coefficients ≈ 1e3); round-off ≈ 1e-16·50/1e-5.
      EXPECT_LE((fd - d).norm(), 1e-6 * (1 + d.norm())) << "u = " << u;
    }
  }
}

TEST(CentrelineTrajectory, PassesThroughEveryPointAtItsKnot)
{
  // Point k sits at u_k = Breakpoints()[k], the centripetal knot sum_{j<k} |p_{j+1}-p_j|^(1/2)
  // scaled to [0, 1] (with equal intervals u = k/(n-1) instead, the curve is only G1).
  Rng rng(103);
  for (int trial = 0; trial < 100; ++trial)
  {
    const int n = std::uniform_int_distribution<int>(2, 30)(rng);
    const auto points = RandomWalk(rng, n);
    const vdrr::CentrelineTrajectory t(points);
    const auto breaks = t.Breakpoints();
    ASSERT_EQ(breaks.size(), points.size());
    EXPECT_EQ(breaks.front(), 0.0);
    EXPECT_EQ(breaks.back(), 1.0);
    double total = 0;
    for (int k = 0; k + 1 < n; ++k)
    {
      total += std::sqrt((points[k + 1] - points[k]).norm());
    }
    double sum = 0;
    for (int k = 0; k < n; ++k)
    {
      if (k > 0)
      {
        sum += std::sqrt((points[k] - points[k - 1]).norm());
        EXPECT_GT(breaks[k], breaks[k - 1]);
      }
      EXPECT_NEAR(breaks[k], sum / total, 1e-14);
      EXPECT_LE((t.Evaluate(breaks[k]) - points[k]).norm(), 1e-9) << "n = " << n << ", k = " << k;
    }
  }
  // Equal chords: u = k/(n-1).
  std::vector<Eigen::Vector3d> straight;
  for (int k = 0; k < 7; ++k)
  {
    straight.emplace_back(1.5 * k, 0, 0);
  }
  const vdrr::CentrelineTrajectory s(straight);
  for (int k = 0; k < 7; ++k)
  {
    EXPECT_NEAR(s.Breakpoints()[k], k / 6.0, 1e-15);
    EXPECT_LE((s.Evaluate(k / 6.0) - straight[k]).norm(), 1e-12);
  }
}

TEST(CentrelineTrajectory, IsC1AtTheJoints)
{
  Rng rng(104);
  for (int trial = 0; trial < 100; ++trial)
  {
    const int n = std::uniform_int_distribution<int>(3, 30)(rng);
    const vdrr::CentrelineTrajectory t(RandomWalk(rng, n));
    const auto breaks = t.Breakpoints();
    for (int k = 1; k + 1 < n; ++k)
    {
      const double u = breaks[k];
      const double eps = 1e-9;
      const Eigen::Vector3d left = t.Derivative(u - eps);
      const Eigen::Vector3d right = t.Derivative(u + eps);
      // Within 2·eps the derivative of one span changes by about |t''|·2e-9: a tangent that jumps
      // (C0 only) differs by a sizeable fraction of its length.
      EXPECT_LE((left - right).norm(), 1e-5 * left.norm()) << "n = " << n << ", joint " << k;
      // The same from one-sided difference quotients, which know nothing of the spans.
      const double h = 1e-7;
      const Eigen::Vector3d back = (t.Evaluate(u) - t.Evaluate(u - h)) / h;
      const Eigen::Vector3d forward = (t.Evaluate(u + h) - t.Evaluate(u)) / h;
      EXPECT_LE((back - forward).norm(), 1e-3 * left.norm()) << "n = " << n << ", joint " << k;
      EXPECT_GT(left.norm(), 0);
    }
  }
}

TEST(CentrelineTrajectory, DerivativeMatchesFiniteDifferences)
{
  Rng rng(105);
  for (int trial = 0; trial < 100; ++trial)
  {
    const int n = std::uniform_int_distribution<int>(2, 20)(rng);
    const vdrr::CentrelineTrajectory t(RandomWalk(rng, n));
    const auto breaks = t.Breakpoints();
    for (int s = 0; s < 40; ++s)
    {
      // Keep the difference stencil inside one span, so that it sees a single cubic.
      const int span = std::uniform_int_distribution<int>(0, n - 2)(rng);
      const double width = breaks[span + 1] - breaks[span];
      const double u = breaks[span] + Uniform(rng, 0.01, 0.99) * width;
      const double h = 1e-6 * width;
      const Eigen::Vector3d d = t.Derivative(u);
      EXPECT_LE((CentralDifference(t, u, h) - d).norm(), 1e-5 * (1 + d.norm())) << "u = " << u;
    }
  }
}

TEST(CentrelineTrajectory, TwoPointsMakeTheStraightSegment)
{
  const Eigen::Vector3d a(1, 2, 3), b(4, -2, 3);
  const vdrr::CentrelineTrajectory t({ a, b });
  for (double u : { 0.0, 0.1, 0.37, 0.5, 0.9, 1.0 })
  {
    EXPECT_LE((t.Evaluate(u) - (a + u * (b - a))).norm(), 1e-12);
    EXPECT_LE((t.Derivative(u) - (b - a)).norm(), 1e-12);
  }
}

TEST(CentrelineTrajectory, RejectsFewerThanTwoPoints)
{
  EXPECT_THROW(vdrr::CentrelineTrajectory({}), std::invalid_argument);
  EXPECT_THROW(vdrr::CentrelineTrajectory({ Eigen::Vector3d(1, 2, 3) }), std::invalid_argument);
  vdrr::TrajectorySpec spec;
  spec.type = vdrr::TrajectorySpec::Type::Centreline;
  spec.points = { Eigen::Vector3d::Zero() };
  EXPECT_THROW(vdrr::MakeTrajectory(spec), std::invalid_argument);
}

TEST(CentrelineTrajectory, RejectsCoincidentConsecutivePoints)
{
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(1, 1, 0);
  EXPECT_THROW(vdrr::CentrelineTrajectory({ a, a }), std::invalid_argument);
  EXPECT_THROW(vdrr::CentrelineTrajectory({ a, b, b, c }), std::invalid_argument);
  EXPECT_THROW(vdrr::CentrelineTrajectory({ a, b, c, c }), std::invalid_argument);
  EXPECT_NO_THROW(vdrr::CentrelineTrajectory({ a, b, c }));
}

TEST(MakeTrajectory, BuildsWhatTheSpecSaysAndRejectsCoincidentHermiteEnds)
{
  vdrr::TrajectorySpec spec;
  spec.p0 = Eigen::Vector3d(1, 1, 1);
  spec.p1 = Eigen::Vector3d(3, 1, 1);
  spec.t0 = Eigen::Vector3d(0, 4, 0);
  spec.t1 = Eigen::Vector3d(4, 0, 0);
  const auto h = vdrr::MakeTrajectory(spec);
  EXPECT_LE((h->Evaluate(1) - spec.p1).norm(), 1e-12);
  EXPECT_LE((h->Derivative(0) - spec.t0).norm(), 1e-12);
  spec.p1 = spec.p0;
  EXPECT_THROW(vdrr::MakeTrajectory(spec), std::invalid_argument);

  spec.type = vdrr::TrajectorySpec::Type::Centreline;
  spec.points = { Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(2, 2, 0) };
  const auto c = vdrr::MakeTrajectory(spec);
  EXPECT_LE((c->Evaluate(0.5) - spec.points[1]).norm(), 1e-12);
  EXPECT_EQ(c->Breakpoints().size(), 3u);
}
