#include "vdrrVesselness.h"
#include "vdrrComparisonTestImages.h"
#include "vdrrGrayImage.h"

#include <gtest/gtest.h>

namespace
{

vdrr::VesselnessOptions
FineScales()
{
  vdrr::VesselnessOptions options;
  options.scales.clear();
  for (double s = 0.5; s <= 5.0 + 1e-9; s += 0.25)
  {
    options.scales.push_back(s);
  }
  return options;
}

class VesselnessOfALine : public testing::TestWithParam<double>
{
};

// A vertical dark bar of width w: the response peaks on its centreline, at the scale where the
// σ²-normalised second derivative of a bar at its centre, (w/σ)·exp(−w²/8σ²)/√(2π), is largest:
// σ = w/2 (w/(2√3), the bar's own standard deviation, is where a Gaussian-profile line would peak).
TEST_P(VesselnessOfALine, PeaksOnTheCentrelineAtScaleHalfTheWidth)
{
  const double width = GetParam();
  const int size = 128;
  const double centre = 64;
  const cv::Mat image =
    vdrr::test::DrawAngiogramLike(size, { { centre, -50, centre, size + 50, width } }, 200, 0.3, 0, 1, false);
  const vdrr::VesselnessResult v = vdrr::ComputeVesselness(vdrr::NormalizedGray(image), FineScales());
  const int row = size / 2;
  cv::Point peak;
  double peakValue = 0;
  cv::minMaxLoc(v.response.row(row), nullptr, &peakValue, nullptr, &peak);
  EXPECT_NEAR(peak.x, centre, 0.5);
  EXPECT_GT(peakValue, 0.5);
  EXPECT_NEAR(v.bestScale.at<float>(row, static_cast<int>(centre)), width / 2, 0.25);
  // Away from the line (more than 3 widths plus the kernel's reach) the background is flat.
  for (int x = 0; x < size; ++x)
  {
    if (std::abs(x - centre) > 3 * width + 4 * 5)
    {
      EXPECT_LT(v.response.at<float>(row, x), 1e-3 * peakValue) << "x = " << x;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Widths, VesselnessOfALine, testing::Values(3.0, 4.0, 6.0));

TEST(Vesselness, BrightLinesAndConstantImagesHaveNoResponse)
{
  // The dark-vessel sign rule: a bright line is a ridge (λ2 < 0), not a vessel. Only its flanks,
  // where the profile turns concave up, answer, and weaker than a dark line of the same contrast.
  const cv::Mat dark = vdrr::test::DrawAngiogramLike(96, { { 48, -10, 48, 110, 4 } }, 200, 0.3, 0, 1, false);
  const cv::Mat bright = 255 - dark;
  const vdrr::VesselnessResult d = vdrr::ComputeVesselness(vdrr::NormalizedGray(dark));
  const vdrr::VesselnessResult b = vdrr::ComputeVesselness(vdrr::NormalizedGray(bright));
  double darkPeak = 0;
  double brightPeak = 0;
  cv::minMaxLoc(d.response, nullptr, &darkPeak);
  cv::minMaxLoc(b.response, nullptr, &brightPeak);
  for (int y = 0; y < 96; ++y)
  {
    EXPECT_EQ(b.response.at<float>(y, 48), 0) << "y = " << y;
  }
  EXPECT_LT(brightPeak, 0.5 * darkPeak);
  const vdrr::VesselnessResult flat = vdrr::ComputeVesselness(cv::Mat(64, 64, CV_32F, cv::Scalar(0.7)));
  EXPECT_EQ(cv::countNonZero(flat.response), 0);
}

TEST(Vesselness, CDefaultsToHalfTheLargestHessianNormAndCanBeFixed)
{
  const cv::Mat image = vdrr::test::DrawAngiogramLike(96, { { 48, -10, 48, 110, 4 } }, 200, 0.3, 0, 1, false);
  vdrr::VesselnessOptions options;
  const vdrr::VesselnessResult automatic = vdrr::ComputeVesselness(vdrr::NormalizedGray(image), options);
  EXPECT_GT(automatic.c, 0);
  options.c = 2 * automatic.c; // a larger c weakens every response
  const vdrr::VesselnessResult fixed = vdrr::ComputeVesselness(vdrr::NormalizedGray(image), options);
  EXPECT_EQ(fixed.c, options.c);
  double a = 0;
  double f = 0;
  cv::minMaxLoc(automatic.response, nullptr, &a);
  cv::minMaxLoc(fixed.response, nullptr, &f);
  EXPECT_LT(f, a);
  options.scales = { 0 };
  EXPECT_THROW(vdrr::ComputeVesselness(vdrr::NormalizedGray(image), options), std::invalid_argument);
}

} // namespace
