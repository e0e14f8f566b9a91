#include "vdrrVesselDistanceMap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

/** A 256² frame, bright, with a dark vertical vessel of Gaussian profile (σ = 3 px) centred at
 * column `centre` (sub-pixel), as a displayed angiogram shows one. */
cv::Mat
VerticalVessel(double centre)
{
  cv::Mat frame(256, 256, CV_8U);
  for (int r = 0; r < frame.rows; ++r)
  {
    for (int c = 0; c < frame.cols; ++c)
    {
      const double x = c - centre;
      frame.at<unsigned char>(r, c) = static_cast<unsigned char>(std::lround(200 - 120 * std::exp(-x * x / 18)));
    }
  }
  return frame;
}

} // namespace

TEST(VesselDistanceMap, MeasuresTheDistanceToTheVesselsRidgeToASmallFractionOfAPixel)
{
  const double centre = 100.3;
  const vdrr::VesselDistanceMap map(VerticalVessel(centre), 1);
  ASSERT_FALSE(map.Empty());
  for (const double row : { 60.0, 128.0, 190.0 })
  {
    EXPECT_NEAR(map.Sample(centre, row), 0, 0.1) << row;
    EXPECT_NEAR(map.Sample(centre + 7, row), 7, 0.1) << row;
    EXPECT_NEAR(map.Sample(centre - 4.5, row), 4.5, 0.1) << row;
    double du = 0;
    double dv = 0;
    map.Sample(centre + 5, row, &du, &dv);
    EXPECT_NEAR(du, 1, 1e-6); // away from the vessel, across it
    EXPECT_NEAR(dv, 0, 1e-6);
  }
}

TEST(VesselDistanceMap, ACoarseLevelMeasuresInFullResolutionPixels)
{
  const vdrr::VesselDistanceMap map(VerticalVessel(100.3), 4);
  EXPECT_EQ(map.Factor(), 4u);
  // A quarter resolution places the ridge to within a level pixel (4 full-resolution pixels).
  EXPECT_NEAR(map.Sample(140, 128), 40, 4);
  EXPECT_LT(map.Sample(100, 128), 4);
}

TEST(VesselDistanceMap, IgnoresTheFramesBorderAndEdgesAndFindsNothingInAFlatFrame)
{
  // A dark band along the left border (a collimator blade) and a step edge (the heart's border):
  // no vessel in either. The covered field stops short of the border band.
  cv::Mat frame(256, 256, CV_8U, cv::Scalar(200));
  frame(cv::Rect(0, 0, 12, 256)).setTo(60);
  frame(cv::Rect(128, 0, 128, 256)).setTo(150);
  const vdrr::VesselDistanceMap edges(frame, 1);
  EXPECT_TRUE(edges.Empty());
  EXPECT_FALSE(edges.Covers(5, 128));
  EXPECT_TRUE(edges.Covers(128, 128));
  const vdrr::VesselDistanceMap flat(cv::Mat(64, 64, CV_16U, cv::Scalar(30000)), 1);
  EXPECT_TRUE(flat.Empty());
  EXPECT_THROW(vdrr::VesselDistanceMap(cv::Mat(), 1), std::invalid_argument);
  EXPECT_THROW(vdrr::VesselDistanceMap(frame, 32), std::invalid_argument);
}
