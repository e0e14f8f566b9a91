#ifndef vdrrDatasetWriters_h
#define vdrrDatasetWriters_h

// The four exporters behind ExportDataset, each writing into a fresh `output` (a folder, or the
// HDF5 file) that ExportDataset renames into place when it returns.

#include "vdrrDatasetExport.h"

#include <opencv2/core.hpp>

namespace vdrr
{

DatasetExportSummary WriteWebDataset(const FinishedDataset & dataset,
                                     const std::filesystem::path & output,
                                     const DatasetExportOptions & options);
/** `name`: the dataset's name, from its folder's DatasetNNN_Name. */
DatasetExportSummary WriteNnUnetDataset(const FinishedDataset & dataset,
                                        const std::filesystem::path & output,
                                        const std::string & name);
DatasetExportSummary WriteCocoDataset(const FinishedDataset & dataset, const std::filesystem::path & output);
DatasetExportSummary WriteHdf5Dataset(const FinishedDataset & dataset, const std::filesystem::path & output);

/** A dataset PNG as it is (8 or 16 bits, one channel); throws vdrr::InputError naming the file. */
cv::Mat ReadDatasetPng(const std::filesystem::path & file);

/** A dataset's mask.png as 0/1 (8 bits): what nnU-Net's labels and HDF5's masks hold. */
cv::Mat ReadDatasetMask(const std::filesystem::path & file);

/** The bytes of a file; throws vdrr::InputError naming it. */
std::string ReadDatasetFile(const std::filesystem::path & file);

} // namespace vdrr

#endif
