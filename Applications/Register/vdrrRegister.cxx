// vdrr-register: the pose of a vessel tree in the C-arm frame from one or more angiogram frames
// (Modules/Registration/Pose). Writes the pose, the moved tree, an overlay per view and a report,
// all together or none.
#include "vdrrApplication.h"
#include "vdrrAtomicFile.h"
#include "vdrrComparisonPanel.h"
#include "vdrrGrayImage.h"
#include "vdrrJsonWriter.h"
#include "vdrrPoseOverlay.h"
#include "vdrrPoseRegistration.h"
#include "vdrrSceneJson.h"
#include "vdrrSceneTransform.h"
#include "vdrrValueRange.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <map>

namespace
{

struct Options
{
  std::string tree;
  vdrr::ImportOptions import;
  vdrr::ViewOptions views;
  std::vector<std::string> images;
  std::string output;
  std::string initial;
  bool scale = false;
  double searchMm = vdrr::PoseRegistrationOptions().searchMm;
  double searchDeg = vdrr::PoseRegistrationOptions().searchDeg;
  double searchTiltDeg = vdrr::PoseRegistrationOptions().searchTiltDeg;
  double pointStepMm = 1.0;
  unsigned imageIterations = vdrr::PoseRegistrationOptions().imageIterations;
  bool vesselMaps = false;
};

/** A view's name as a file name: anything but letters, digits, '-', '_' and '.' becomes '_'. */
std::string
FileStem(const std::string & name)
{
  std::string stem = name;
  for (char & c : stem)
  {
    const bool plain =
      (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
    c = plain ? c : '_';
  }
  return stem;
}

int
Register(const Options & options)
{
  vdrr::RequireOption(
    "--search-mm", options.searchMm, vdrr::PoseRegistrationOptions::SearchRangeMm(), "a search range", "mm");
  vdrr::RequireOption(
    "--search-deg", options.searchDeg, vdrr::PoseRegistrationOptions::SearchRangeDeg(), "a search range", "degrees");
  vdrr::RequireOption("--search-tilt-deg",
                      options.searchTiltDeg,
                      vdrr::PoseRegistrationOptions::SearchRangeDeg(),
                      "a search range",
                      "degrees");
  vdrr::RequireOption(
    "--point-step", options.pointStepMm, vdrr::PoseRegistrationOptions::PointStepMm(), "a point spacing", "mm");
  const vdrr::SceneFile scene = vdrr::LoadScene(options.tree, options.import);
  const vdrr::ProjectionGeometry views = vdrr::LoadGeometry(options.views, scene, options.tree);
  const auto tree = vdrr::CompileScene(scene.scene, options.tree, vdrr::SceneGeometryOptions());
  // One overlay file per view: views whose names make the same file name are refused.
  std::map<std::string, std::string> stems;
  for (std::size_t v = 0; v < views.NumberOfViews(); ++v)
  {
    const std::string & name = views.View(v).Name();
    const auto [at, inserted] = stems.emplace(FileStem(name), name);
    if (!inserted)
    {
      throw vdrr::InputError(options.views.views.empty() ? options.tree : options.views.views,
                             "views[" + std::to_string(v) + "].name",
                             "'" + name + "' and '" + at->second + "' both make overlay-" + at->first +
                               ".png: give the views distinct names");
    }
  }
  std::vector<cv::Mat> frames;
  for (const std::string & file : options.images)
  {
    frames.push_back(vdrr::ReadGrayImage(file));
  }

  vdrr::PoseRegistrationOptions registration;
  registration.scale = options.scale;
  registration.searchMm = options.searchMm;
  registration.searchDeg = options.searchDeg;
  registration.searchTiltDeg = options.searchTiltDeg;
  registration.pointStepMm = options.pointStepMm;
  registration.imageIterations = options.imageIterations;
  if (!options.initial.empty())
  {
    registration.initial = vdrr::ReadPoseMatrix(options.initial);
  }
  const vdrr::PoseRegistrationResult result =
    vdrr::RegisterPose(*tree, views, frames, options.images, registration, options.tree);

  const vdrr::Scene moved = vdrr::SimilarityTransformedScene(scene.scene, result.matrix);
  const vdrr::Scene started = vdrr::SimilarityTransformedScene(scene.scene, registration.initial);
  const vdrr::CompiledScene movedTree(moved, vdrr::SceneGeometryOptions());
  const vdrr::CompiledScene startTree(started, vdrr::SceneGeometryOptions());

  const std::filesystem::path out(options.output);
  std::filesystem::create_directories(out);
  vdrr::StagedOutputs outputs;
  const nlohmann::ordered_json pose = vdrr::PoseToJson(result);
  outputs.StageText(out / "pose.json", vdrr::JsonText(pose));
  outputs.StageText(out / "report.json", vdrr::JsonText(vdrr::RegistrationReportToJson(result, registration)));
  outputs.StageText(out / "tree.scene.json", vdrr::SceneText(moved, scene.views));
  for (std::size_t v = 0; v < views.NumberOfViews(); ++v)
  {
    const vdrr::ProjectionView & view = views.View(v);
    const cv::Mat overlay = vdrr::DrawPoseOverlay(frames[v], view, &startTree, movedTree);
    outputs.Stage(out / ("overlay-" + FileStem(view.Name()) + ".png"),
                  [&](const std::string & path) { vdrr::WriteImageFile(path, overlay); });
    if (options.vesselMaps)
    {
      outputs.Stage(out / ("vessels-" + FileStem(view.Name()) + ".png"),
                    [&](const std::string & path) { vdrr::WriteImageFile(path, result.vesselCentrelines[v]); });
    }
  }
  outputs.Commit();
  std::printf(
    "registered %s to %zu view(s) in %.2f s: rotation %.2f deg, translation %.2f %.2f %.2f mm; metric %.4f -> "
    "%.4f; wrote %s\n",
    options.tree.c_str(),
    views.NumberOfViews(),
    result.seconds,
    pose["rotation_deg"].get<double>(),
    result.matrix(0, 3),
    result.matrix(1, 3),
    result.matrix(2, 3),
    result.initialValue,
    result.finalValue,
    options.output.c_str());
  return 0;
}

} // namespace

int
main(int argc, char ** argv)
{
  return vdrr::RunApplication(
    "vdrr-register",
    [&]
    {
      CLI::App app { "Find the pose of a vessel tree in the C-arm frame from one or more angiogram frames: the "
                     "rigid (or similarity) transform that lays its projected centrelines onto the frames' "
                     "vessels. Writes OUT/pose.json, OUT/tree.scene.json (the tree moved, its points in the "
                     "input's order), OUT/overlay-VIEW.png (red: where the tree started, green: where it "
                     "ended) and OUT/report.json." };
      Options options;
      app.add_option("tree", options.tree, "The tree: a *.scene.json or any tree format vdrr-render reads")
        ->required()
        ->check(CLI::ExistingFile);
      vdrr::AddImportOptions(app, options.import);
      vdrr::AddViewOptions(app, options.views);
      app.add_option("--images", options.images, "One frame per view, in the views' order (8- or 16-bit, grey)")
        ->required()
        ->check(CLI::ExistingFile);
      app.add_option("-o,--output", options.output, "Output directory")->required();
      app.add_option("--initial", options.initial, "Start from this pose (a pose.json) instead of the tree as given")
        ->check(CLI::ExistingFile);
      app.add_flag("--scale", options.scale, "Also find an isotropic scale (Similarity3DTransform)");
      app
        .add_option("--search-mm",
                    options.searchMm,
                    "Translation searched exhaustively, +- mm per axis (one view: across its ray; 0: no search)")
        ->capture_default_str();
      app.add_option("--search-deg", options.searchDeg, "One view: the turn about its ray also searched, +- degrees")
        ->capture_default_str();
      app
        .add_option("--search-tilt-deg",
                    options.searchTiltDeg,
                    "One view: and the tilts about the axes across it, +- degrees in 5 steps (0: none)")
        ->capture_default_str();
      app.add_option("--point-step", options.pointStepMm, "Centreline point spacing, mm")->capture_default_str();
      app
        .add_option("--image-iterations",
                    options.imageIterations,
                    "Sweeps of the last stage, the tree rendered against the frames (one view's depth; 0: none)")
        ->capture_default_str();
      app.add_flag(
        "--vessel-maps", options.vesselMaps, "Also write OUT/vessels-VIEW.png: the vessel centrelines found");
      if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
      {
        return *status;
      }
      return Register(options);
    });
}
