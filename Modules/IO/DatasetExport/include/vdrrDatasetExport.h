#ifndef vdrrDatasetExport_h
#define vdrrDatasetExport_h

// A finished dataset in the layouts training code loads (vdrr-export): WebDataset tar shards,
// nnU-Net v2's 2-D raw dataset, COCO instances with one category per vessel, and HDF5 arrays.
// Each reads the dataset folder vdrr-dataset wrote (the one layout that every split of a run
// writes byte for byte) and writes its output whole or not at all.

#include "vdrrFinishedDataset.h"

#include <filesystem>
#include <string>

namespace vdrr
{

enum class DatasetExportFormat
{
  WebDataset, ///< OUT/shard-NNNNNN.tar: per sample KEY.png, KEY.mask.png, KEY.labels.png, KEY.json
  NnUnet,     ///< OUT = DatasetNNN_Name: imagesTr/Name_NNNNNN_0000.png, labelsTr/Name_NNNNNN.png (0/1), dataset.json
  Coco,       ///< OUT/annotations.json (images, categories, annotations with polygons and boxes), OUT/images/
  Hdf5        ///< OUT (a file): images, masks, labels, matrices and the index columns as datasets
};

/** "webdataset", "nnunet", "coco" or "hdf5"; throws std::invalid_argument naming the choices. */
DatasetExportFormat ParseDatasetExportFormat(const std::string & name);
const char * ToString(DatasetExportFormat format);

struct DatasetExportOptions
{
  DatasetExportFormat format = DatasetExportFormat::WebDataset;
  unsigned samplesPerShard = 1000; ///< WebDataset: samples per tar file
};

/** What an export wrote. */
struct DatasetExportSummary
{
  std::size_t samples = 0;
  std::size_t files = 0;
  std::size_t annotations = 0; ///< COCO
  double bytes = 0;
};

/** Export `dataset` to `output` (a folder, or a file for HDF5), which must not exist yet: it is
 * written under a temporary sibling name and renamed into place at the end, so a failed export
 * leaves nothing. Throws vdrr::InputError naming the file and field of any bad input. */
DatasetExportSummary ExportDataset(const FinishedDataset & dataset,
                                   const std::filesystem::path & output,
                                   const DatasetExportOptions & options);

} // namespace vdrr

#endif
