#include "vdrrVesselness.h"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace vdrr
{

GaussianKernels
MakeGaussianKernels(double sigma)
{
  const int radius = static_cast<int>(std::ceil(4 * sigma));
  const int size = 2 * radius + 1;
  GaussianKernels k { cv::Mat(size, 1, CV_64F), cv::Mat(size, 1, CV_64F), cv::Mat(size, 1, CV_64F) };
  double sum = 0;
  for (int i = 0; i < size; ++i)
  {
    const double t = i - radius;
    k.g.at<double>(i) = std::exp(-t * t / (2 * sigma * sigma));
    sum += k.g.at<double>(i);
  }
  k.g /= sum;
  double sum2 = 0;
  for (int i = 0; i < size; ++i)
  {
    const double t = i - radius;
    const double g = k.g.at<double>(i);
    k.g1.at<double>(i) = t / (sigma * sigma) * g;
    k.g2.at<double>(i) = (t * t / std::pow(sigma, 4) - 1 / (sigma * sigma)) * g;
    sum2 += k.g2.at<double>(i);
  }
  k.g2 -= sum2 * k.g; // Σg = 1, so this makes Σg'' = 0 and keeps the kernel even
  return k;
}

VesselnessResult
ComputeVesselness(const cv::Mat & image, const VesselnessOptions & options)
{
  if (image.empty() || image.channels() != 1)
  {
    throw std::invalid_argument("vesselness: expected a one-channel image");
  }
  if (options.scales.empty())
  {
    throw std::invalid_argument("vesselness: no scales");
  }
  for (const double sigma : options.scales)
  {
    if (!(sigma > 0) || !std::isfinite(sigma))
    {
      throw std::invalid_argument("vesselness: scales: expected positive numbers, got " + std::to_string(sigma));
    }
  }
  if (!(options.beta > 0) || !(options.c >= 0))
  {
    throw std::invalid_argument("vesselness: expected beta > 0 and c >= 0");
  }
  cv::Mat input;
  image.convertTo(input, CV_32F);
  double lowest = 0;
  double highest = 0;
  cv::minMaxLoc(input, &lowest, &highest);

  // Eigenvalues of the scale-normalised Hessian at every scale first: c defaults to half the
  // largest Hessian norm over all scales (Frangi 1998), and one c for all scales keeps σ² doing the
  // scale selection.
  struct Scale
  {
    cv::Mat lambda1; // |λ1| ≤ |λ2|
    cv::Mat lambda2;
  };
  std::vector<Scale> scales;
  double largestNorm = 0;
  for (const double sigma : options.scales)
  {
    const GaussianKernels k = MakeGaussianKernels(sigma);
    cv::Mat hxx;
    cv::Mat hyy;
    cv::Mat hxy;
    cv::sepFilter2D(input, hxx, CV_32F, k.g2, k.g, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    cv::sepFilter2D(input, hyy, CV_32F, k.g, k.g2, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    cv::sepFilter2D(input, hxy, CV_32F, k.g1, k.g1, cv::Point(-1, -1), 0, cv::BORDER_REFLECT);
    const float s2 = static_cast<float>(sigma * sigma);
    Scale scale { cv::Mat(input.size(), CV_32F), cv::Mat(input.size(), CV_32F) };
    for (int y = 0; y < input.rows; ++y)
    {
      const float * xx = hxx.ptr<float>(y);
      const float * yy = hyy.ptr<float>(y);
      const float * xy = hxy.ptr<float>(y);
      float * l1 = scale.lambda1.ptr<float>(y);
      float * l2 = scale.lambda2.ptr<float>(y);
      for (int x = 0; x < input.cols; ++x)
      {
        const double a = s2 * xx[x];
        const double b = s2 * xy[x];
        const double d = s2 * yy[x];
        const double half = 0.5 * (a + d);
        const double root = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
        double e1 = half - root;
        double e2 = half + root;
        if (std::abs(e1) > std::abs(e2))
        {
          std::swap(e1, e2);
        }
        l1[x] = static_cast<float>(e1);
        l2[x] = static_cast<float>(e2);
        largestNorm = std::max(largestNorm, std::sqrt(e1 * e1 + e2 * e2));
      }
    }
    scales.push_back(std::move(scale));
  }

  VesselnessResult result;
  result.c = options.c > 0 ? options.c : 0.5 * largestNorm;
  result.response = cv::Mat::zeros(input.size(), CV_32F);
  result.bestScale = cv::Mat::zeros(input.size(), CV_32F);
  // A constant image has only rounding in its Hessian, and c = half of that would blow it up.
  if (!(highest > lowest) || largestNorm < 1e-6 * (highest - lowest))
  {
    return result;
  }
  const double twoBeta2 = 2 * options.beta * options.beta;
  const double twoC2 = 2 * result.c * result.c;
  for (std::size_t s = 0; s < scales.size(); ++s)
  {
    for (int y = 0; y < input.rows; ++y)
    {
      const float * l1 = scales[s].lambda1.ptr<float>(y);
      const float * l2 = scales[s].lambda2.ptr<float>(y);
      float * v = result.response.ptr<float>(y);
      float * best = result.bestScale.ptr<float>(y);
      for (int x = 0; x < input.cols; ++x)
      {
        // A dark tube is a valley: the second derivative across it is positive.
        const bool tube = options.darkVessels ? l2[x] > 0 : l2[x] < 0;
        if (!tube)
        {
          continue;
        }
        const double rb = l1[x] / l2[x];
        const double s2 = double(l1[x]) * l1[x] + double(l2[x]) * l2[x];
        const double vesselness = std::exp(-rb * rb / twoBeta2) * (1 - std::exp(-s2 / twoC2));
        if (vesselness > v[x])
        {
          v[x] = static_cast<float>(vesselness);
          best[x] = static_cast<float>(options.scales[s]);
        }
      }
    }
  }
  return result;
}

} // namespace vdrr
