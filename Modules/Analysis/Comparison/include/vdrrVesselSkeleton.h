#ifndef vdrrVesselSkeleton_h
#define vdrrVesselSkeleton_h

#include <opencv2/core.hpp>

namespace vdrr
{

/** The shape of a vessel mask's centreline network, in units that do not depend on the image's pixel
 * count (real frames come at 300² and 512²): what separates a tree of a dozen smooth segments from a
 * patient's dozens of branches and thin distal twigs, which intensity statistics cannot see. */
struct VesselSkeletonStatistics
{
  /** Skeleton length (8-connected thinning of the mask, in pixels) over the image width. */
  double length = 0;
  /** Fraction of the skeleton where the vessel is at most width/128 wide (4 pixels at 512²):
   * 2d − 1 pixels, d the distance from the skeleton pixel to the nearest pixel outside the mask. */
  double thinFraction = 0;
  /** Branch points (skeleton pixels with three or more skeleton neighbours) per image width of
   * skeleton length. */
  double branchDensity = 0;
};

/** Skeleton statistics of a vessel mask (CV_8U, 0/255), by Zhang–Suen thinning (OpenCV ximgproc)
 * and the L2 distance transform. An empty mask gives zeros. */
VesselSkeletonStatistics MeasureVesselSkeleton(const cv::Mat & mask);

} // namespace vdrr

#endif
