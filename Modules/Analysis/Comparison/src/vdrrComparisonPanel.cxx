#include "vdrrComparisonPanel.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

namespace vdrr
{

namespace
{
constexpr int LabelHeight = 24;

cv::Mat
ToTile(const cv::Mat & bgr, int height)
{
  cv::Mat tile;
  const int width = std::max(1, static_cast<int>(std::lround(double(bgr.cols) * height / bgr.rows)));
  cv::resize(bgr, tile, cv::Size(width, height), 0, 0, height < bgr.rows ? cv::INTER_AREA : cv::INTER_LINEAR);
  return tile;
}

/** The Frangi response scaled by a high percentile of itself, the vessel mask outlined in red. */
cv::Mat
VesselnessTile(const cv::Mat & gray, const StatisticsOptions & options)
{
  const VesselnessResult vesselness = ComputeVesselness(NormalizedGray(gray), options.vesselness);
  std::vector<float> values(vesselness.response.begin<float>(), vesselness.response.end<float>());
  const auto rank = static_cast<std::size_t>(0.995 * (values.size() - 1));
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  const double scale = values[rank] > 0 ? values[rank] : 1;
  cv::Mat display;
  vesselness.response.convertTo(display, CV_8U, 255.0 / scale);
  cv::cvtColor(display, display, cv::COLOR_GRAY2BGR);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(VesselMask(vesselness.response, options), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
  cv::drawContours(display, contours, -1, cv::Scalar(0, 0, 255), 1);
  return display;
}

/** White text on a strip, in a smaller font where it would not fit (down to a legible minimum). */
void
Label(cv::Mat & strip, const std::string & text)
{
  double scale = 0.45;
  int baseline = 0;
  while (scale > 0.3 && cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width > strip.cols - 8)
  {
    scale -= 0.025;
  }
  cv::putText(strip,
              text,
              cv::Point(4, strip.rows - 7),
              cv::FONT_HERSHEY_SIMPLEX,
              scale,
              cv::Scalar(255, 255, 255),
              1,
              cv::LINE_AA);
}
} // namespace

cv::Mat
MakeComparisonPanel(const std::vector<PanelColumn> & columns,
                    const std::string & caption,
                    const StatisticsOptions & options,
                    int tileHeight)
{
  if (columns.empty())
  {
    throw std::invalid_argument("panel: no images");
  }
  for (const auto & column : columns)
  {
    CheckGrayImage(column.image.image, column.image.name);
  }
  const int height = tileHeight > 0 ? tileHeight : columns.front().image.image.rows;
  const bool anyVesselness =
    std::any_of(columns.begin(), columns.end(), [](const PanelColumn & c) { return c.vesselness; });
  std::vector<cv::Mat> stacks;
  for (const auto & column : columns)
  {
    cv::Mat gray8;
    column.image.image.convertTo(gray8, CV_8U, column.image.image.depth() == CV_8U ? 1.0 : 255.0 / 65535.0);
    cv::Mat bgr;
    cv::cvtColor(gray8, bgr, cv::COLOR_GRAY2BGR);
    const cv::Mat image = ToTile(bgr, height);
    cv::Mat label = cv::Mat::zeros(LabelHeight, image.cols, CV_8UC3);
    Label(label, column.image.name);
    std::vector<cv::Mat> parts { label, image };
    if (anyVesselness)
    {
      cv::Mat lower = column.vesselness ? ToTile(VesselnessTile(column.image.image, options), height)
                                        : cv::Mat::zeros(height, image.cols, CV_8UC3);
      cv::Mat lowerLabel = cv::Mat::zeros(LabelHeight, image.cols, CV_8UC3);
      if (column.vesselness)
      {
        Label(lowerLabel, "Frangi vesselness, mask outline");
      }
      parts.push_back(lowerLabel);
      parts.push_back(lower);
    }
    cv::Mat stack;
    cv::vconcat(parts, stack);
    // A two-pixel gutter between columns.
    cv::copyMakeBorder(stack, stack, 0, 0, 0, 2, cv::BORDER_CONSTANT, cv::Scalar(64, 64, 64));
    stacks.push_back(stack);
  }
  cv::Mat panel;
  cv::hconcat(stacks, panel);
  if (!caption.empty())
  {
    cv::Mat strip = cv::Mat::zeros(LabelHeight, panel.cols, CV_8UC3);
    Label(strip, caption);
    cv::vconcat(panel, strip, panel);
  }
  return panel;
}

void
WriteImageFile(const std::string & file, const cv::Mat & image)
{
  bool written = false;
  try
  {
    written = cv::imwrite(file, image);
  }
  catch (const cv::Exception & e)
  {
    throw std::runtime_error(file + ": cannot write the image: " + e.err);
  }
  if (!written)
  {
    throw std::runtime_error(file + ": cannot write the image");
  }
}

} // namespace vdrr
