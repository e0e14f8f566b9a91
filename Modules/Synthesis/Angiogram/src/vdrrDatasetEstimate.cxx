#include "vdrrDatasetEstimate.h"

#include <algorithm>
#include <chrono>
#include <random>
#include <system_error>
#include <thread>

namespace vdrr
{

namespace
{

/** Bytes of the regular files under `directory`, recursively; those named `skip` are left out. */
double
BytesUnder(const std::filesystem::path & directory, const std::string & skip = "")
{
  double bytes = 0;
  std::error_code error;
  for (auto it = std::filesystem::recursive_directory_iterator(directory, error);
       !error && it != std::filesystem::recursive_directory_iterator();
       it.increment(error))
  {
    if (it->is_regular_file(error) && it->path().filename() != skip)
    {
      bytes += static_cast<double>(it->file_size(error));
    }
  }
  return bytes;
}

/** A folder of its own under the system's temporary directory, removed when it goes. */
struct ScratchFolder
{
  std::filesystem::path path;
  ScratchFolder()
  {
    std::random_device device;
    path = std::filesystem::temp_directory_path() / ("vdrr-dry-run-" + std::to_string(device()));
    std::filesystem::create_directories(path);
  }
  ~ScratchFolder()
  {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

} // namespace

DatasetEstimate
EstimateDataset(const DatasetManifest & manifest, const std::filesystem::path & directory, unsigned sampleViews)
{
  const ProjectionGeometry geometry = DatasetViews(manifest);
  DatasetEstimate e;
  e.trees = manifest.trees;
  e.views = geometry.NumberOfViews();
  e.items = e.trees * e.views;
  e.images = e.items * manifest.noiseDraws;
  e.itemsLeft = MissingDatasetItems(manifest, geometry, directory);
  e.sampleViews = std::clamp<unsigned>(sampleViews, 1u, static_cast<unsigned>(e.views));
  e.threads = manifest.imaging.imaging.workUnits ? manifest.imaging.imaging.workUnits
                                                 : std::max(1u, std::thread::hardware_concurrency());

  ScratchFolder scratch;
  DatasetBatch sample { 0, {} };
  for (unsigned v = 0; v < e.sampleViews; ++v)
  {
    sample.views.push_back(v);
  }
  DatasetRunOptions options;
  options.batches = BatchesInOrder({ sample });
  options.finish = false;
  const auto start = std::chrono::steady_clock::now();
  RunDataset(manifest, scratch.path, options);
  e.sampleSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  e.secondsPerItem = e.sampleSeconds / e.sampleViews;
  e.coreSecondsPerItem = e.secondsPerItem * e.threads;

  // The tree's own files (its scene and topology) are written once per tree, not per view.
  const double all = BytesUnder(scratch.path / DatasetTreeFolder(0));
  double views = 0;
  for (unsigned v = 0; v < e.sampleViews; ++v)
  {
    views += BytesUnder(scratch.path / DatasetItemFolder(0, v));
  }
  e.bytesPerItem = views / e.sampleViews + (all - views) / static_cast<double>(e.views);
  // index.csv: one line of about 250 characters per image; views.json about 1 kB per view.
  e.indexBytes = 250.0 * static_cast<double>(e.images) + 1000.0 * static_cast<double>(e.views) + 4000.0;
  return e;
}

} // namespace vdrr
