#include "vdrrVesselSkeleton.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

namespace vdrr
{

VesselSkeletonStatistics
MeasureVesselSkeleton(const cv::Mat & mask)
{
  VesselSkeletonStatistics s;
  if (cv::countNonZero(mask) == 0)
  {
    return s;
  }
  cv::Mat skeleton;
  cv::ximgproc::thinning(mask, skeleton, cv::ximgproc::THINNING_ZHANGSUEN);
  cv::Mat distance;
  cv::distanceTransform(mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const double thinDiameter = mask.cols / 128.0;
  int pixels = 0;
  int thin = 0;
  int branches = 0;
  for (int y = 0; y < skeleton.rows; ++y)
  {
    for (int x = 0; x < skeleton.cols; ++x)
    {
      if (!skeleton.at<unsigned char>(y, x))
      {
        continue;
      }
      ++pixels;
      // Across a vessel w pixels wide the centre pixel lies (w + 1)/2 from the nearest outside pixel.
      thin += 2 * distance.at<float>(y, x) - 1 <= thinDiameter ? 1 : 0;
      int neighbours = 0;
      for (int dy = -1; dy <= 1; ++dy)
      {
        for (int dx = -1; dx <= 1; ++dx)
        {
          const int yy = y + dy;
          const int xx = x + dx;
          if ((dx || dy) && yy >= 0 && xx >= 0 && yy < skeleton.rows && xx < skeleton.cols &&
              skeleton.at<unsigned char>(yy, xx))
          {
            ++neighbours;
          }
        }
      }
      branches += neighbours >= 3 ? 1 : 0;
    }
  }
  s.length = double(pixels) / mask.cols;
  s.thinFraction = pixels ? double(thin) / pixels : 0;
  s.branchDensity = s.length > 0 ? branches / s.length : 0;
  return s;
}

} // namespace vdrr
