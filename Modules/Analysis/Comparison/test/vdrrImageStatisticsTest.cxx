#include "vdrrImageStatistics.h"
#include "vdrrComparisonTestImages.h"
#include "vdrrGrayImage.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <filesystem>

namespace
{

// White Gaussian noise has a flat NPS equal to its variance, and ∫NPS du dv is the variance.
TEST(ImageStatistics, NoisePowerSpectrumOfWhiteNoiseIsFlatAndIntegratesToTheVariance)
{
  const double sigma = 3000; // 16-bit gray levels; quantisation adds 1/12, negligible
  cv::Mat noise(512, 512, CV_64F);
  cv::RNG rng(4);
  rng.fill(noise, cv::RNG::NORMAL, 32768, sigma);
  cv::Mat image;
  noise.convertTo(image, CV_16U);
  const vdrr::ImageStatistics s = vdrr::ComputeStatistics(image);
  const double variance = std::pow(sigma / 65535, 2);
  EXPECT_GE(s.noiseRois, 100);
  EXPECT_NEAR(s.noiseStd * s.noiseStd, variance, 0.03 * variance);
  ASSERT_EQ(s.nps.size(), 8u);
  for (std::size_t b = 0; b < s.nps.size(); ++b)
  {
    EXPECT_NEAR(s.nps[b], variance, 0.06 * variance) << "bin at " << s.npsFrequency[b] << " cycles/pixel";
  }
  EXPECT_NEAR(s.npsHighLowRatio, 1, 0.06);
}

// Blur makes the noise correlated: the NPS falls with frequency, and the ratio tells it. (Measured
// over the whole image: on noise alone the vessel mask would find "vessels" in the blurred blobs.)
TEST(ImageStatistics, BlurredNoiseHasAFallingNoisePowerSpectrum)
{
  cv::Mat noise(256, 256, CV_32F);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::NORMAL, 0.5, 0.08);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.0);
  const vdrr::NoisePowerSpectrum nps =
    vdrr::MeasureNoisePowerSpectrum(noise, cv::Mat(noise.size(), CV_8U, cv::Scalar(255)));
  EXPECT_GE(nps.rois, 40);
  EXPECT_LT(nps.highLowRatio, 0.1);
  for (std::size_t b = 1; b < nps.nps.size(); ++b)
  {
    EXPECT_LT(nps.nps[b], nps.nps[b - 1]) << "bin at " << nps.frequency[b] << " cycles/pixel";
  }
  // The blur's variance gain for white noise is 1/(4πσ²).
  const double variance = 0.08 * 0.08 / (4 * CV_PI);
  EXPECT_NEAR(nps.std * nps.std, variance, 0.1 * variance);
}

// Lines that take away 25% of a smooth background: the contrast is 0.25 and the CNR the drawn
// step over the drawn noise.
TEST(ImageStatistics, VesselContrastMatchesTheDrawnContrast)
{
  const double background = 200;
  const double contrast = 0.25;
  const double noise = 2;
  const cv::Mat image =
    vdrr::test::DrawAngiogramLike(256, vdrr::test::TreeLines(256, 7), background, contrast, noise, 11);
  const vdrr::ImageStatistics s = vdrr::ComputeStatistics(image);
  EXPECT_NEAR(s.contrast, contrast, 0.025);
  EXPECT_GT(s.vesselFraction, 0.02);
  EXPECT_LT(s.vesselFraction, 0.12);
  // Near the lines the dome is at about 0.95 of its centre value.
  const double step = 0.95 * background * contrast / 255;
  const double noiseStd = std::sqrt(noise * noise + 1.0 / 12) / 255;
  EXPECT_NEAR(s.noiseStd, noiseStd, 0.1 * noiseStd);
  EXPECT_NEAR(s.cnr, step / noiseStd, 0.15 * step / noiseStd);
}

TEST(ImageStatistics, IntensityStatisticsOfAKnownImage)
{
  cv::Mat image(100, 100, CV_8U, cv::Scalar(100));
  image(cv::Rect(0, 0, 100, 10)).setTo(0);   // 10% black
  image(cv::Rect(0, 10, 100, 5)).setTo(255); // 5% white
  const vdrr::ImageStatistics s = vdrr::ComputeStatistics(image);
  EXPECT_DOUBLE_EQ(s.saturatedFraction, 0.15);
  EXPECT_NEAR(s.mean, (0.85 * 100 + 0.05 * 255) / 255, 1e-6);
  ASSERT_EQ(s.percentiles.size(), 5u);
  EXPECT_EQ(s.percentiles[0].second, 0);                   // p1
  EXPECT_NEAR(s.percentiles[2].second, 100.0 / 255, 1e-6); // p50
  EXPECT_EQ(s.percentiles[4].second, 1);                   // p99
  double sum = 0;
  for (const double h : s.histogram)
  {
    sum += h;
  }
  EXPECT_NEAR(sum, 1, 1e-9);
  EXPECT_NEAR(s.histogram.front(), 0.1, 1e-9);
  EXPECT_NEAR(s.histogram.back(), 0.05, 1e-9);
  EXPECT_NEAR(s.histogram[static_cast<int>(100.0 / 255 * 64)], 0.85, 1e-9);
  EXPECT_THROW(vdrr::ComputeStatistics(cv::Mat(8, 8, CV_32F, cv::Scalar(0))), std::invalid_argument);
}

TEST(ImageStatistics, JsonHasEveryScalarAndNullForNonFinite)
{
  const cv::Mat flat(64, 64, CV_8U, cv::Scalar(128));
  const vdrr::ImageStatistics s = vdrr::ComputeStatistics(flat);
  const nlohmann::json j = vdrr::ToJson(s);
  for (const auto & [name, value] : vdrr::ScalarStatistics(s))
  {
    ASSERT_TRUE(j.contains(name)) << name;
    EXPECT_EQ(j[name].is_null(), !std::isfinite(value)) << name;
  }
  EXPECT_TRUE(j["contrast"].is_null()); // no vessels in a flat image
  EXPECT_EQ(j["histogram"].size(), 64u);
}

// The real angiograms: every statistic finite, and a vessel mask of a plausible size.
TEST(ImageStatistics, ReferenceAngiograms)
{
  const std::filesystem::path directory = VDRR_REFERENCE_ANGIOGRAM_DIR;
  if (!std::filesystem::is_directory(directory))
  {
    GTEST_SKIP() << "reference angiograms not found at " << directory
                 << " (they live beside the project in ../shared/reference-angiograms)";
  }
  const std::vector<vdrr::NamedImage> images = vdrr::ReadGrayImageDirectory(directory.string());
  ASSERT_GE(images.size(), 1u);
  for (const auto & image : images)
  {
    const vdrr::ImageStatistics s = vdrr::ComputeStatistics(image.image);
    for (const auto & [name, value] : vdrr::ScalarStatistics(s))
    {
      EXPECT_TRUE(std::isfinite(value)) << image.name << ": " << name;
    }
    EXPECT_GT(s.noiseRois, 0) << image.name;
    EXPECT_GT(s.vesselFraction, 0.02) << image.name;
    EXPECT_LT(s.vesselFraction, 0.25) << image.name;
    EXPECT_GT(s.contrast, 0) << image.name;
  }
}

} // namespace
