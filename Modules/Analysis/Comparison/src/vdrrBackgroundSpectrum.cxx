#include "vdrrBackgroundSpectrum.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include <cmath>
#include <vector>

namespace vdrr
{

BackgroundSpectrum
MeasureBackgroundSpectrum(const cv::Mat & image, const cv::Mat & vessels)
{
  BackgroundSpectrum s;
  cv::Mat fill;
  cv::dilate(vessels, fill, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(5, 5)));
  // Inpainted in 16 bits (OpenCV's Telea inpainting of CV_32F images leaves the hole wrong).
  cv::Mat quantised;
  image.convertTo(quantised, CV_16U, 65535.0);
  cv::Mat filled;
  cv::inpaint(quantised, fill, filled, 3, cv::INPAINT_TELEA);
  cv::Mat background;
  filled.convertTo(background, CV_32F, 1.0 / 65535.0);

  cv::Mat blocks;
  cv::resize(background, blocks, cv::Size(16, 16), 0, 0, cv::INTER_AREA);
  cv::Scalar mean;
  cv::Scalar std;
  cv::meanStdDev(blocks, mean, std);
  s.largeScaleVariation = mean[0] > 0 ? std[0] / mean[0] : 0;

  // Central square, mean removed, Hann window; radial average of |DFT|² by integer frequency.
  const int n = std::min(background.cols, background.rows);
  cv::Mat square = background(cv::Rect((background.cols - n) / 2, (background.rows - n) / 2, n, n)).clone();
  square -= cv::mean(square)[0];
  cv::Mat window;
  cv::createHanningWindow(window, square.size(), CV_32F);
  square = square.mul(window);
  cv::Mat spectrum;
  cv::dft(square, spectrum, cv::DFT_COMPLEX_OUTPUT);
  std::vector<double> power(n / 2 + 1, 0);
  std::vector<int> count(n / 2 + 1, 0);
  for (int v = 0; v < n; ++v)
  {
    for (int u = 0; u < n; ++u)
    {
      const int fu = u <= n / 2 ? u : u - n;
      const int fv = v <= n / 2 ? v : v - n;
      const int f = static_cast<int>(std::lround(std::hypot(fu, fv)));
      if (f <= n / 2)
      {
        const cv::Vec2f c = spectrum.at<cv::Vec2f>(v, u);
        power[f] += double(c[0]) * c[0] + double(c[1]) * c[1];
        ++count[f];
      }
    }
  }
  // Least-squares line through (log f, log P) for f in [4, 64] cycles per width (within Nyquist).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (int f = 4; f <= std::min(64, n / 2); ++f)
  {
    if (count[f] == 0 || !(power[f] > 0))
    {
      continue;
    }
    const double x = std::log(double(f));
    const double y = std::log(power[f] / count[f]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++m;
  }
  if (m >= 2)
  {
    s.slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
  }
  return s;
}

} // namespace vdrr
