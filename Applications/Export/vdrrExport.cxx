// vdrr-export: a finished vdrr-dataset folder in the layouts training code loads: WebDataset tar
// shards, nnU-Net v2's raw 2-D dataset, COCO instances (a category per vessel) or HDF5 arrays.
#include "vdrrApplication.h"
#include "vdrrDatasetExport.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <iomanip>
#include <iostream>

int
main(int argc, char ** argv)
{
  return vdrr::RunApplication(
    "vdrr-export",
    [&]()
    {
      std::string dataset;
      std::string output;
      std::string format;
      vdrr::DatasetExportOptions options;
      CLI::App app { "Export a finished dataset (vdrr-dataset's folder) as WebDataset tar shards, an nnU-Net v2 "
                     "raw dataset, COCO instances with a category per vessel, or one HDF5 file. The output "
                     "is new and appears whole or not at all." };
      app.add_option("dataset", dataset, "Dataset folder (vdrr-dataset -o DIR, with its index.csv)")->required();
      app.add_option("--format", format, "webdataset, nnunet, coco or hdf5")->required();
      app
        .add_option(
          "-o,--output", output, "Output: a folder (webdataset, coco; nnunet: named DatasetNNN_Name), a file for hdf5")
        ->required();
      app.add_option("--samples-per-shard", options.samplesPerShard, "WebDataset: samples per tar file")
        ->capture_default_str();
      if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
      {
        return *status;
      }
      try
      {
        options.format = vdrr::ParseDatasetExportFormat(format);
      }
      catch (const std::invalid_argument & e)
      {
        throw std::invalid_argument(std::string("--format: ") + e.what());
      }
      if (options.samplesPerShard < 1 || options.samplesPerShard > 10000000)
      {
        throw std::invalid_argument("--samples-per-shard: expected a number of samples in [1, 1e7], got " +
                                    std::to_string(options.samplesPerShard));
      }
      const auto start = std::chrono::steady_clock::now();
      const vdrr::FinishedDataset finished(dataset);
      const vdrr::DatasetExportSummary s = vdrr::ExportDataset(finished, output, options);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cout << "vdrr-export: " << s.samples << " samples as " << format << " (" << s.files << " files";
      if (options.format == vdrr::DatasetExportFormat::Coco)
      {
        std::cout << ", " << s.annotations << " annotations in " << finished.Categories().size() << " categories";
      }
      std::cout << "), " << std::fixed << std::setprecision(1) << seconds << " s -> " << output << "\n";
      return 0;
    });
}
