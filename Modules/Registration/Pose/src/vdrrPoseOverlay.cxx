#include "vdrrPoseOverlay.h"

#include "vdrrCentrelineProjection.h"

#include <opencv2/imgproc.hpp>

namespace vdrr
{

namespace
{

void
DrawCentrelines(cv::Mat & canvas, const ProjectionView & view, const CompiledScene & tree, const cv::Scalar & colour)
{
  // Sub-pixel polylines: cv::polylines takes fixed-point coordinates with `shift` fractional bits.
  constexpr int shift = 4;
  constexpr double unit = 1 << shift;
  for (const ProjectedCentreline & line : ProjectCentrelines(tree, view, 1.0))
  {
    std::vector<cv::Point> polyline;
    for (std::size_t k = 0; k < line.pixels.size(); ++k)
    {
      if (!(line.depthMm[k] > 0))
      {
        continue;
      }
      polyline.emplace_back(static_cast<int>(std::lround(line.pixels[k].x() * unit)),
                            static_cast<int>(std::lround(line.pixels[k].y() * unit)));
    }
    if (polyline.size() >= 2)
    {
      cv::polylines(canvas, polyline, false, colour, 1, cv::LINE_AA, shift);
    }
  }
}

} // namespace

cv::Mat
DrawPoseOverlay(const cv::Mat & frame,
                const ProjectionView & view,
                const CompiledScene * before,
                const CompiledScene & after)
{
  cv::Mat gray;
  if (frame.depth() == CV_16U)
  {
    frame.convertTo(gray, CV_8U, 1.0 / 257.0);
  }
  else
  {
    gray = frame;
  }
  cv::Mat canvas;
  cv::cvtColor(gray, canvas, cv::COLOR_GRAY2BGR);
  if (before != nullptr)
  {
    DrawCentrelines(canvas, view, *before, cv::Scalar(40, 40, 255));
  }
  DrawCentrelines(canvas, view, after, cv::Scalar(60, 230, 60));
  return canvas;
}

} // namespace vdrr
