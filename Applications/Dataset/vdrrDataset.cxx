// vdrr-dataset: many synthetic angiograms with labels from one manifest (trees × views × noise
// draws), resumable, with an index of every image.
#include "vdrrDataset.h"
#include "vdrrApplication.h"
#include "vdrrProgressBar.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <iostream>

int
main(int argc, char ** argv)
{
  return vdrr::RunApplication(
    "vdrr-dataset",
    [&]()
    {
      std::string manifestFile;
      std::string output;
      unsigned threads = 0;
      CLI::App app {
        "Render a dataset of synthetic angiograms with labels from a manifest (JSON: trees, views, noise "
        "draws, imaging settings). Writes tree-TTT/view-VVV/image-NN.png with mask.png, labels.png, "
        "depth.mha, centrelines.json and iodine.mha beside them, and index.csv listing every image. A rerun "
        "keeps finished items and renders the rest."
      };
      app.add_option("manifest", manifestFile, "Dataset manifest (*.json)")->required()->check(CLI::ExistingFile);
      app.add_option("-o,--output", output, "Output directory")->required();
      app.add_option("--threads", threads, "Work units (0: all cores)")->capture_default_str();
      if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
      {
        return *status;
      }
      vdrr::DatasetManifest manifest = vdrr::ReadDatasetManifest(manifestFile);
      manifest.imaging.imaging.workUnits = threads;
      const auto start = std::chrono::steady_clock::now();
      std::size_t lastTree = 0;
      vdrr::DatasetSummary summary;
      {
        vdrr::ProgressBar bar("rendering");
        summary = vdrr::RunDataset(
          manifest,
          output,
          [&](std::size_t done, std::size_t items, std::size_t images)
          {
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (bar.IsActive())
            {
              char detail[96];
              std::snprintf(detail, sizeof(detail), "%zu/%zu views, %zu images, %.0f s", done, items, images, seconds);
              bar.Update(static_cast<double>(done) / static_cast<double>(std::max<std::size_t>(1, items)), detail);
            }
            else
            {
              // One line per tree in logs.
              const std::size_t views = items / std::max(1u, manifest.trees);
              const std::size_t tree = views ? done / views : 0;
              if (tree != lastTree && done % views == 0)
              {
                std::fprintf(
                  stderr, "vdrr-dataset: %zu/%u trees, %zu images, %.0f s\n", tree, manifest.trees, images, seconds);
                lastTree = tree;
              }
            }
          });
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cout << "vdrr-dataset: " << summary.images << " images (" << summary.rendered << " rendered, "
                << summary.skipped << " kept), " << std::fixed << std::setprecision(1) << seconds << " s -> " << output
                << "/index.csv\n";
      return 0;
    });
}
