#ifndef vdrrImageStatistics_h
#define vdrrImageStatistics_h

#include "vdrrVesselness.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <string>
#include <utility>
#include <vector>

namespace vdrr
{

/** How ComputeStatistics measures an image. Lengths in pixels, frequencies in cycles/pixel. */
struct StatisticsOptions
{
  VesselnessOptions vesselness;
  int histogramBins = 64;
  /** Vessel mask: Otsu's threshold on the response (inside the border margin), with the response scaled to 8 bits by
   * this percentile of itself (so that one very strong structure does not set the scale). */
  double vesselScalePercentile = 99.5;
  /** Hysteresis: response above this fraction of Otsu's threshold is vessel where it is connected
   * to response above Otsu's threshold. 1: Otsu alone. */
  double hysteresisRatio = 0.5;
  int maskOpeningRadius = 1;       ///< morphological opening that removes specks from the vessel mask
  int minVesselComponentArea = 50; ///< connected parts of the mask smaller than this are dropped
  int ringGap = 2;                 ///< background ring: from this far outside the vessels...
  int ringWidth = 6;               ///< ...this wide
  int borderMargin = 16;           ///< pixels this close to the image edge are ignored by mask and noise
  int noiseRoiSize = 32;           ///< side of the square ROIs of the noise power spectrum
  int npsBins = 8;                 ///< radial bins of the NPS curve over (0, 0.5] cycles/pixel
  /** ROIs whose detrended variance exceeds this multiple of the median ROI's are structure, not noise. */
  double noiseOutlierFactor = 3;
};

/** Statistics of one gray image, intensities normalised to [0, 1] (8-bit /255, 16-bit /65535). */
struct ImageStatistics
{
  int width = 0;
  int height = 0;
  int bitDepth = 0;
  double mean = 0;
  double std = 0;
  std::vector<std::pair<double, double>> percentiles; ///< (p, value) for p = 1, 5, 50, 95, 99
  std::vector<double> histogram;                      ///< histogramBins bins over [0, 1], summing to 1
  double saturatedFraction = 0;                       ///< pixels at 0 or at the full-scale value
  double meanGradient = 0; ///< mean Sobel gradient magnitude, intensity per pixel (sharpness)

  // Noise: NPS(u, v) = |DFT(ROI − fitted quadric)|² / N², averaged over flat ROIs, so that
  // ∫NPS du dv is the noise variance.
  int noiseRois = 0;
  std::vector<double> npsFrequency; ///< bin centres, cycles/pixel
  std::vector<double> nps;          ///< radially averaged NPS, intensity²·pixel²
  double noiseStd = 0;              ///< √(∫NPS), the noise standard deviation
  double npsHighLowRatio = 0;       ///< mean NPS over [0.25, 0.5] / mean NPS over (0, 0.125] cycles/pixel

  // Vessels: mask from the Frangi response, background ring around it.
  double vesselFraction = 0;   ///< vessel mask area / image area
  double vesselMedian = 0;     ///< median intensity inside the mask
  double backgroundMedian = 0; ///< median intensity in the ring
  double contrast = 0;         ///< (background median − vessel median) / background median
  double cnr = 0;              ///< (background median − vessel median) / noise std
  double vesselnessMean = 0;
  double vesselnessP95 = 0;
  double vesselnessP99 = 0;
  double vesselnessC = 0; ///< Frangi's c that was used

  // Shape of the vessel network and of the background (vdrrVesselSkeleton.h, vdrrBackgroundSpectrum.h).
  double skeletonLength = 0;      ///< skeleton length of the vessel mask / image width
  double thinVesselFraction = 0;  ///< fraction of that skeleton at most width/128 wide
  double branchDensity = 0;       ///< skeleton branch points per image width of skeleton
  double spectrumSlope = 0;       ///< log–log slope of the background's power spectrum, 4–64 cycles/width
  double largeScaleVariation = 0; ///< std/mean of the background in 16 × 16 blocks
};

/** The statistics of an 8- or 16-bit one-channel image; throws std::invalid_argument otherwise. */
ImageStatistics ComputeStatistics(const cv::Mat & gray, const StatisticsOptions & options = {});

/** A noise power spectrum, NPS(u, v) = |DFT(ROI − fitted quadric)|² / N² averaged over ROIs. */
struct NoisePowerSpectrum
{
  int rois = 0;                  ///< ROIs averaged
  std::vector<double> frequency; ///< radial bin centres, cycles/pixel
  std::vector<double> nps;       ///< radial average, corrected for the detrend's loss (NaN: no ROI)
  double std = 0;                ///< √(∫NPS du dv)
  double highLowRatio = 0;       ///< mean NPS over [0.25, 0.5] / mean over (0, 0.125] cycles/pixel
};

/** The NPS of `image` (CV_32F) from the square noiseRoiSize ROIs, on a grid from the border
 * margin, that lie wholly where `flat` (CV_8U) is set; ROIs with a variance above
 * noiseOutlierFactor × the median ROI's are left out. */
NoisePowerSpectrum MeasureNoisePowerSpectrum(const cv::Mat & image,
                                             const cv::Mat & flat,
                                             const StatisticsOptions & options = {});

/** The vessel mask (CV_8U, 0/255) ComputeStatistics uses, from a Frangi response. */
cv::Mat VesselMask(const cv::Mat & response, const StatisticsOptions & options = {});

/** Every scalar statistic by name, in a fixed order: what the realism report compares. */
std::vector<std::pair<std::string, double>> ScalarStatistics(const ImageStatistics & statistics);

/** JSON of the statistics; non-finite numbers are written as null. */
nlohmann::json ToJson(const ImageStatistics & statistics);

} // namespace vdrr

#endif
