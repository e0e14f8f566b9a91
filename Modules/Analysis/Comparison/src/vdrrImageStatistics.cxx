#include "vdrrImageStatistics.h"

#include "vdrrBackgroundSpectrum.h"
#include "vdrrGrayImage.h"
#include "vdrrPercentile.h"
#include "vdrrVesselSkeleton.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vdrr
{

namespace
{
constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

/** The p-th percentile (0..100) of a copy of `values` (vdrr::LinearPercentile, the display's
 * rule); NaN when empty. */
double
Percentile(std::vector<float> values, double p)
{
  return LinearPercentile(values, p);
}

/** The values of a CV_32F image where `mask` is set (all of them without a mask). */
std::vector<float>
Values(const cv::Mat & image, const cv::Mat & mask = cv::Mat())
{
  std::vector<float> values;
  values.reserve(image.total());
  for (int y = 0; y < image.rows; ++y)
  {
    const float * row = image.ptr<float>(y);
    const unsigned char * m = mask.empty() ? nullptr : mask.ptr<unsigned char>(y);
    for (int x = 0; x < image.cols; ++x)
    {
      if (!m || m[x])
      {
        values.push_back(row[x]);
      }
    }
  }
  return values;
}

cv::Mat
Disk(int radius)
{
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

/** The image minus its image border of `margin` pixels, as a mask (CV_8U 0/255). */
cv::Mat
InnerMask(cv::Size size, int margin)
{
  cv::Mat inner = cv::Mat::zeros(size, CV_8U);
  const int mx = std::min(margin, (size.width - 1) / 2);
  const int my = std::min(margin, (size.height - 1) / 2);
  inner(cv::Rect(mx, my, size.width - 2 * mx, size.height - 2 * my)).setTo(255);
  return inner;
}

/** The quadric a + bx + cy + dx² + exy + fy² that each noise ROI is detrended by: the 6 × N²
 * least-squares fitter (ROI pixels, row-major, to coefficients), the N² × 6 design matrix, and the
 * detrend's transfer T(k) = E|DFT(ROI − fit)(k)|² / E|DFT(ROI)(k)|² for white noise,
 * 1 − Σ_j |DFT q_j(k)|² / N² over an orthonormal basis q_j of the quadrics. Dividing by T undoes
 * the fit's loss of low-frequency power, so that white noise stays flat. */
struct Detrender
{
  cv::Mat fitter;
  cv::Mat design;
  cv::Mat transfer; // N × N, CV_64F, DFT order
};

Detrender
MakeDetrender(int n)
{
  Detrender d;
  d.design.create(n * n, 6, CV_64F);
  for (int y = 0; y < n; ++y)
  {
    for (int x = 0; x < n; ++x)
    {
      const double u = (x - 0.5 * (n - 1)) / n;
      const double v = (y - 0.5 * (n - 1)) / n;
      double * row = d.design.ptr<double>(y * n + x);
      row[0] = 1;
      row[1] = u;
      row[2] = v;
      row[3] = u * u;
      row[4] = u * v;
      row[5] = v * v;
    }
  }
  cv::invert(d.design, d.fitter, cv::DECOMP_SVD);
  cv::Mat w;
  cv::Mat basis;
  cv::Mat vt;
  cv::SVD::compute(d.design, w, basis, vt); // basis: N² × 6, orthonormal columns
  d.transfer = cv::Mat(n, n, CV_64F, cv::Scalar(1));
  for (int j = 0; j < basis.cols; ++j)
  {
    cv::Mat spectrum;
    cv::dft(basis.col(j).clone().reshape(1, n), spectrum, cv::DFT_COMPLEX_OUTPUT);
    std::vector<cv::Mat> parts;
    cv::split(spectrum, parts);
    d.transfer -= (parts[0].mul(parts[0]) + parts[1].mul(parts[1])) / (double(n) * n);
  }
  return d;
}

/** The NPS the way IEC 62220-1 measures it on detectors: square ROIs in flat regions, each detrended by a fitted
 * quadric so that anatomy's slow variation is not counted as noise, |DFT|²/N² averaged. */
nlohmann::json
Number(double value)
{
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json
Numbers(const std::vector<double> & values)
{
  nlohmann::json array = nlohmann::json::array();
  for (const double v : values)
  {
    array.push_back(Number(v));
  }
  return array;
}
} // namespace

NoisePowerSpectrum
MeasureNoisePowerSpectrum(const cv::Mat & image, const cv::Mat & flat, const StatisticsOptions & options)
{
  if (image.type() != CV_32F || flat.type() != CV_8U || flat.size() != image.size())
  {
    throw std::invalid_argument("noise power spectrum: expected a CV_32F image and a CV_8U mask of its size");
  }
  NoisePowerSpectrum estimate;
  const int n = options.noiseRoiSize;
  const int bins = options.npsBins;
  for (int b = 0; b < bins; ++b)
  {
    estimate.frequency.push_back((b + 0.5) * 0.5 / bins);
  }
  estimate.nps.assign(bins, NaN);
  if (n < 8 || image.cols < n || image.rows < n)
  {
    return estimate;
  }
  const Detrender detrender = MakeDetrender(n);
  std::vector<cv::Mat> residuals;
  std::vector<double> variances;
  // The grid starts at the border margin, where the flat region starts.
  const int margin = std::min(options.borderMargin, std::max(0, std::min(image.cols, image.rows) - n) / 2);
  for (int y0 = margin; y0 + n <= image.rows - margin; y0 += n)
  {
    for (int x0 = margin; x0 + n <= image.cols - margin; x0 += n)
    {
      const cv::Rect roi(x0, y0, n, n);
      if (cv::countNonZero(flat(roi)) != n * n)
      {
        continue;
      }
      cv::Mat pixels;
      image(roi).convertTo(pixels, CV_64F);
      pixels = pixels.clone().reshape(1, n * n);
      const cv::Mat residual = pixels - detrender.design * (detrender.fitter * pixels);
      variances.push_back(residual.dot(residual) / (n * n));
      residuals.push_back(residual.reshape(1, n));
    }
  }
  if (residuals.empty())
  {
    return estimate;
  }
  // Edges of anatomy (ribs, catheter) that slipped past the vessel mask are not noise.
  std::vector<double> sorted = variances;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double limit = options.noiseOutlierFactor * sorted[sorted.size() / 2];
  cv::Mat power = cv::Mat::zeros(n, n, CV_64F);
  for (std::size_t i = 0; i < residuals.size(); ++i)
  {
    if (variances[i] > limit)
    {
      continue;
    }
    cv::Mat spectrum;
    cv::dft(residuals[i], spectrum, cv::DFT_COMPLEX_OUTPUT);
    std::vector<cv::Mat> parts;
    cv::split(spectrum, parts);
    power += parts[0].mul(parts[0]) + parts[1].mul(parts[1]);
    ++estimate.rois;
  }
  const double samples = double(n) * n;
  power *= 1.0 / (estimate.rois * samples);

  std::vector<double> sum(bins, 0);
  std::vector<int> count(bins, 0);
  double total = 0;
  double high = 0;
  int highCount = 0;
  double low = 0;
  int lowCount = 0;
  for (int ky = 0; ky < n; ++ky)
  {
    for (int kx = 0; kx < n; ++kx)
    {
      total += power.at<double>(ky, kx);
      const double u = double(kx <= n / 2 ? kx : kx - n) / n;
      const double v = double(ky <= n / 2 ? ky : ky - n) / n;
      const double f = std::hypot(u, v);
      const double transfer = detrender.transfer.at<double>(ky, kx);
      // Frequencies the fit took most of (DC, the lowest few) carry too little to correct.
      if (f > 0.5 || transfer < 0.5)
      {
        continue;
      }
      const double value = power.at<double>(ky, kx) / transfer;
      const int b = std::min(bins - 1, static_cast<int>(f / 0.5 * bins));
      sum[b] += value;
      ++count[b];
      if (f >= 0.25)
      {
        high += value;
        ++highCount;
      }
      if (f <= 0.125)
      {
        low += value;
        ++lowCount;
      }
    }
  }
  for (int b = 0; b < bins; ++b)
  {
    estimate.nps[b] = count[b] ? sum[b] / count[b] : NaN;
  }
  // ∫NPS du dv with du dv = 1/N²; the fit removed 6 of the N² degrees of freedom.
  estimate.std = std::sqrt(total / samples * samples / (samples - 6));
  estimate.highLowRatio = (highCount && lowCount && low > 0) ? (high / highCount) / (low / lowCount) : NaN;
  return estimate;
}

cv::Mat
VesselMask(const cv::Mat & response, const StatisticsOptions & options)
{
  const cv::Mat inner = InnerMask(response.size(), options.borderMargin);
  const double scale = Percentile(Values(response, inner), options.vesselScalePercentile);
  cv::Mat mask = cv::Mat::zeros(response.size(), CV_8U);
  if (!(scale > 0))
  {
    return mask;
  }
  cv::Mat scaled;
  response.convertTo(scaled, CV_8U, 255.0 / scale);
  // Otsu over the inner region only: the border would add a spike of zeros.
  std::vector<unsigned char> innerValues;
  for (int y = 0; y < scaled.rows; ++y)
  {
    for (int x = 0; x < scaled.cols; ++x)
    {
      if (inner.at<unsigned char>(y, x))
      {
        innerValues.push_back(scaled.at<unsigned char>(y, x));
      }
    }
  }
  const cv::Mat row(1, static_cast<int>(innerValues.size()), CV_8U, innerValues.data());
  cv::Mat ignored;
  const double high = cv::threshold(row, ignored, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  // Hysteresis, as Canny does for edges: parts above a lower threshold are vessels where they
  // touch a part above Otsu's, which follows thin distal vessels out from the trunks they join.
  cv::Mat strong;
  cv::threshold(scaled, strong, high, 255, cv::THRESH_BINARY);
  cv::threshold(scaled, mask, options.hysteresisRatio * high, 255, cv::THRESH_BINARY);
  strong &= inner;
  mask &= inner;
  if (options.maskOpeningRadius > 0)
  {
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, Disk(options.maskOpeningRadius));
  }
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int components = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<unsigned char> seeded(components, 0);
  for (int y = 0; y < mask.rows; ++y)
  {
    const int * l = labels.ptr<int>(y);
    const unsigned char * s = strong.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x)
    {
      if (s[x] && l[x])
      {
        seeded[l[x]] = 1;
      }
    }
  }
  std::vector<unsigned char> keep(components, 0);
  for (int i = 1; i < components; ++i)
  {
    keep[i] = seeded[i] && stats.at<int>(i, cv::CC_STAT_AREA) >= options.minVesselComponentArea ? 255 : 0;
  }
  for (int y = 0; y < mask.rows; ++y)
  {
    const int * l = labels.ptr<int>(y);
    unsigned char * m = mask.ptr<unsigned char>(y);
    for (int x = 0; x < mask.cols; ++x)
    {
      m[x] = keep[l[x]];
    }
  }
  return mask;
}

ImageStatistics
ComputeStatistics(const cv::Mat & gray, const StatisticsOptions & options)
{
  CheckGrayImage(gray, "image");
  if (options.histogramBins < 2 || options.npsBins < 1 || options.noiseRoiSize < 8 || options.ringWidth < 1 ||
      options.ringGap < 0 || options.borderMargin < 0)
  {
    throw std::invalid_argument("statistics: expected histogramBins >= 2, npsBins >= 1, noiseRoiSize >= 8, "
                                "ringWidth >= 1, ringGap >= 0 and borderMargin >= 0");
  }
  const cv::Mat image = NormalizedGray(gray);
  ImageStatistics s;
  s.width = image.cols;
  s.height = image.rows;
  s.bitDepth = gray.depth() == CV_8U ? 8 : 16;

  cv::Scalar mean;
  cv::Scalar std;
  cv::meanStdDev(image, mean, std);
  s.mean = mean[0];
  s.std = std[0];
  const std::vector<float> all = Values(image);
  for (const double p : { 1.0, 5.0, 50.0, 95.0, 99.0 })
  {
    s.percentiles.emplace_back(p, Percentile(all, p));
  }
  s.histogram.assign(options.histogramBins, 0);
  for (const float v : all)
  {
    const int b = std::clamp(static_cast<int>(v * options.histogramBins), 0, options.histogramBins - 1);
    s.histogram[b] += 1.0 / all.size();
  }
  const double fullScale = gray.depth() == CV_8U ? 255 : 65535;
  const int saturated = cv::countNonZero(gray == 0) + cv::countNonZero(gray == fullScale);
  s.saturatedFraction = double(saturated) / gray.total();
  cv::Mat dx;
  cv::Mat dy;
  cv::Sobel(image, dx, CV_32F, 1, 0, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::Sobel(image, dy, CV_32F, 0, 1, 3, 1.0 / 8, 0, cv::BORDER_REFLECT);
  cv::Mat magnitude;
  cv::magnitude(dx, dy, magnitude);
  s.meanGradient = cv::mean(magnitude)[0];

  const VesselnessResult vesselness = ComputeVesselness(image, options.vesselness);
  s.vesselnessC = vesselness.c;
  const cv::Mat inner = InnerMask(image.size(), options.borderMargin);
  const std::vector<float> response = Values(vesselness.response, inner);
  s.vesselnessMean = cv::mean(vesselness.response, inner)[0];
  s.vesselnessP95 = Percentile(response, 95);
  s.vesselnessP99 = Percentile(response, 99);

  const cv::Mat vessels = VesselMask(vesselness.response, options);
  s.vesselFraction = double(cv::countNonZero(vessels)) / vessels.total();
  cv::Mat nearVessels;
  cv::Mat aroundVessels;
  cv::dilate(vessels, nearVessels, Disk(options.ringGap));
  cv::dilate(vessels, aroundVessels, Disk(options.ringGap + options.ringWidth));
  const cv::Mat ring = (aroundVessels & ~nearVessels) & inner;
  s.vesselMedian = Percentile(Values(image, vessels), 50);
  s.backgroundMedian = Percentile(Values(image, ring), 50);
  s.contrast = (s.backgroundMedian - s.vesselMedian) / s.backgroundMedian;

  const NoisePowerSpectrum noise = MeasureNoisePowerSpectrum(image, inner & ~aroundVessels, options);
  s.noiseRois = noise.rois;
  s.npsFrequency = noise.frequency;
  s.nps = noise.nps;
  s.noiseStd = noise.std;
  s.npsHighLowRatio = noise.highLowRatio;
  s.cnr = (s.backgroundMedian - s.vesselMedian) / s.noiseStd;

  const VesselSkeletonStatistics skeleton = MeasureVesselSkeleton(vessels);
  s.skeletonLength = skeleton.length;
  s.thinVesselFraction = skeleton.thinFraction;
  s.branchDensity = skeleton.branchDensity;
  const BackgroundSpectrum background = MeasureBackgroundSpectrum(image, vessels);
  s.spectrumSlope = background.slope;
  s.largeScaleVariation = background.largeScaleVariation;
  return s;
}

std::vector<std::pair<std::string, double>>
ScalarStatistics(const ImageStatistics & s)
{
  std::vector<std::pair<std::string, double>> scalars { { "mean", s.mean }, { "std", s.std } };
  for (const auto & [p, value] : s.percentiles)
  {
    scalars.emplace_back("p" + std::to_string(static_cast<int>(p)), value);
  }
  const std::vector<std::pair<std::string, double>> rest { { "saturatedFraction", s.saturatedFraction },
                                                           { "meanGradient", s.meanGradient },
                                                           { "noiseStd", s.noiseStd },
                                                           { "npsHighLowRatio", s.npsHighLowRatio },
                                                           { "vesselFraction", s.vesselFraction },
                                                           { "vesselMedian", s.vesselMedian },
                                                           { "backgroundMedian", s.backgroundMedian },
                                                           { "contrast", s.contrast },
                                                           { "cnr", s.cnr },
                                                           { "vesselnessMean", s.vesselnessMean },
                                                           { "vesselnessP95", s.vesselnessP95 },
                                                           { "vesselnessP99", s.vesselnessP99 },
                                                           { "skeletonLength", s.skeletonLength },
                                                           { "thinVesselFraction", s.thinVesselFraction },
                                                           { "branchDensity", s.branchDensity },
                                                           { "spectrumSlope", s.spectrumSlope },
                                                           { "largeScaleVariation", s.largeScaleVariation } };
  scalars.insert(scalars.end(), rest.begin(), rest.end());
  return scalars;
}

nlohmann::json
ToJson(const ImageStatistics & s)
{
  nlohmann::json j;
  j["width"] = s.width;
  j["height"] = s.height;
  j["bitDepth"] = s.bitDepth;
  for (const auto & [name, value] : ScalarStatistics(s))
  {
    j[name] = Number(value);
  }
  j["histogram"] = Numbers(s.histogram);
  j["noiseRois"] = s.noiseRois;
  j["npsFrequency"] = Numbers(s.npsFrequency);
  j["nps"] = Numbers(s.nps);
  j["vesselnessC"] = Number(s.vesselnessC);
  return j;
}

} // namespace vdrr
