#ifndef vdrrRealismReport_h
#define vdrrRealismReport_h

#include "vdrrGrayImage.h"
#include "vdrrImageStatistics.h"

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace vdrr
{

/** Two images compared pixel by pixel (meaningful for images of the same scene) and by statistics. */
struct PairComparison
{
  std::string nameA;
  std::string nameB;
  cv::Size sizeA;
  cv::Size sizeB;
  bool resized = false;     ///< B was resized to A's size (cv::INTER_AREA) for SSIM, PSNR and NCC
  double ssim = 0;          ///< cv::quality::QualitySSIM on intensities scaled to [0, 255]
  double psnr = 0;          ///< cv::quality::QualityPSNR, peak 255; +infinity for identical images
  double ncc = 0;           ///< zero-mean normalised cross-correlation, in [−1, 1]
  double bhattacharyya = 0; ///< cv::compareHist HISTCMP_BHATTACHARYYA of the normalised histograms
  double chiSquare = 0;     ///< cv::compareHist HISTCMP_CHISQR_ALT (symmetric chi-square)
  double earthMovers = 0;   ///< 1-D EMD Σ|CDF_A − CDF_B|·Δ, in intensity units (fraction of full scale)
  ImageStatistics statisticsA;
  ImageStatistics statisticsB;
};

/** Compare two 8- or 16-bit gray images (depths may differ: both are normalised to [0, 1]). */
PairComparison ComparePair(const cv::Mat & a, const cv::Mat & b, const StatisticsOptions & options = {});

/** As above, naming the images. */
PairComparison ComparePair(const NamedImage & a, const NamedImage & b, const StatisticsOptions & options = {});

/** JSON of a pair comparison; PSNR of identical images is null with "identical": true; the
 * "differences" object holds B − A for every scalar statistic. */
nlohmann::json ToJson(const PairComparison & comparison);

/** One statistic over the reference images, and each synthetic image's value against it. */
struct StatisticComparison
{
  std::string statistic;
  double referenceMin = 0;
  double referenceMedian = 0;
  double referenceMax = 0;
  double referenceMean = 0;
  double referenceStd = 0;       ///< sample standard deviation (0 with one reference)
  std::vector<double> synthetic; ///< one value per synthetic image
  std::vector<bool> withinRange; ///< referenceMin ≤ value ≤ referenceMax
  std::vector<double> z;         ///< (value − reference mean) / reference std (±inf when std is 0)
  double syntheticMedian = 0;
  bool syntheticMedianWithinRange = false;
};

/** Synthetic images judged against real ones by the distributions of their statistics (they show
 * different patients, so nothing is compared pixel by pixel). */
struct RealismReport
{
  std::vector<std::string> referenceNames;
  std::vector<std::string> syntheticNames;
  std::vector<ImageStatistics> references;
  std::vector<ImageStatistics> synthetics;
  std::vector<StatisticComparison> statistics; ///< in ScalarStatistics() order
};

/** Throws std::invalid_argument when either list is empty or an image is not 8/16-bit gray. */
RealismReport CompareWithReferences(const std::vector<NamedImage> & references,
                                    const std::vector<NamedImage> & synthetics,
                                    const StatisticsOptions & options = {});

nlohmann::json ToJson(const RealismReport & report);

/** A Markdown table: statistic | ours (median over synthetic images) | reference range [min, max] | in range. */
std::string MarkdownTable(const RealismReport & report);

} // namespace vdrr

#endif
