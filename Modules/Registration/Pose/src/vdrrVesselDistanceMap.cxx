#include "vdrrVesselDistanceMap.h"

#include "vdrrGrayImage.h"
#include "vdrrVesselness.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace vdrr
{

namespace
{

/** The response above which `fraction` of the pixels lie (a histogram of the response in [0, 1)). */
float
ResponseQuantile(const cv::Mat & response, double fraction)
{
  constexpr int bins = 4096;
  std::vector<std::size_t> histogram(bins, 0);
  for (int r = 0; r < response.rows; ++r)
  {
    const float * row = response.ptr<float>(r);
    for (int c = 0; c < response.cols; ++c)
    {
      const int b = std::clamp(static_cast<int>(row[c] * bins), 0, bins - 1);
      ++histogram[b];
    }
  }
  const auto wanted = static_cast<std::size_t>(fraction * static_cast<double>(response.total()));
  std::size_t above = 0;
  for (int b = bins - 1; b > 0; --b)
  {
    above += histogram[b];
    if (above >= wanted)
    {
      return static_cast<float>(b) / bins;
    }
  }
  return 1.0f / bins;
}

/** The mask without its connected pieces of fewer than `minimumArea` pixels. */
cv::Mat
WithoutSmallPieces(const cv::Mat & mask, int minimumArea)
{
  cv::Mat labels;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<unsigned char> keep(n, 0);
  for (int i = 1; i < n; ++i)
  {
    keep[i] = stats.at<int>(i, cv::CC_STAT_AREA) >= minimumArea ? 255 : 0;
  }
  cv::Mat kept(mask.size(), CV_8U);
  for (int r = 0; r < mask.rows; ++r)
  {
    const int * label = labels.ptr<int>(r);
    unsigned char * out = kept.ptr<unsigned char>(r);
    for (int c = 0; c < mask.cols; ++c)
    {
      out[c] = keep[label[c]];
    }
  }
  return kept;
}

/** Steger's sub-pixel ridge at centreline pixel (c, r): the Newton step to the intensity's minimum
 * across the vessel, along the Hessian's eigenvector of largest |eigenvalue|. A step longer than a
 * pixel (no clear minimum near) leaves the pixel's centre. */
VesselDistanceMap::Ridge
RidgeAt(const cv::Mat & gray, int c, int r, const GaussianKernels & k)
{
  const int radius = k.g.rows / 2;
  double gx = 0, gy = 0, gxx = 0, gxy = 0, gyy = 0;
  for (int i = -radius; i <= radius; ++i)
  {
    const float * row = gray.ptr<float>(std::clamp(r + i, 0, gray.rows - 1));
    // The row's correlations with g, g′ and g″ along x, then weighted along y.
    double s0 = 0, s1 = 0, s2 = 0;
    for (int j = -radius; j <= radius; ++j)
    {
      const double value = row[std::clamp(c + j, 0, gray.cols - 1)];
      s0 += k.g.at<double>(j + radius) * value;
      s1 += k.g1.at<double>(j + radius) * value;
      s2 += k.g2.at<double>(j + radius) * value;
    }
    const double wy0 = k.g.at<double>(i + radius);
    const double wy1 = k.g1.at<double>(i + radius);
    const double wy2 = k.g2.at<double>(i + radius);
    gx += wy0 * s1;
    gy += wy1 * s0;
    gxx += wy0 * s2;
    gxy += wy1 * s1;
    gyy += wy2 * s0;
  }
  // The eigenvector of [gxx gxy; gxy gyy] of the largest |eigenvalue|.
  const double half = 0.5 * (gxx + gyy);
  const double root = std::sqrt(0.25 * (gxx - gyy) * (gxx - gyy) + gxy * gxy);
  const double lambda = std::abs(half + root) >= std::abs(half - root) ? half + root : half - root;
  double nx = gxy;
  double ny = lambda - gxx;
  if (std::hypot(nx, ny) < 1e-12)
  {
    nx = lambda - gyy;
    ny = gxy;
  }
  const double norm = std::hypot(nx, ny);
  VesselDistanceMap::Ridge ridge { static_cast<double>(c), static_cast<double>(r), 1.0, 0.0 };
  if (!(norm > 1e-12) || !(std::abs(lambda) > 1e-12))
  {
    return ridge;
  }
  nx /= norm;
  ny /= norm;
  ridge.nx = nx;
  ridge.ny = ny;
  const double t = -(gx * nx + gy * ny) / lambda;
  if (std::abs(t) <= 1.0)
  {
    ridge.x += t * nx;
    ridge.y += t * ny;
  }
  return ridge;
}

} // namespace

VesselDistanceMap::VesselDistanceMap(const cv::Mat & frame, unsigned factor, const VesselDistanceMapOptions & options)
  : m_Factor(factor)
{
  if (frame.empty())
  {
    throw std::invalid_argument("the frame is empty");
  }
  if (factor == 0 || frame.cols / static_cast<int>(factor) < 16 || frame.rows / static_cast<int>(factor) < 16)
  {
    throw std::invalid_argument("a pyramid factor of " + std::to_string(factor) +
                                " leaves fewer than 16 pixels a side of a " + std::to_string(frame.cols) + "x" +
                                std::to_string(frame.rows) + " frame");
  }
  cv::Mat gray = NormalizedGray(frame);
  if (factor > 1)
  {
    cv::Mat level;
    cv::resize(gray,
               level,
               cv::Size(frame.cols / static_cast<int>(factor), frame.rows / static_cast<int>(factor)),
               0,
               0,
               cv::INTER_AREA);
    gray = level;
  }
  VesselnessOptions vesselness;
  vesselness.scales.clear();
  for (const double scale : options.scales)
  {
    const double atLevel = std::max(1.0, scale / factor);
    if (vesselness.scales.empty() || atLevel > vesselness.scales.back())
    {
      vesselness.scales.push_back(atLevel);
    }
  }
  vesselness.c = options.structureWeight;
  const VesselnessResult vesselnessResult = ComputeVesselness(gray, vesselness);
  cv::Mat response = vesselnessResult.response;
  const int disc = std::max(3, static_cast<int>(std::lround(options.topHatPixels / factor)) | 1);
  cv::Mat topHat;
  cv::morphologyEx(
    gray, topHat, cv::MORPH_BLACKHAT, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(disc, disc)));
  // The top-hat as a weight in [0, 1], saturating at the frame's strongest few percent so that
  // the darkest object (the contrast-filled catheter) does not fade every vessel.
  cv::Mat topHatUnit;
  cv::normalize(topHat, topHatUnit, 0, 1, cv::NORM_MINMAX);
  const double strong = ResponseQuantile(topHatUnit, options.vesselFraction);
  if (strong > 0)
  {
    cv::min(topHatUnit / strong, 1.0, topHatUnit);
    response = response.mul(topHatUnit);
  }
  const int border = static_cast<int>(std::lround(options.borderFraction * std::min(response.cols, response.rows)));
  // The covered field in full-resolution indices: level pixels border … size − 1 − border.
  m_Covered = { (border + 0.5) * factor - 0.5,
                (border + 0.5) * factor - 0.5,
                (response.cols - border - 0.5) * factor - 0.5,
                (response.rows - border - 0.5) * factor - 0.5 };
  if (border > 0)
  {
    const cv::Rect inner(
      border, border, std::max(0, response.cols - 2 * border), std::max(0, response.rows - 2 * border));
    cv::Mat kept = cv::Mat::zeros(response.size(), CV_32F);
    response(inner).copyTo(kept(inner));
    response = kept;
  }
  const float threshold = ResponseQuantile(response, options.vesselFraction);
  cv::Mat mask = response >= threshold;
  cv::Mat nonzero = response > 0;
  cv::bitwise_and(mask, nonzero, mask);
  const int minimumArea =
    std::max(4, static_cast<int>(std::lround(options.minimumPieceFraction * static_cast<double>(mask.total()))));
  mask = WithoutSmallPieces(mask, minimumArea);
  cv::ximgproc::thinning(mask, m_Centrelines, cv::ximgproc::THINNING_ZHANGSUEN);
  m_Empty = cv::countNonZero(m_Centrelines) == 0;
  cv::Mat background = m_Centrelines == 0;
  if (m_Empty)
  {
    // Nothing to be near: a flat map, so the metric sees no pull from this frame.
    m_Distance = cv::Mat(m_Centrelines.size(), CV_32F, cv::Scalar(static_cast<float>(gray.cols + gray.rows)));
    return;
  }
  if (!(options.subPixel && factor == 1))
  {
    cv::distanceTransform(background, m_Distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  }
  else
  {
    // The sub-pixel ridge measures from the nearest centreline pixel's ridge point, so what it
    // needs is which pixel is nearest (the labels); the distances are a by-product, unused.
    cv::distanceTransform(background, m_Distance, m_Labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
    const int labels = cv::countNonZero(m_Centrelines);
    m_Ridge.assign(static_cast<std::size_t>(labels), Ridge {});
    std::map<double, GaussianKernels> kernels;
    for (int r = 0; r < m_Centrelines.rows; ++r)
    {
      const unsigned char * on = m_Centrelines.ptr<unsigned char>(r);
      for (int c = 0; c < m_Centrelines.cols; ++c)
      {
        if (on[c] == 0)
        {
          continue;
        }
        const int label = m_Labels.at<int>(r, c);
        if (label < 1 || label > labels)
        {
          continue;
        }
        const float best = vesselnessResult.bestScale.at<float>(r, c);
        const double sigma = best > 0 ? best : vesselness.scales.front();
        auto found = kernels.find(sigma);
        if (found == kernels.end())
        {
          found = kernels.emplace(sigma, MakeGaussianKernels(sigma)).first;
        }
        m_Ridge[static_cast<std::size_t>(label - 1)] = RidgeAt(gray, c, r, found->second);
      }
    }
  }
}

double
VesselDistanceMap::Sample(double u, double v, double * du, double * dv) const
{
  const double f = m_Factor;
  // Level coordinates: level pixel k covers full-resolution pixels [k·f − 0.5, (k + 1)·f − 0.5).
  double x = (u + 0.5) / f - 0.5;
  double y = (v + 0.5) / f - 0.5;
  const double xMax = m_Distance.cols - 1;
  const double yMax = m_Distance.rows - 1;
  // Outside the map: the edge's value plus the way back to it.
  const double outX = x < 0 ? x : (x > xMax ? x - xMax : 0.0);
  const double outY = y < 0 ? y : (y > yMax ? y - yMax : 0.0);
  x -= outX;
  y -= outY;
  const double outside = std::hypot(outX, outY);
  double inside = 0;
  double gx = 0;
  double gy = 0;
  if (!m_Ridge.empty())
  {
    const int xi = std::clamp(static_cast<int>(std::lround(x)), 0, m_Labels.cols - 1);
    const int yi = std::clamp(static_cast<int>(std::lround(y)), 0, m_Labels.rows - 1);
    const Ridge & ridge = m_Ridge[static_cast<std::size_t>(m_Labels.at<int>(yi, xi) - 1)];
    const double ex = x - ridge.x;
    const double ey = y - ridge.y;
    const double across = ex * ridge.nx + ey * ridge.ny;
    const double along = -ex * ridge.ny + ey * ridge.nx;
    const double beyond = std::max(0.0, std::abs(along) - 1.0);
    inside = std::hypot(across, beyond);
    if (inside > 1e-12)
    {
      const double s = along < 0 ? -1.0 : 1.0;
      gx = (across * ridge.nx - beyond * s * ridge.ny) / inside;
      gy = (across * ridge.ny + beyond * s * ridge.nx) / inside;
    }
  }
  else
  {
    const int x0 = std::min(static_cast<int>(std::floor(x)), m_Distance.cols - 2);
    const int y0 = std::min(static_cast<int>(std::floor(y)), m_Distance.rows - 2);
    const double fx = x - x0;
    const double fy = y - y0;
    const float * r0 = m_Distance.ptr<float>(y0);
    const float * r1 = m_Distance.ptr<float>(y0 + 1);
    const double d00 = r0[x0];
    const double d10 = r0[x0 + 1];
    const double d01 = r1[x0];
    const double d11 = r1[x0 + 1];
    inside = (1 - fy) * ((1 - fx) * d00 + fx * d10) + fy * ((1 - fx) * d01 + fx * d11);
    gx = (1 - fy) * (d10 - d00) + fy * (d11 - d01);
    gy = (1 - fx) * (d01 - d00) + fx * (d11 - d10);
  }
  // Level pixels to full-resolution pixels: distances scale by f, derivatives do not.
  if (du != nullptr && dv != nullptr)
  {
    if (outside > 0)
    {
      gx = outX != 0 ? outX / outside : gx;
      gy = outY != 0 ? outY / outside : gy;
    }
    *du = gx;
    *dv = gy;
  }
  return f * (inside + outside);
}

} // namespace vdrr
