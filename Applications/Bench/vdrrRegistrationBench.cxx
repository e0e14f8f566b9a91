#include "vdrrRegistrationBench.h"

#include "vdrrApplication.h"
#include "vdrrPoseOverlay.h"
#include "vdrrPoseRegistration.h"
#include "vdrrRegistrationCase.h"
#include "vdrrSceneTransform.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace
{

double
Quantile(std::vector<double> values, double q)
{
  if (values.empty())
  {
    return 0;
  }
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(at);
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (at - static_cast<double>(below)) * (values[above] - values[below]);
}

struct Row
{
  std::string name;
  unsigned views = 0;
  double startError = 0;
  double error = 0;
  double inPlane = 0;
  double seconds = 0;
  double mapSeconds = 0;
  double finalValue = 0;
  double truthValue = 0;
  double imageValue = 0;      ///< the image stage's final value (VesselImageMetric)
  double imageTruthValue = 0; ///< and its value at the true pose
};

} // namespace

int
RunRegistrationBench(const RegistrationBenchOptions & options)
{
  for (const unsigned viewCount : options.viewCounts)
  {
    if (viewCount != 1 && viewCount != 2)
    {
      throw std::invalid_argument("--view-counts: expected 1 or 2, got " + std::to_string(viewCount));
    }
  }
  std::filesystem::create_directories(options.output);
  std::ofstream csv(std::filesystem::path(options.output) / "registration.csv");
  csv << "case,views,start_mtre_mm,mtre_mm,in_plane_mm,seconds,vessel_map_seconds,final_value,value_at_truth,"
         "image_value,image_value_at_truth\n";
  std::ostringstream md;
  md << "| views | cases | goal | success | mTRE median | mTRE 90th pct. | max | in-plane median | start mTRE median | "
        "time median (max) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const unsigned viewCount : options.viewCounts)
  {
    vdrr::RegistrationCaseOptions caseOptions;
    caseOptions.views = viewCount;
    caseOptions.seed = options.seed;
    if (options.clean)
    {
      caseOptions.imaging.imaging.anatomy = false;
      caseOptions.imaging.imaging.noise = false;
      caseOptions.imaging.catheter.enabled = false;
    }
    vdrr::PoseRegistrationOptions registration;
    registration.scale = options.scale;
    registration.imageIterations = options.imageIterations;
    std::vector<unsigned> indices = options.only;
    for (unsigned k = 0; options.only.empty() && k < options.cases; ++k)
    {
      indices.push_back(k);
    }
    std::vector<Row> rows;
    for (std::size_t n = 0; n < indices.size(); ++n)
    {
      const unsigned k = indices[n];
      const vdrr::RegistrationCase c = vdrr::MakeRegistrationCase(k, caseOptions);
      const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
      std::vector<std::string> names;
      for (std::size_t v = 0; v < c.views.NumberOfViews(); ++v)
      {
        names.push_back(c.name + "/" + c.views.View(v).Name());
      }
      const vdrr::PoseRegistrationResult result = vdrr::RegisterPose(start, c.views, c.frames, names, registration);
      std::vector<Eigen::Vector3d> points;
      std::vector<double> weights;
      vdrr::SampleCentrelinePoints(start, registration.pointStepMm, points, weights);
      Row row;
      row.name = c.name;
      row.views = viewCount;
      row.startError = vdrr::MeanPointDistance(points, Eigen::Matrix4d::Identity(), c.answer);
      row.error = vdrr::MeanPointDistance(points, result.matrix, c.answer);
      for (std::size_t v = 0; v < c.views.NumberOfViews(); ++v)
      {
        row.inPlane += vdrr::MeanInPlaneDistance(points, result.matrix, c.answer, c.views.View(v)) /
                       static_cast<double>(c.views.NumberOfViews());
      }
      // The metric at the true pose: a failure whose final value is below it is the metric's (the
      // frame does not tell the poses apart), one above it the search's.
      vdrr::PoseRegistrationOptions atTruth = registration;
      atTruth.initial = c.answer;
      atTruth.searchMm = 0;
      atTruth.polishIterations = 0;
      for (auto & level : atTruth.levels)
      {
        level.iterations = 0;
      }
      atTruth.imageIterations = std::min(1u, registration.imageIterations); // its value before any step
      const vdrr::PoseRegistrationResult truth = vdrr::RegisterPose(start, c.views, c.frames, names, atTruth);
      row.truthValue = truth.initialValue;
      row.imageValue = result.imageFinalValue;
      row.imageTruthValue = truth.imageInitialValue;
      row.finalValue = result.finalValue;
      row.seconds = result.seconds;
      row.mapSeconds = result.mapSeconds;
      rows.push_back(row);
      char line[512];
      std::snprintf(line,
                    sizeof(line),
                    "%s,%u,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f\n",
                    row.name.c_str(),
                    viewCount,
                    row.startError,
                    row.error,
                    row.inPlane,
                    row.seconds,
                    row.mapSeconds,
                    row.finalValue,
                    row.truthValue,
                    row.imageValue,
                    row.imageTruthValue);
      csv << line << std::flush;
      std::cout << viewCount << " view(s) " << n + 1 << "/" << indices.size() << " " << line << std::flush;
      if (n < options.overlays)
      {
        const vdrr::CompiledScene moved(vdrr::SimilarityTransformedScene(c.start, result.matrix),
                                        vdrr::SceneGeometryOptions());
        for (std::size_t v = 0; v < c.views.NumberOfViews(); ++v)
        {
          const auto file =
            std::filesystem::path(options.output) / ("overlay-" + std::to_string(viewCount) + "view-case" +
                                                     std::to_string(k) + "-" + c.views.View(v).Name() + ".png");
          cv::imwrite(file.string(), vdrr::DrawPoseOverlay(c.frames[v], c.views.View(v), &start, moved));
        }
      }
    }
    const double goal = viewCount >= 2 ? 1.0 : 2.0;
    std::vector<double> errors, inPlane, starts, seconds;
    std::size_t successes = 0;
    for (const Row & row : rows)
    {
      errors.push_back(row.error);
      inPlane.push_back(row.inPlane);
      starts.push_back(row.startError);
      seconds.push_back(row.seconds);
      successes += row.error < goal ? 1 : 0;
    }
    char line[512];
    std::snprintf(
      line,
      sizeof(line),
      "| %u | %zu | mTRE < %.0f mm | %.0f%% | %.2f mm | %.2f mm | %.2f mm | %.2f mm | %.1f mm | %.2f s (%.2f s) |\n",
      viewCount,
      rows.size(),
      goal,
      100.0 * static_cast<double>(successes) / static_cast<double>(std::max<std::size_t>(1, rows.size())),
      Quantile(errors, 0.5),
      Quantile(errors, 0.9),
      Quantile(errors, 1.0),
      Quantile(inPlane, 0.5),
      Quantile(starts, 0.5),
      Quantile(seconds, 0.5),
      Quantile(seconds, 1.0));
    md << line;
  }
  std::ofstream(std::filesystem::path(options.output) / "registration.md") << md.str();
  std::cout << md.str();
  return 0;
}
