// Slicing a trajectory into chords of length d and the table (u_i, z_i) (Documentation/Method.md §2).

#include "vdrrArcLengthTable.h"
#include "vdrrGeometryTestHelpers.h"
#include "vdrrTrajectory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace
{
using vdrr::testing::Rng;
using vdrr::testing::Uniform;
using vdrr::testing::UniformInBox;

double
Chord(const vdrr::Trajectory & t, double a, double b)
{
  return (t.Evaluate(b) - t.Evaluate(a)).norm();
}

/** Whether both end tangents of the chord from t(a) to t(b) turn less than 45° from it. */
bool
Gentle(const vdrr::Trajectory & t, double a, double b)
{
  const Eigen::Vector3d chord = (t.Evaluate(b) - t.Evaluate(a)).normalized();
  return t.Derivative(a).normalized().dot(chord) > std::sqrt(0.5) &&
         t.Derivative(b).normalized().dot(chord) > std::sqrt(0.5);
}

/** The properties every table must have: u strictly increasing from 0 to 1, each z step the chord
 * it stands for, every chord d except the last (at most d) and those shortened at tight bends:
 * d / 2^m (m ≤ 8), each of them gentle (its ends within 45° of it) unless m = 8, and as many of
 * them as ShortenedSections() says. */
void
CheckTable(const vdrr::Trajectory & t, const vdrr::ArcLengthTable & table, double d)
{
  const auto & u = table.U();
  const auto & z = table.Z();
  ASSERT_EQ(u.size(), z.size());
  ASSERT_GE(u.size(), 2u);
  EXPECT_EQ(u.front(), 0.0);
  EXPECT_EQ(u.back(), 1.0);
  EXPECT_EQ(z.front(), 0.0);
  EXPECT_DOUBLE_EQ(table.ChordLength(), d);
  const std::size_t n = u.size() - 1; // number of sections
  std::size_t shortened = 0;
  double shortest = d;
  for (std::size_t i = 0; i < n; ++i)
  {
    EXPECT_LT(u[i], u[i + 1]) << "entry " << i;
    const double c = Chord(t, u[i], u[i + 1]);
    EXPECT_NEAR(z[i + 1] - z[i], c, 1e-9 * (1 + d)) << "section " << i << " of " << n;
    if (i + 1 < n)
    {
      const double halvings = std::round(std::log2(d / c));
      EXPECT_NEAR(c, d / std::exp2(halvings), 1e-9) << "section " << i << " of " << n;
      EXPECT_GE(halvings, 0) << "section " << i;
      EXPECT_LE(halvings, 8) << "section " << i;
      if (halvings > 0)
      {
        ++shortened;
        shortest = std::min(shortest, c);
        EXPECT_TRUE(halvings == 8 || Gentle(t, u[i], u[i + 1])) << "shortened section " << i;
      }
    }
    else
    {
      EXPECT_LE(c, d + 1e-9) << "last section";
      EXPECT_GT(c, 0);
    }
  }
  EXPECT_EQ(shortened, table.ShortenedSections());
  EXPECT_NEAR(shortest, table.ShortestChord(), 1e-9);
  EXPECT_DOUBLE_EQ(table.Length(), z.back());
}

/** No parameter strictly between u_i and u_{i+1} reaches chord d from t(u_i): u_{i+1} is the first
 * crossing. Dense sampling: `samples` evenly spaced and as many random parameters per section.
 * Returns the number of sections i for which a later parameter comes back within 0.9·d of t(u_i),
 * i.e. for which a later crossing of d exists that a solver could have jumped to. */
int
CheckFirstCrossing(const vdrr::Trajectory & t, const vdrr::ArcLengthTable & table, int samples, Rng & rng)
{
  const auto & u = table.U();
  const auto & z = table.Z();
  int later = 0;
  for (std::size_t i = 0; i + 1 < u.size(); ++i)
  {
    // The section's own chord (d, or shorter at a tight bend); the last one ends where the curve
    // does, never having reached d.
    const double d = i + 2 < u.size() ? z[i + 1] - z[i] : table.ChordLength();
    const Eigen::Vector3d pi = t.Evaluate(u[i]);
    const double span = u[i + 1] - u[i];
    for (int s = 1; s < samples; ++s)
    {
      const double v = u[i] + span * s / samples;
      EXPECT_LT((t.Evaluate(v) - pi).norm(), d) << "section " << i << ", u = " << v;
      const double w = u[i] + span * Uniform(rng, 0, 1);
      if (w > u[i] && w < u[i + 1])
      {
        EXPECT_LT((t.Evaluate(w) - pi).norm(), d) << "section " << i << ", u = " << w;
      }
    }
    // Does the curve come back within d of t(u_i) after u_{i+1}?
    const double after = u[i + 1] + 0.5 * span;
    for (int s = 0; s <= 4000 && after < 1; ++s)
    {
      const double v = after + (1 - after) * s / 4000.0;
      if ((t.Evaluate(v) - pi).norm() < 0.9 * d)
      {
        ++later;
        break;
      }
    }
  }
  return later;
}

void
CheckInverseAndMonotone(const vdrr::ArcLengthTable & table)
{
  const auto & u = table.U();
  const auto & z = table.Z();
  for (std::size_t k = 0; k < u.size(); ++k)
  {
    EXPECT_NEAR(table.ParameterAtDistance(z[k]), u[k], 1e-12) << "entry " << k;
    EXPECT_NEAR(table.DistanceAtParameter(u[k]), z[k], 1e-9) << "entry " << k;
  }
  // Monotone, strictly, and inverse of each other between the entries too (both are piecewise
  // linear on the same knots).
  const int samples = 5000;
  double lastU = -1, lastZ = -1;
  for (int s = 0; s <= samples; ++s)
  {
    const double zz = table.Length() * s / samples;
    const double uu = table.ParameterAtDistance(zz);
    EXPECT_GT(uu, lastU) << "z = " << zz;
    lastU = uu;
    EXPECT_NEAR(table.DistanceAtParameter(uu), zz, 1e-9 * (1 + table.Length()));
    const double vv = static_cast<double>(s) / samples;
    const double zv = table.DistanceAtParameter(vv);
    EXPECT_GT(zv, lastZ) << "u = " << vv;
    lastZ = zv;
  }
  // Clamped outside the ranges.
  EXPECT_EQ(table.ParameterAtDistance(-1), 0.0);
  EXPECT_EQ(table.ParameterAtDistance(table.Length() + 1), 1.0);
  EXPECT_EQ(table.DistanceAtParameter(-0.5), 0.0);
  EXPECT_EQ(table.DistanceAtParameter(1.5), table.Length());
}
} // namespace

TEST(ArcLengthTable, StraightLineLengthIsExact)
{
  // Uneven tangents: the parameter runs at a varying speed, the distances must not.
  const vdrr::HermiteTrajectory t(
    Eigen::Vector3d(-40, 0, 0), Eigen::Vector3d(40, 0, 0), Eigen::Vector3d(0.001, 0, 0), Eigen::Vector3d(100, 0, 0));
  const vdrr::ArcLengthTable table(t, 0.3);
  CheckTable(t, table, 0.3);
  EXPECT_NEAR(table.Length(), 80, 1e-9);
  EXPECT_EQ(table.NumberOfEntries(), 268u); // 266 chords of 0.3 and one of 0.2
  for (std::size_t k = 0; k < table.NumberOfEntries(); ++k)
  {
    EXPECT_NEAR(t.Evaluate(table.U()[k]).x() + 40, table.Z()[k], 1e-9);
  }
}

TEST(ArcLengthTable, RandomHermiteAndCentrelineCurves)
{
  Rng rng(201);
  for (int trial = 0; trial < 60; ++trial)
  {
    std::unique_ptr<vdrr::Trajectory> t;
    if (trial % 2 == 0)
    {
      const Eigen::Vector3d lo = Eigen::Vector3d::Constant(-20), hi = Eigen::Vector3d::Constant(20);
      t = std::make_unique<vdrr::HermiteTrajectory>(UniformInBox(rng, lo, hi),
                                                    UniformInBox(rng, lo, hi),
                                                    UniformInBox(rng, 2 * lo, 2 * hi),
                                                    UniformInBox(rng, 2 * lo, 2 * hi));
    }
    else
    {
      std::vector<Eigen::Vector3d> p { Eigen::Vector3d::Zero() };
      const int n = std::uniform_int_distribution<int>(2, 12)(rng);
      for (int k = 1; k < n; ++k)
      {
        p.push_back(p.back() + Uniform(rng, 0.5, 6) * vdrr::testing::RandomUnit(rng));
      }
      t = std::make_unique<vdrr::CentrelineTrajectory>(p);
    }
    const double d = Uniform(rng, 0.1, 2.0);
    const vdrr::ArcLengthTable table(*t, d);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", d = " + std::to_string(d));
    CheckTable(*t, table, d);
    CheckFirstCrossing(*t, table, 200, rng);
    CheckInverseAndMonotone(table);
    // The polyline is inscribed in the curve: never longer than it, and close to it for small d
    // relative to the bends; a crude arc length by 20000 chords bounds it from above.
    double arc = 0;
    for (int s = 0; s < 20000; ++s)
    {
      arc += Chord(*t, s / 20000.0, (s + 1) / 20000.0);
    }
    EXPECT_LE(table.Length(), arc + 1e-9);
  }
}

TEST(ArcLengthTable, FindsTheFirstCrossingOnALoop)
{
  // Documentation/Method.md §2: p0 = (0,0,0), p1 = (1,0,0), t0 = (30,30,0), t1 = (30,-30,0) makes a loop of
  // about 21 mm that crosses itself; from many t(u_i) a later part of the curve comes back within d.
  const vdrr::HermiteTrajectory t(
    Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(30, 30, 0), Eigen::Vector3d(30, -30, 0));
  Rng rng(202);
  for (double d : { 0.25, 0.5, 1.5, 3.0 })
  {
    SCOPED_TRACE("d = " + std::to_string(d));
    const vdrr::ArcLengthTable table(t, d);
    CheckTable(t, table, d);
    const int later = CheckFirstCrossing(t, table, 2000, rng);
    EXPECT_GT(later, 0) << "the curve was meant to have later crossings of d";
    CheckInverseAndMonotone(table);
  }
  // From u = 0 with d = 1.5 the chord reaches 1.5 early (on the way out) and again near the end
  // of the loop, where the curve returns to within 1 mm of the start: the first one must be taken.
  const vdrr::ArcLengthTable table(t, 1.5);
  EXPECT_LT(table.U()[1], 0.2);
}

TEST(ArcLengthTable, FindsTheFirstCrossingOnAHairpin)
{
  // A hairpin 0.3 mm wide, narrower than d = 1: from a point before the turn the chord stays
  // below d around the turn and crosses d on the way back. A solver started from the far leg would
  // find the crossing there; the first crossing is on the return leg, past the bend.
  const std::vector<Eigen::Vector3d> p { { 0, 0, 0 }, { 5, 0, 0 }, { 5.2, 0.15, 0 }, { 5, 0.3, 0 }, { 0, 0.3, 0 } };
  const vdrr::CentrelineTrajectory t(p);
  Rng rng(203);
  for (double d : { 0.5, 1.0, 2.0 })
  {
    SCOPED_TRACE("d = " + std::to_string(d));
    const vdrr::ArcLengthTable table(t, d);
    CheckTable(t, table, d);
    const int later = CheckFirstCrossing(t, table, 2000, rng);
    EXPECT_GT(later, 0);
    CheckInverseAndMonotone(table);
  }
}

TEST(ArcLengthTable, ChordLongerThanTheCurveGivesOneSection)
{
  const vdrr::HermiteTrajectory t(
    Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 4, 0), Eigen::Vector3d(3, 4, 0), Eigen::Vector3d(3, 4, 0));
  const vdrr::ArcLengthTable table(t, 10);
  ASSERT_EQ(table.NumberOfEntries(), 2u);
  EXPECT_NEAR(table.Length(), 5, 1e-12);
  CheckTable(t, table, 10);
}

TEST(ArcLengthTable, RejectsNonPositiveChordLength)
{
  const vdrr::HermiteTrajectory t(
    Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0));
  EXPECT_THROW(vdrr::ArcLengthTable(t, 0), std::invalid_argument);
  EXPECT_THROW(vdrr::ArcLengthTable(t, -1), std::invalid_argument);
  EXPECT_THROW(vdrr::ArcLengthTable(t, std::nan("")), std::invalid_argument);
  EXPECT_THROW(vdrr::ArcLengthTable(t, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(ArcLengthTable, ShortensSectionsAtTightBendsOnly)
{
  // A hairpin: points 0.15 mm apart that turn back by 150 degrees, sliced at d = 0.5 mm.
  const vdrr::CentrelineTrajectory hairpin({ Eigen::Vector3d(-0.6, 0, 0),
                                             Eigen::Vector3d(-0.3, 0, 0),
                                             Eigen::Vector3d(0, 0, 0),
                                             Eigen::Vector3d(0.13, 0.075, 0),
                                             Eigen::Vector3d(-0.17, 0.25, 0),
                                             Eigen::Vector3d(-0.6, 0.5, 0) });
  const double d = 0.5;
  const vdrr::ArcLengthTable table(hairpin, d);
  EXPECT_GT(table.ShortenedSections(), 0u);
  EXPECT_LT(table.ShortestChord(), d);
  EXPECT_GE(table.ShortestChord(), d / 256);
  const auto & u = table.U();
  const auto & z = table.Z();
  std::size_t shortened = 0;
  for (std::size_t k = 0; k + 1 < u.size(); ++k)
  {
    const Eigen::Vector3d chord = hairpin.Evaluate(u[k + 1]) - hairpin.Evaluate(u[k]);
    // Each step of z is its chord; every section but the last is d or d / 2^m.
    EXPECT_NEAR(z[k + 1] - z[k], chord.norm(), 1e-9);
    if (k + 2 < u.size())
    {
      const double ratio = d / chord.norm();
      EXPECT_NEAR(ratio, std::exp2(std::round(std::log2(ratio))), 1e-6) << k;
      shortened += ratio > 1.5 ? 1 : 0;
      // Both ends turn less than 45 degrees from the chord: the section's interior test holds.
      EXPECT_GT(hairpin.Derivative(u[k]).normalized().dot(chord.normalized()), std::sqrt(0.5) - 1e-9) << k;
      EXPECT_GT(hairpin.Derivative(u[k + 1]).normalized().dot(chord.normalized()), std::sqrt(0.5) - 1e-9) << k;
    }
  }
  EXPECT_EQ(shortened, table.ShortenedSections());

  // A gentle curve is sliced at d throughout.
  const vdrr::HermiteTrajectory gentle(
    Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 0, 0), Eigen::Vector3d(20, 10, 0), Eigen::Vector3d(20, -10, 0));
  const vdrr::ArcLengthTable smooth(gentle, d);
  EXPECT_EQ(smooth.ShortenedSections(), 0u);
  EXPECT_EQ(smooth.ShortestChord(), d);
  CheckTable(gentle, smooth, d);
}

TEST(ArcLengthTable, SpeedBoundsHoldOnEveryPiece)
{
  // The stride of the march is safe only if SpeedBound really bounds |t'(u)| on each piece.
  Rng rng(11);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 12; ++k)
  {
    points.push_back(UniformInBox(rng, Eigen::Vector3d(-5, -5, -5), Eigen::Vector3d(5, 5, 5)));
  }
  const vdrr::CentrelineTrajectory t(points);
  const std::vector<double> breaks = t.Breakpoints();
  for (std::size_t piece = 0; piece + 1 < breaks.size(); ++piece)
  {
    const double bound = t.SpeedBound(piece);
    for (int s = 0; s <= 200; ++s)
    {
      const double u = breaks[piece] + (breaks[piece + 1] - breaks[piece]) * s / 200.0;
      EXPECT_LE(t.Derivative(u).norm(), bound * (1 + 1e-12)) << piece << ' ' << s;
    }
  }
}
