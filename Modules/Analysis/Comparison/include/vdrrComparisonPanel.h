#ifndef vdrrComparisonPanel_h
#define vdrrComparisonPanel_h

#include "vdrrGrayImage.h"
#include "vdrrImageStatistics.h"

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace vdrr
{

/** One column of a panel: the image with its label above it; with `vesselness` the column also
 * shows the Frangi response with the vessel mask's outline drawn over it in red. */
struct PanelColumn
{
  NamedImage image;
  bool vesselness = true;
};

/** A side-by-side panel (8-bit BGR): columns of [label, image, vesselness + mask outline], each
 * image scaled to `tileHeight` rows (0: the first image's height), and `caption` below. */
cv::Mat MakeComparisonPanel(const std::vector<PanelColumn> & columns,
                            const std::string & caption,
                            const StatisticsOptions & options = {},
                            int tileHeight = 0);

/** cv::imwrite, throwing std::runtime_error naming the file when it fails. Callers write through
 * vdrr::WriteFileAtomically or StagedOutputs (the temporary keeps the extension imwrite needs). */
void WriteImageFile(const std::string & file, const cv::Mat & image);

} // namespace vdrr

#endif
