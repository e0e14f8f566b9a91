// vdrr-compare: how close an image is to another (SSIM, PSNR, NCC, histogram distances, noise,
// vessel contrast, vesselness), or how a set of synthetic angiograms compares with real ones,
// statistic by statistic (a realism report) and, with --score, by a leave-one-out classifier and
// improved precision and recall (a realism score), with a side-by-side panel.
#include "vdrrApplication.h"
#include "vdrrAtomicFile.h"
#include "vdrrComparisonPanel.h"
#include "vdrrGrayImage.h"
#include "vdrrJsonWriter.h"
#include "vdrrRealismReport.h"
#include "vdrrRealismScore.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>

namespace
{

struct Options
{
  std::vector<std::string> images;
  std::vector<std::string> referenceDirs;
  bool score = false;
  int k = 3;
  std::string report;
  std::string markdown;
  std::string panel;
  std::vector<double> scales { 1, 2, 3, 4 };
  int panelReferences = 3;
};

std::string
FileName(const std::string & path)
{
  return std::filesystem::path(path).filename().string();
}

/** Make the folders the output files go in, once everything has been read and computed, so that a
 * failed run leaves nothing behind. */
void
MakeOutputFolders(const Options & options)
{
  for (const std::string * file : { &options.report, &options.markdown, &options.panel })
  {
    const std::filesystem::path parent = std::filesystem::path(*file).parent_path();
    if (!file->empty() && !parent.empty())
    {
      std::filesystem::create_directories(parent);
    }
  }
}

std::string
PsnrText(double psnr)
{
  if (std::isinf(psnr))
  {
    return "inf (identical)";
  }
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << psnr << " dB";
  return s.str();
}

int
ComparePair(const Options & options, const vdrr::StatisticsOptions & statistics)
{
  if (options.images.size() != 2)
  {
    throw std::invalid_argument("expected two images A B (or --reference-dir DIR SYNTHETIC...), got " +
                                std::to_string(options.images.size()));
  }
  if (!options.markdown.empty())
  {
    throw std::invalid_argument("--markdown: the table is written only with --reference-dir");
  }
  if (options.score)
  {
    throw std::invalid_argument("--score: a realism score needs --reference-dir and a set of synthetic images");
  }
  const vdrr::NamedImage a { FileName(options.images[0]), vdrr::ReadGrayImage(options.images[0]) };
  const vdrr::NamedImage b { FileName(options.images[1]), vdrr::ReadGrayImage(options.images[1]) };
  const vdrr::PairComparison comparison = vdrr::ComparePair(a, b, statistics);
  std::ostringstream summary;
  summary << std::setprecision(4) << "SSIM " << comparison.ssim << ", PSNR " << PsnrText(comparison.psnr) << ", NCC "
          << comparison.ncc << ", Bhattacharyya " << comparison.bhattacharyya << ", EMD " << comparison.earthMovers
          << (comparison.resized ? " (B resized to A, INTER_AREA)" : "");

  MakeOutputFolders(options);
  vdrr::StagedOutputs outputs;
  if (!options.report.empty())
  {
    outputs.StageText(options.report, vdrr::JsonText(nlohmann::ordered_json(vdrr::ToJson(comparison))));
  }
  if (!options.panel.empty())
  {
    const cv::Mat panel = vdrr::MakeComparisonPanel({ { a, true }, { b, true } }, summary.str(), statistics);
    outputs.Stage(options.panel, [&](const std::string & path) { vdrr::WriteImageFile(path, panel); });
  }
  outputs.Commit();
  std::cout << "vdrr-compare: " << a.name << " vs " << b.name << ": " << summary.str() << '\n';
  return 0;
}

int
CompareWithReferences(const Options & options, const vdrr::StatisticsOptions & statistics)
{
  if (options.images.empty())
  {
    throw std::invalid_argument("--reference-dir: expected one or more synthetic images after it");
  }
  vdrr::RequireOption("--panel-references", options.panelReferences, vdrr::ValueRange::AtLeast(0), "a number");
  std::vector<vdrr::NamedImage> synthetics;
  for (const auto & file : options.images)
  {
    synthetics.push_back({ FileName(file), vdrr::ReadGrayImage(file) });
  }
  std::vector<vdrr::NamedImage> references;
  for (const auto & dir : options.referenceDirs)
  {
    for (auto & image : vdrr::ReadGrayImageDirectory(dir))
    {
      references.push_back(std::move(image));
    }
  }
  const vdrr::RealismReport report = vdrr::CompareWithReferences(references, synthetics, statistics);
  std::optional<vdrr::RealismScore> score;
  if (options.score)
  {
    vdrr::RealismScoreOptions scoring;
    scoring.k = options.k;
    score = vdrr::ScoreRealism(report, scoring);
  }
  int inRange = 0;
  for (const auto & c : report.statistics)
  {
    inRange += c.syntheticMedianWithinRange ? 1 : 0;
  }
  std::ostringstream summary;
  summary << synthetics.size() << " synthetic vs " << references.size() << " reference images: " << inRange << " of "
          << report.statistics.size() << " statistics in the reference range";
  if (score)
  {
    summary << std::fixed << std::setprecision(2) << "; classifier AUC " << score->auc << ", balanced accuracy "
            << score->balancedAccuracy << ", precision " << score->precision << ", recall " << score->recall
            << " (k = " << score->k << ")";
  }
  const auto json = [&]
  {
    nlohmann::json j = vdrr::ToJson(report);
    if (score)
    {
      j["score"] = vdrr::ToJson(*score);
    }
    return j;
  };
  const auto markdown = [&] { return vdrr::MarkdownTable(report) + (score ? "\n" + vdrr::MarkdownTable(*score) : ""); };

  MakeOutputFolders(options);
  vdrr::StagedOutputs outputs;
  if (!options.report.empty())
  {
    outputs.StageText(options.report, vdrr::JsonText(nlohmann::ordered_json(json())));
  }
  if (!options.markdown.empty())
  {
    outputs.StageText(options.markdown, markdown());
  }
  if (!options.panel.empty())
  {
    // Up to four synthetic images, then the first few references, at half size side by side.
    std::vector<vdrr::PanelColumn> columns;
    for (std::size_t i = 0; i < synthetics.size() && i < 4; ++i)
    {
      columns.push_back({ synthetics[i], true });
    }
    for (std::size_t i = 0; i < references.size() && i < static_cast<std::size_t>(options.panelReferences); ++i)
    {
      columns.push_back({ { "reference " + references[i].name, references[i].image }, true });
    }
    const cv::Mat panel = vdrr::MakeComparisonPanel(columns, summary.str(), statistics, 384);
    outputs.Stage(options.panel, [&](const std::string & path) { vdrr::WriteImageFile(path, panel); });
  }
  outputs.Commit();
  std::cout << "vdrr-compare: " << summary.str() << '\n';
  if (options.markdown.empty() && options.report.empty())
  {
    std::cout << markdown();
  }
  return 0;
}

} // namespace

int
main(int argc, char ** argv)
{
  Options options;
  CLI::App app { "Compare two gray images (SSIM, PSNR, NCC, histogram distances and both images' statistics), or, "
                 "with --reference-dir, synthetic angiograms with real ones by the distributions of their statistics "
                 "(intensity percentiles, noise power spectrum, vessel contrast, Frangi vesselness). Images are 8- or "
                 "16-bit; colour images are converted to gray.",
                 "vdrr-compare" };
  app.add_option("images", options.images, "A B, or with --reference-dir the synthetic images")->required();
  app.add_option("--reference-dir", options.referenceDirs, "Directory of real reference angiograms (may repeat)")
    ->expected(1)
    ->allow_extra_args(false)
    ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--score",
               options.score,
               "Also score realism: a leave-one-out real-versus-synthetic classifier on the statistics (AUC, balanced "
               "accuracy) and improved precision and recall (needs k + 1 images on each side)");
  app.add_option("--k", options.k, "Neighbours of the improved precision and recall")->capture_default_str();
  app.add_option("-o,--output", options.report, "JSON report, written atomically");
  app.add_option("--markdown", options.markdown, "Markdown table of the realism report (with --reference-dir)");
  app.add_option("--panel", options.panel, "Side-by-side panel PNG: images above, Frangi vesselness below");
  app.add_option("--panel-references", options.panelReferences, "Reference images shown in the panel")
    ->capture_default_str();
  app.add_option("--scales", options.scales, "Frangi scales sigma in pixels")->capture_default_str();
  return vdrr::RunApplication("vdrr-compare",
                              [&]
                              {
                                if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
                                {
                                  return *status;
                                }
                                if (!options.panel.empty() && !cv::haveImageWriter(options.panel))
                                {
                                  throw std::invalid_argument("--panel: OpenCV cannot write an image named '" +
                                                              options.panel + "' (use .png)");
                                }
                                vdrr::StatisticsOptions statistics;
                                statistics.vesselness.scales = options.scales;
                                return options.referenceDirs.empty() ? ComparePair(options, statistics)
                                                                     : CompareWithReferences(options, statistics);
                              });
}
