#include "vdrrDatasetExport.h"

#include "vdrrAtomicFile.h"
#include "vdrrDatasetWriters.h"
#include "vdrrInputError.h"

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace vdrr
{

DatasetExportFormat
ParseDatasetExportFormat(const std::string & name)
{
  for (const auto f : { DatasetExportFormat::WebDataset,
                        DatasetExportFormat::NnUnet,
                        DatasetExportFormat::Coco,
                        DatasetExportFormat::Hdf5 })
  {
    if (name == ToString(f))
    {
      return f;
    }
  }
  throw std::invalid_argument("expected webdataset, nnunet, coco or hdf5, got '" + name + "'");
}

const char *
ToString(DatasetExportFormat format)
{
  switch (format)
  {
    case DatasetExportFormat::WebDataset:
      return "webdataset";
    case DatasetExportFormat::NnUnet:
      return "nnunet";
    case DatasetExportFormat::Coco:
      return "coco";
    case DatasetExportFormat::Hdf5:
      return "hdf5";
  }
  return "";
}

cv::Mat
ReadDatasetPng(const std::filesystem::path & file)
{
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (image.empty() || image.channels() != 1 || (image.depth() != CV_8U && image.depth() != CV_16U))
  {
    throw InputError(file.string(), "", "expected a one-channel 8- or 16-bit PNG of the dataset");
  }
  return image;
}

cv::Mat
ReadDatasetMask(const std::filesystem::path & file)
{
  cv::Mat mask;
  cv::compare(ReadDatasetPng(file), 0, mask, cv::CMP_GT); // 0 or 255
  return mask / 255;
}

std::string
ReadDatasetFile(const std::filesystem::path & file)
{
  std::ifstream in(file, std::ios::binary);
  if (!in)
  {
    throw InputError(file.string(), "", "cannot read the dataset's file");
  }
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

DatasetExportSummary
ExportDataset(const FinishedDataset & dataset,
              const std::filesystem::path & output,
              const DatasetExportOptions & options)
{
  std::error_code error;
  if (std::filesystem::exists(output, error))
  {
    throw InputError(output.string(), "", "exists: an export writes a new folder or file; remove it or give another");
  }
  if (options.format != DatasetExportFormat::Hdf5 && !dataset.HasLabels())
  {
    throw InputError((dataset.Directory() / "manifest.json").string(),
                     "imaging.labels",
                     std::string("false: a ") + ToString(options.format) + " export needs the labels");
  }
  // nnU-Net finds a dataset by its folder's name, DatasetNNN_Name (three digits, then a name).
  std::string nnunetName;
  if (options.format == DatasetExportFormat::NnUnet)
  {
    const std::string folder = output.filename().string();
    const bool named = folder.size() > 11 && folder.rfind("Dataset", 0) == 0 &&
                       folder.find_first_not_of("0123456789", 7) == 10 && folder[10] == '_' &&
                       folder.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-",
                                                11) == std::string::npos;
    if (!named)
    {
      throw InputError(
        output.string(), "", "an nnU-Net dataset's folder is named DatasetNNN_Name (Dataset501_Vessels)");
    }
    nnunetName = folder.substr(11);
  }
  if (!output.parent_path().empty())
  {
    std::filesystem::create_directories(output.parent_path());
  }
  const std::filesystem::path staged = TemporarySibling(output);
  DatasetExportSummary summary;
  try
  {
    switch (options.format)
    {
      case DatasetExportFormat::WebDataset:
        summary = WriteWebDataset(dataset, staged, options);
        break;
      case DatasetExportFormat::NnUnet:
        summary = WriteNnUnetDataset(dataset, staged, nnunetName);
        break;
      case DatasetExportFormat::Coco:
        summary = WriteCocoDataset(dataset, staged);
        break;
      case DatasetExportFormat::Hdf5:
        summary = WriteHdf5Dataset(dataset, staged);
        break;
    }
    std::filesystem::rename(staged, output);
  }
  catch (...)
  {
    std::filesystem::remove_all(staged, error);
    throw;
  }
  return summary;
}

} // namespace vdrr
