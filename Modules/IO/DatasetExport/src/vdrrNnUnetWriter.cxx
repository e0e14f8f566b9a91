// nnU-Net v2's raw 2-D layout (nnUNet_raw/DatasetNNN_Name): imagesTr/CASE_0000.png (channel 0, the
// X-ray image), labelsTr/CASE.png (0 background, 1 vessel: nnU-Net wants consecutive integers),
// dataset.json with the channel names, labels, numTraining, file ending and NaturalImage2DIO, the
// reader nnU-Net uses for PNG; cases.csv says which dataset image each case is.
#include "vdrrDatasetWriters.h"

#include "vdrrInputError.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <fstream>

namespace vdrr
{

namespace
{

void
WritePng(const std::filesystem::path & file, const cv::Mat & image)
{
  if (!cv::imwrite(file.string(), image))
  {
    throw InputError(file.string(), "", "cannot write the PNG");
  }
}

void
WriteText(const std::filesystem::path & file, const std::string & text)
{
  std::ofstream out(file, std::ios::binary);
  out << text;
  out.close();
  if (!out)
  {
    throw InputError(file.string(), "", "cannot write");
  }
}

} // namespace

DatasetExportSummary
WriteNnUnetDataset(const FinishedDataset & dataset,
                   const std::filesystem::path & output,
                   const std::string & datasetName)
{
  std::filesystem::create_directories(output / "imagesTr");
  std::filesystem::create_directories(output / "labelsTr");
  DatasetExportSummary summary;
  std::string cases = "case,image,tree,view,noise_draw,noise_seed\n";
  const auto & root = dataset.Directory();
  for (const DatasetImageEntry & e : dataset.Images())
  {
    char name[96];
    std::snprintf(name, sizeof(name), "%s_%06zu", datasetName.c_str(), summary.samples);
    // The image as it is (its PNG bytes), the mask as 0/1.
    const std::filesystem::path image = output / "imagesTr" / (std::string(name) + "_0000.png");
    std::filesystem::copy_file(root / e.image, image);
    WritePng(output / "labelsTr" / (std::string(name) + ".png"), ReadDatasetMask(root / e.folder / "mask.png"));
    cases += std::string(name) + "," + e.image + "," + std::to_string(e.tree) + "," + std::to_string(e.view) + "," +
             std::to_string(e.draw) + "," + std::to_string(e.noiseSeed) + "\n";
    summary.files += 2;
    ++summary.samples;
  }
  nlohmann::ordered_json d;
  d["channel_names"] = { { "0", "X-ray" } };
  d["labels"] = { { "background", 0 }, { "vessel", 1 } };
  d["numTraining"] = summary.samples;
  d["file_ending"] = ".png";
  d["overwrite_image_reader_writer"] = "NaturalImage2DIO";
  d["name"] = datasetName;
  d["description"] = "Synthetic angiograms made by vdrr-dataset from " + dataset.Manifest().file;
  WriteText(output / "dataset.json", d.dump(2) + "\n");
  WriteText(output / "cases.csv", cases);
  summary.files += 2;
  return summary;
}

} // namespace vdrr
