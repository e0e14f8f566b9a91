#ifndef vdrrDatasetEstimate_h
#define vdrrDatasetEstimate_h

// What a dataset run will cost, before it starts (`vdrr-dataset --dry-run`): its items and images,
// what is left to render in the output folder, and time and disk space extrapolated from a sample.

#include "vdrrDataset.h"

#include <filesystem>

namespace vdrr
{

struct DatasetEstimate
{
  std::size_t trees = 0;
  std::size_t views = 0;
  std::size_t items = 0;         ///< trees × views
  std::size_t images = 0;        ///< items × noise draws
  std::size_t itemsLeft = 0;     ///< items not finished in the output folder
  unsigned sampleViews = 0;      ///< views of the sample (tree 0's first views)
  unsigned threads = 0;          ///< threads the sample ran on
  double sampleSeconds = 0;      ///< its wall time, the tree's set-up included
  double secondsPerItem = 0;     ///< sampleSeconds / sampleViews, on `threads` threads
  double coreSecondsPerItem = 0; ///< secondsPerItem · threads: what a core of this machine needs
  double bytesPerItem = 0;       ///< its files on disk, the tree's own files shared out over its views
  double indexBytes = 0;         ///< index.csv, views.json and manifest.json
};

/** Count what the dataset holds and what is left in `directory`, then render a sample (tree 0
 * through its first `sampleViews` views, at most the dataset's) into a temporary folder, which is
 * removed, and extrapolate. Nothing is written under `directory`. The estimate assumes trees cost
 * about the same: a dataset whose trees differ (files of very different sizes) varies more. */
DatasetEstimate EstimateDataset(const DatasetManifest & manifest,
                                const std::filesystem::path & directory,
                                unsigned sampleViews = 4);

} // namespace vdrr

#endif
