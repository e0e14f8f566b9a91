#include "vdrrRealismScore.h"
#include "vdrrBackgroundSpectrum.h"
#include "vdrrVesselSkeleton.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace
{

using Rows = std::vector<std::vector<double>>;

/** n rows of independent normals, column j with mean shift[j]. */
Rows
Gaussian(std::size_t n, const std::vector<double> & shift, std::uint64_t seed)
{
  std::mt19937_64 engine(seed);
  Rows rows;
  for (std::size_t i = 0; i < n; ++i)
  {
    std::vector<double> row;
    for (const double s : shift)
    {
      // Box–Muller from raw bits, so that the test is the same on every standard library.
      const double u1 = 1 - static_cast<double>(engine() >> 11) * 0x1.0p-53;
      const double u2 = static_cast<double>(engine() >> 11) * 0x1.0p-53;
      row.push_back(s + std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2));
    }
    rows.push_back(row);
  }
  return rows;
}

const std::vector<std::string> Names { "a", "b", "c", "d" };

TEST(RealismScore, SameDistributionCannotBeToldApart)
{
  const vdrr::RealismScore score =
    vdrr::ScoreRealism(Gaussian(60, { 0, 0, 0, 0 }, 1), Gaussian(60, { 0, 0, 0, 0 }, 2), Names);
  EXPECT_NEAR(score.auc, 0.5, 0.15);
  EXPECT_NEAR(score.balancedAccuracy, 0.5, 0.15);
  EXPECT_GT(score.precision, 0.75);
  EXPECT_GT(score.recall, 0.75);
  EXPECT_EQ(score.statistics.size(), 4u);
  EXPECT_EQ(score.realProbability.size(), 60u);
  EXPECT_EQ(score.syntheticProbability.size(), 60u);
}

TEST(RealismScore, ShiftedSetIsFoundAndNamed)
{
  const vdrr::RealismScore score =
    vdrr::ScoreRealism(Gaussian(30, { 0, 0, 0, 0 }, 3), Gaussian(80, { 0, 0, 6, 0 }, 4), Names);
  EXPECT_GT(score.auc, 0.97);
  EXPECT_GT(score.balancedAccuracy, 0.9);
  EXPECT_LT(score.precision, 0.2);
  EXPECT_LT(score.recall, 0.2);
  ASSERT_FALSE(score.statisticAuc.empty());
  EXPECT_EQ(score.statisticAuc.front().first, "c");
  EXPECT_GT(score.statisticAuc.front().second, 0.97);
}

TEST(RealismScore, RecallSeesMissingVariety)
{
  // The real frames come in two kinds; the synthetic ones are all of the first kind.
  Rows real = Gaussian(40, { 0, 0, 0, 0 }, 5);
  const Rows other = Gaussian(40, { 8, 8, 0, 0 }, 6);
  real.insert(real.end(), other.begin(), other.end());
  const vdrr::RealismScore score = vdrr::ScoreRealism(real, Gaussian(80, { 0, 0, 0, 0 }, 7), Names);
  EXPECT_GT(score.precision, 0.8);
  EXPECT_NEAR(score.recall, 0.5, 0.12);
}

TEST(RealismScore, UnusableStatisticsAreDroppedAndListed)
{
  Rows real = Gaussian(10, { 0, 0, 0, 0 }, 8);
  Rows synthetic = Gaussian(10, { 1, 0, 0, 0 }, 9);
  real[3][1] = std::numeric_limits<double>::quiet_NaN();
  for (auto * set : { &real, &synthetic })
    for (auto & row : *set)
      row[2] = 7;
  const vdrr::RealismScore score = vdrr::ScoreRealism(real, synthetic, Names);
  EXPECT_EQ(score.statistics, (std::vector<std::string> { "a", "d" }));
  EXPECT_EQ(score.dropped, (std::vector<std::string> { "b", "c" }));
}

TEST(RealismScore, RefusesTooFewImagesOrRaggedRows)
{
  EXPECT_THROW(vdrr::ScoreRealism(Gaussian(3, { 0, 0, 0, 0 }, 1), Gaussian(10, { 0, 0, 0, 0 }, 2), Names),
               std::invalid_argument);
  Rows ragged = Gaussian(10, { 0, 0, 0, 0 }, 1);
  ragged[2].pop_back();
  EXPECT_THROW(vdrr::ScoreRealism(ragged, Gaussian(10, { 0, 0, 0, 0 }, 2), Names), std::invalid_argument);
}

TEST(VesselSkeleton, LengthWidthAndBranches)
{
  // Bands of exact widths (cv::line's thickness is not the drawn width).
  cv::Mat thin = cv::Mat::zeros(512, 512, CV_8U);
  thin(cv::Rect(100, 255, 256, 3)).setTo(255);
  const vdrr::VesselSkeletonStatistics a = vdrr::MeasureVesselSkeleton(thin);
  EXPECT_NEAR(a.length, 256.0 / 512, 0.01);
  EXPECT_GT(a.thinFraction, 0.95); // 3 px wide, at most 4 px counts as thin at 512²
  EXPECT_EQ(a.branchDensity, 0);

  cv::Mat thick = cv::Mat::zeros(512, 512, CV_8U);
  thick(cv::Rect(100, 251, 256, 11)).setTo(255);
  EXPECT_LT(vdrr::MeasureVesselSkeleton(thick).thinFraction, 0.1);

  cv::Mat tree = thin.clone();
  tree(cv::Rect(227, 257, 3, 140)).setTo(255);
  EXPECT_GT(vdrr::MeasureVesselSkeleton(tree).branchDensity, 0);
  EXPECT_EQ(vdrr::MeasureVesselSkeleton(cv::Mat::zeros(64, 64, CV_8U)).length, 0);
}

TEST(BackgroundSpectrum, SlopeOfPowerLawNoiseAndVariation)
{
  // A random field with power ∝ f^−3, made in the Fourier domain, then scaled into [0.3, 0.7].
  const int n = 256;
  cv::Mat spectrum(n, n, CV_32FC2);
  std::mt19937_64 engine(11);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u)
    {
      const int fu = u <= n / 2 ? u : u - n;
      const int fv = v <= n / 2 ? v : v - n;
      const double f = std::hypot(fu, fv);
      const double amplitude = f > 0 ? std::pow(f, -1.5) : 0;
      const double phase = 2 * M_PI * static_cast<double>(engine() >> 11) * 0x1.0p-53;
      spectrum.at<cv::Vec2f>(v, u) = cv::Vec2f(amplitude * std::cos(phase), amplitude * std::sin(phase));
    }
  cv::Mat field;
  cv::dft(spectrum, field, cv::DFT_INVERSE | cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  cv::normalize(field, field, 0.3, 0.7, cv::NORM_MINMAX);
  const vdrr::BackgroundSpectrum s = vdrr::MeasureBackgroundSpectrum(field, cv::Mat::zeros(n, n, CV_8U));
  EXPECT_NEAR(s.slope, -3.0, 0.35);
  EXPECT_GT(s.largeScaleVariation, 0.01);

  // A flat background with dark "vessels": the vessels are filled in, so no variation is left.
  cv::Mat flat(n, n, CV_32F, cv::Scalar(0.6));
  cv::Mat vessels = cv::Mat::zeros(n, n, CV_8U);
  cv::line(vessels, { 20, 30 }, { 230, 200 }, 255, 5);
  flat.setTo(0.2, vessels);
  EXPECT_LT(vdrr::MeasureBackgroundSpectrum(flat, vessels).largeScaleVariation, 1e-3);
}

} // namespace
