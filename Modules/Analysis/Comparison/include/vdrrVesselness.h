#ifndef vdrrVesselness_h
#define vdrrVesselness_h

#include <opencv2/core.hpp>

#include <vector>

namespace vdrr
{

/** Parameters of Frangi's 2-D multiscale vesselness (Frangi et al., MICCAI 1998). */
struct VesselnessOptions
{
  std::vector<double> scales { 1, 2, 3, 4 }; ///< Gaussian σ in pixels
  double beta = 0.5;                         ///< weight of the blob measure R_B = λ1/λ2
  double c = 0;            ///< weight of the structure measure S = ‖H‖_F; 0: half the largest S over all scales
  bool darkVessels = true; ///< dark tubes on a bright background (angiograms): keep λ2 > 0
};

/** What ComputeVesselness found besides the response. */
struct VesselnessResult
{
  cv::Mat response;  ///< CV_32F, in [0, 1): the maximum over scales
  cv::Mat bestScale; ///< CV_32F, the σ at which each pixel's maximum was reached (0 where response is 0)
  double c = 0;      ///< the c that was used
};

/** Sampled Gaussian g and its derivatives as correlation kernels (cv::sepFilter2D correlates, so
 * the odd first-derivative kernel is g'(−t)); radius ⌈4σ⌉, CV_64F columns. g sums to 1 and g'' to 0
 * exactly, so that a constant image has no response and a linear ramp no second derivative. The
 * vesselness's Hessians are made with them, and so is registration's sub-pixel ridge. */
struct GaussianKernels
{
  cv::Mat g;
  cv::Mat g1;
  cv::Mat g2;
};
GaussianKernels MakeGaussianKernels(double sigma);

/** Frangi's vesselness of a gray image (any depth, one channel; intensities as given, so pass
 * NormalizedGray() for a response independent of bit depth). The Hessian comes from Gaussian
 * derivative kernels at each σ, scale-normalised by σ²; with |λ1| ≤ |λ2|,
 * V = exp(−R_B²/2β²)·(1 − exp(−S²/2c²)) where λ2 has the sign of a dark (or bright) tube, else 0. */
VesselnessResult ComputeVesselness(const cv::Mat & image, const VesselnessOptions & options = {});

} // namespace vdrr

#endif
