#include "vdrrRealismReport.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/quality.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vdrr
{

namespace
{
nlohmann::json
Number(double value)
{
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

double
Median(std::vector<double> values)
{
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

cv::Mat
HistogramMat(const std::vector<double> & histogram)
{
  cv::Mat mat(static_cast<int>(histogram.size()), 1, CV_32F);
  for (std::size_t i = 0; i < histogram.size(); ++i)
  {
    mat.at<float>(static_cast<int>(i)) = static_cast<float>(histogram[i]);
  }
  return mat;
}

/** A short number for the table: 3 significant digits, or "n/a" for NaN/inf. */
std::string
Short(double value)
{
  if (!std::isfinite(value))
  {
    return "n/a";
  }
  std::ostringstream s;
  s << std::setprecision(3) << value;
  return s.str();
}
} // namespace

PairComparison
ComparePair(const NamedImage & a, const NamedImage & b, const StatisticsOptions & options)
{
  CheckGrayImage(a.image, a.name);
  CheckGrayImage(b.image, b.name);
  PairComparison result;
  result.nameA = a.name;
  result.nameB = b.name;
  result.sizeA = a.image.size();
  result.sizeB = b.image.size();

  // Both on one scale, [0, 255] as doubles: SSIM's constants (0.01·255)², (0.03·255)² and PSNR's
  // peak assume it, and an 8-bit image can then be compared with a 16-bit one.
  cv::Mat fa = NormalizedGray(a.image) * 255.0;
  cv::Mat fb = NormalizedGray(b.image) * 255.0;
  fa.convertTo(fa, CV_64F);
  fb.convertTo(fb, CV_64F);
  if (fb.size() != fa.size())
  {
    cv::resize(fb, fb, fa.size(), 0, 0, cv::INTER_AREA);
    result.resized = true;
  }
  cv::Mat map;
  result.ssim = cv::quality::QualitySSIM::compute(fa, fb, map)[0];
  result.psnr = cv::quality::QualityPSNR::compute(fa, fb, map, 255.0)[0];

  const cv::Mat za = fa - cv::mean(fa)[0];
  const cv::Mat zb = fb - cv::mean(fb)[0];
  result.ncc = za.dot(zb) / std::sqrt(za.dot(za) * zb.dot(zb));

  result.statisticsA = ComputeStatistics(a.image, options);
  result.statisticsB = ComputeStatistics(b.image, options);
  const cv::Mat ha = HistogramMat(result.statisticsA.histogram);
  const cv::Mat hb = HistogramMat(result.statisticsB.histogram);
  result.bhattacharyya = cv::compareHist(ha, hb, cv::HISTCMP_BHATTACHARYYA);
  result.chiSquare = cv::compareHist(ha, hb, cv::HISTCMP_CHISQR_ALT);
  double cdfA = 0;
  double cdfB = 0;
  const double binWidth = 1.0 / result.statisticsA.histogram.size();
  for (std::size_t i = 0; i < result.statisticsA.histogram.size(); ++i)
  {
    cdfA += result.statisticsA.histogram[i];
    cdfB += result.statisticsB.histogram[i];
    result.earthMovers += std::abs(cdfA - cdfB) * binWidth;
  }
  return result;
}

PairComparison
ComparePair(const cv::Mat & a, const cv::Mat & b, const StatisticsOptions & options)
{
  return ComparePair(NamedImage { "A", a }, NamedImage { "B", b }, options);
}

nlohmann::json
ToJson(const PairComparison & c)
{
  nlohmann::json j;
  j["a"] = c.nameA;
  j["b"] = c.nameB;
  j["sizeA"] = { c.sizeA.width, c.sizeA.height };
  j["sizeB"] = { c.sizeB.width, c.sizeB.height };
  j["resizedBToA"] = c.resized;
  if (c.resized)
  {
    j["note"] = "B was resized to A's size with cv::INTER_AREA for SSIM, PSNR and NCC";
  }
  j["ssim"] = Number(c.ssim);
  j["psnr"] = Number(c.psnr);
  j["identical"] = std::isinf(c.psnr);
  j["ncc"] = Number(c.ncc);
  j["bhattacharyya"] = Number(c.bhattacharyya);
  j["chiSquare"] = Number(c.chiSquare);
  j["earthMovers"] = Number(c.earthMovers);
  j["statisticsA"] = ToJson(c.statisticsA);
  j["statisticsB"] = ToJson(c.statisticsB);
  nlohmann::json differences;
  const auto sa = ScalarStatistics(c.statisticsA);
  const auto sb = ScalarStatistics(c.statisticsB);
  for (std::size_t i = 0; i < sa.size(); ++i)
  {
    differences[sa[i].first] = Number(sb[i].second - sa[i].second);
  }
  j["differences"] = differences;
  return j;
}

RealismReport
CompareWithReferences(const std::vector<NamedImage> & references,
                      const std::vector<NamedImage> & synthetics,
                      const StatisticsOptions & options)
{
  if (references.empty() || synthetics.empty())
  {
    throw std::invalid_argument("realism report: expected at least one reference and one synthetic image");
  }
  RealismReport report;
  for (const auto & image : references)
  {
    CheckGrayImage(image.image, image.name);
    report.referenceNames.push_back(image.name);
    report.references.push_back(ComputeStatistics(image.image, options));
  }
  for (const auto & image : synthetics)
  {
    CheckGrayImage(image.image, image.name);
    report.syntheticNames.push_back(image.name);
    report.synthetics.push_back(ComputeStatistics(image.image, options));
  }
  const std::size_t count = ScalarStatistics(report.references.front()).size();
  for (std::size_t k = 0; k < count; ++k)
  {
    StatisticComparison c;
    c.statistic = ScalarStatistics(report.references.front())[k].first;
    std::vector<double> reference;
    for (const auto & s : report.references)
    {
      const double value = ScalarStatistics(s)[k].second;
      if (std::isfinite(value))
      {
        reference.push_back(value);
      }
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (reference.empty())
    {
      c.referenceMin = c.referenceMedian = c.referenceMax = c.referenceMean = c.referenceStd = nan;
    }
    else
    {
      c.referenceMin = *std::min_element(reference.begin(), reference.end());
      c.referenceMax = *std::max_element(reference.begin(), reference.end());
      c.referenceMedian = Median(reference);
      double sum = 0;
      for (const double v : reference)
      {
        sum += v;
      }
      c.referenceMean = sum / reference.size();
      double squares = 0;
      for (const double v : reference)
      {
        squares += (v - c.referenceMean) * (v - c.referenceMean);
      }
      c.referenceStd = reference.size() > 1 ? std::sqrt(squares / (reference.size() - 1)) : 0;
    }
    const auto inRange = [&](double v) { return v >= c.referenceMin && v <= c.referenceMax; };
    std::vector<double> finite;
    for (const auto & s : report.synthetics)
    {
      const double value = ScalarStatistics(s)[k].second;
      c.synthetic.push_back(value);
      c.withinRange.push_back(inRange(value));
      const double offset = value - c.referenceMean;
      c.z.push_back(c.referenceStd > 0 ? offset / c.referenceStd
                                       : (offset == 0 ? 0.0 : std::copysign(INFINITY, offset)));
      if (std::isfinite(value))
      {
        finite.push_back(value);
      }
    }
    c.syntheticMedian = finite.empty() ? nan : Median(finite);
    c.syntheticMedianWithinRange = inRange(c.syntheticMedian);
    report.statistics.push_back(std::move(c));
  }
  return report;
}

nlohmann::json
ToJson(const RealismReport & report)
{
  nlohmann::json j;
  j["note"] = "synthetic and reference images show different patients: each statistic is compared with "
              "its distribution over the reference images, not pixel by pixel; z = (value - reference mean) / "
              "reference std";
  j["references"] = nlohmann::json::array();
  for (std::size_t i = 0; i < report.references.size(); ++i)
  {
    nlohmann::json r = ToJson(report.references[i]);
    r["name"] = report.referenceNames[i];
    j["references"].push_back(r);
  }
  j["synthetics"] = nlohmann::json::array();
  for (std::size_t i = 0; i < report.synthetics.size(); ++i)
  {
    nlohmann::json s = ToJson(report.synthetics[i]);
    s["name"] = report.syntheticNames[i];
    j["synthetics"].push_back(s);
  }
  j["statistics"] = nlohmann::json::array();
  for (const auto & c : report.statistics)
  {
    nlohmann::json s;
    s["statistic"] = c.statistic;
    s["reference"] = { { "min", Number(c.referenceMin) },
                       { "median", Number(c.referenceMedian) },
                       { "max", Number(c.referenceMax) },
                       { "mean", Number(c.referenceMean) },
                       { "std", Number(c.referenceStd) } };
    s["syntheticMedian"] = Number(c.syntheticMedian);
    s["syntheticMedianWithinRange"] = c.syntheticMedianWithinRange;
    s["synthetic"] = nlohmann::json::array();
    for (std::size_t i = 0; i < c.synthetic.size(); ++i)
    {
      s["synthetic"].push_back({ { "name", report.syntheticNames[i] },
                                 { "value", Number(c.synthetic[i]) },
                                 { "withinRange", bool(c.withinRange[i]) },
                                 { "z", Number(c.z[i]) } });
    }
    j["statistics"].push_back(s);
  }
  return j;
}

std::string
MarkdownTable(const RealismReport & report)
{
  std::ostringstream s;
  s << "| statistic | ours (median over " << report.synthetics.size() << " synthetic) | reference range [min, max] ("
    << report.references.size() << " real) | in range |\n";
  s << "|---|---|---|---|\n";
  for (const auto & c : report.statistics)
  {
    s << "| " << c.statistic << " | " << Short(c.syntheticMedian) << " | [" << Short(c.referenceMin) << ", "
      << Short(c.referenceMax) << "] | " << (c.syntheticMedianWithinRange ? "yes" : "no") << " |\n";
  }
  return s.str();
}

} // namespace vdrr
