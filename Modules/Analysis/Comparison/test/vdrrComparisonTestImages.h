#ifndef vdrrComparisonTestImages_h
#define vdrrComparisonTestImages_h

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace vdrr::test
{

/** A dark line segment of a given width in pixels, from (x0, y0) to (x1, y1). */
struct DrawnLine
{
  double x0;
  double y0;
  double x1;
  double y1;
  double width;
};

/** A smooth bright background (a shallow dome, `background` at the centre, 15% less at the corners),
 * dark lines that take away `contrast` of it (coverage anti-aliased over one pixel), then Gaussian
 * noise of `noiseSigma` gray levels from cv::RNG(seed), rounded to 8 bits. */
inline cv::Mat
DrawAngiogramLike(int size,
                  const std::vector<DrawnLine> & lines,
                  double background,
                  double contrast,
                  double noiseSigma,
                  std::uint64_t seed,
                  bool dome = true)
{
  cv::Mat image(size, size, CV_64F);
  const double c = 0.5 * (size - 1);
  for (int y = 0; y < size; ++y)
  {
    for (int x = 0; x < size; ++x)
    {
      const double r2 = ((x - c) * (x - c) + (y - c) * (y - c)) / (2 * c * c);
      const double base = background * (dome ? 1 - 0.15 * r2 : 1.0);
      double coverage = 0;
      for (const auto & line : lines)
      {
        const double dx = line.x1 - line.x0;
        const double dy = line.y1 - line.y0;
        const double t = std::clamp(((x - line.x0) * dx + (y - line.y0) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
        const double d = std::hypot(x - (line.x0 + t * dx), y - (line.y0 + t * dy));
        coverage = std::max(coverage, std::clamp(0.5 * line.width - d + 0.5, 0.0, 1.0));
      }
      image.at<double>(y, x) = base * (1 - contrast * coverage);
    }
  }
  if (noiseSigma > 0)
  {
    cv::Mat noise(size, size, CV_64F);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0, noiseSigma);
    image += noise;
  }
  cv::Mat gray;
  image.convertTo(gray, CV_8U); // rounds and saturates
  return gray;
}

/** A small vessel-tree-like pattern: a long oblique line with two branches of decreasing width. */
inline std::vector<DrawnLine>
TreeLines(int size, double width)
{
  const double s = size;
  return { { 0.15 * s, 0.2 * s, 0.85 * s, 0.75 * s, width },
           { 0.45 * s, 0.44 * s, 0.3 * s, 0.85 * s, 0.8 * width },
           { 0.6 * s, 0.56 * s, 0.85 * s, 0.3 * s, 0.7 * width } };
}

} // namespace vdrr::test

#endif
