#include "vdrrPoseRegistration.h"

#include "vdrrCentrelineDistanceMetric.h"
#include "vdrrInputError.h"
#include "vdrrJsonParser.h"
#include "vdrrSceneTransform.h"
#include "vdrrValueRange.h"
#include "vdrrVesselImageMetric.h"

#include "itkAmoebaOptimizerv4.h"
#include "itkCommand.h"
#include "itkEuler3DTransform.h"
#include "itkExhaustiveOptimizerv4.h"
#include "itkPowellOptimizerv4.h"
#include "itkRegularStepGradientDescentOptimizerv4.h"
#include "itkSimilarity3DTransform.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <memory>
#include <numeric>

namespace vdrr
{

ValueRange
PoseRegistrationOptions::SearchRangeMm()
{
  return ValueRange::Closed(0, 200);
}

ValueRange
PoseRegistrationOptions::PointStepMm()
{
  return ValueRange::Closed(0.05, 20);
}

void
PoseRegistrationOptions::Validate() const
{
  if (levels.empty() || levels.size() > 8)
  {
    throw InputError("", "levels", "expected 1 to 8 pyramid levels, got " + std::to_string(levels.size()));
  }
  for (std::size_t l = 0; l < levels.size(); ++l)
  {
    const std::string field = "levels[" + std::to_string(l) + "]";
    RequireInRange(field + ".factor", levels[l].factor, ValueRange::Closed(1, 64).Integers(), "a downsampling factor");
    RequireInRange(
      field + ".robust_width_px", levels[l].robustWidthPixels, ValueRange::LeftOpen(0, 1000), "a width", "pixels");
    RequireInRange(field + ".step_mm", levels[l].stepMm, ValueRange::LeftOpen(0, 100), "a step", "mm");
    RequireInRange(field + ".iterations", levels[l].iterations, ValueRange::Closed(0, 100000).Integers(), "a count");
  }
  RequireInRange("search_mm", searchMm, SearchRangeMm(), "a search range", "mm");
  RequireInRange("search_step_mm", searchStepMm, ValueRange::Closed(0.1, 50), "a search step", "mm");
  RequireInRange("point_step_mm", pointStepMm, PointStepMm(), "a point spacing", "mm");
  RequireInRange("image_iterations", imageIterations, ValueRange::Closed(0, 1000).Integers(), "a count");
  RequireInRange("image_starts", imageStarts, ValueRange::Closed(1, 64).Integers(), "a count");
  RequireInRange("image_factor", imageFactor, ValueRange::Closed(1, 16).Integers(), "a downsampling factor");
  try
  {
    SimilarityScale(initial);
  }
  catch (const std::invalid_argument & e)
  {
    throw InputError("", "initial", e.what());
  }
}

void
SampleCentrelinePoints(const CompiledScene & tree,
                       double step,
                       std::vector<Eigen::Vector3d> & points,
                       std::vector<double> & weights)
{
  points.clear();
  weights.clear();
  for (const GeneralizedCylinder & cylinder : tree.Cylinders())
  {
    const std::vector<double> z = cylinder.CentrelineDistances(step);
    const double spacing = cylinder.Length() / static_cast<double>(z.size() - 1);
    for (std::size_t k = 0; k < z.size(); ++k)
    {
      points.push_back(cylinder.PointAtDistance(z[k]));
      // The ends stand for half a step each.
      weights.push_back((k == 0 || k + 1 == z.size() ? 0.5 : 1.0) * spacing);
    }
  }
}

namespace
{

using Clock = std::chrono::steady_clock;

double
Seconds(Clock::time_point since)
{
  return std::chrono::duration<double>(Clock::now() - since).count();
}

Eigen::Vector3d
Moved(const Eigen::Matrix4d & m, const Eigen::Vector3d & x)
{
  return m.topLeftCorner<3, 3>() * x + m.topRightCorner<3, 1>();
}

/** The frames' count and sizes against the views, and the tree against the views' fields. */
void
CheckInputs(const std::vector<Eigen::Vector3d> & points,
            const ProjectionGeometry & views,
            const std::vector<cv::Mat> & frames,
            const std::vector<std::string> & names,
            const std::string & treeName,
            const PoseRegistrationOptions & options)
{
  unsigned coarsest = 1;
  for (const PoseRegistrationLevel & level : options.levels)
  {
    coarsest = std::max(coarsest, level.factor);
  }
  if (frames.size() != views.NumberOfViews())
  {
    throw InputError(names.empty() ? std::string("images") : names.front(),
                     "images",
                     std::to_string(frames.size()) + " frames for " + std::to_string(views.NumberOfViews()) +
                       " views: give one frame per view, in the views' order");
  }
  bool seen = false;
  for (std::size_t v = 0; v < frames.size(); ++v)
  {
    const ProjectionView & view = views.View(v);
    const std::string name = v < names.size() ? names[v] : "frame " + std::to_string(v);
    const cv::Mat & frame = frames[v];
    if (frame.empty() || frame.channels() != 1 || (frame.depth() != CV_8U && frame.depth() != CV_16U))
    {
      throw InputError(name, "image", "expected one channel of 8 or 16 bits");
    }
    const auto & size = view.Detector().size;
    if (static_cast<unsigned>(frame.cols) != size[0] || static_cast<unsigned>(frame.rows) != size[1])
    {
      throw InputError(name,
                       "image size",
                       std::to_string(frame.cols) + "x" + std::to_string(frame.rows) + " does not match view '" +
                         view.Name() + "', whose detector is " + std::to_string(size[0]) + "x" +
                         std::to_string(size[1]));
    }
    if (size[0] / coarsest < 16 || size[1] / coarsest < 16)
    {
      throw InputError(name,
                       "image size",
                       std::to_string(size[0]) + "x" + std::to_string(size[1]) + " is too small for the pyramid's 1/" +
                         std::to_string(coarsest) + " level (at least " + std::to_string(16 * coarsest) +
                         " pixels a side)");
    }
    // Seen: inside the field the vessel maps cover (the frame less its border band).
    const double band = options.vessels.borderFraction * std::min(size[0], size[1]);
    const Matrix34d P = view.ProjectionMatrix();
    for (const Eigen::Vector3d & x : points)
    {
      const Eigen::Vector3d h = P * x.homogeneous();
      const double u = h.x() / h.z();
      const double v = h.y() / h.z();
      if (h.z() > 0 && u >= band - 0.5 && u <= size[0] - band - 0.5 && v >= band - 0.5 && v <= size[1] - band - 0.5)
      {
        seen = true;
        break;
      }
    }
  }
  if (!seen)
  {
    throw InputError(
      treeName, "pose", "no view sees any point of the tree's centrelines (move it into the views, or give --initial)");
  }
}

/** Calls `onIteration` with the optimiser at each of its IterationEvents: what the descents record
 * of their values and the exhaustive search of its grid. */
class IterationObserver : public itk::Command
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(IterationObserver);
  using Self = IterationObserver;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self)

    std::function<void(const itk::Object &)> onIteration;

  void Execute(itk::Object * caller, const itk::EventObject & event) override
  {
    Execute(static_cast<const itk::Object *>(caller), event);
  }
  void Execute(const itk::Object * caller, const itk::EventObject & event) override
  {
    if (itk::IterationEvent().CheckEvent(&event) && caller != nullptr && onIteration)
    {
      onIteration(*caller);
    }
  }

protected:
  IterationObserver() = default;
};

/** The `count` lowest local minima (no lower value among the 26 neighbours) of a side³ grid
 * (x fastest), with their indices (x, y, z). */
std::vector<std::pair<double, std::array<int, 3>>>
GridMinima(const std::vector<double> & grid, int side, unsigned count)
{
  std::vector<std::pair<double, std::array<int, 3>>> minima;
  const auto at = [&](int x, int y, int z) { return grid[static_cast<std::size_t>((z * side + y) * side + x)]; };
  for (int z = 0; z < side; ++z)
  {
    for (int y = 0; y < side; ++y)
    {
      for (int x = 0; x < side; ++x)
      {
        const double value = at(x, y, z);
        bool lowest = true;
        for (int dz = -1; dz <= 1 && lowest; ++dz)
        {
          for (int dy = -1; dy <= 1 && lowest; ++dy)
          {
            for (int dx = -1; dx <= 1 && lowest; ++dx)
            {
              const int nx = x + dx;
              const int ny = y + dy;
              const int nz = z + dz;
              if ((dx || dy || dz) && nx >= 0 && ny >= 0 && nz >= 0 && nx < side && ny < side && nz < side)
              {
                // Ties go to the earlier point, so a flat valley gives one minimum.
                const double other = at(nx, ny, nz);
                const bool earlier = (nz * side + ny) * side + nx < (z * side + y) * side + x;
                lowest = other > value || (other == value && !earlier);
              }
            }
          }
        }
        if (lowest)
        {
          minima.push_back({ value, { x, y, z } });
        }
      }
    }
  }
  std::sort(minima.begin(), minima.end(), [](const auto & a, const auto & b) { return a.first < b.first; });
  if (minima.size() > count)
  {
    minima.resize(count);
  }
  return minima;
}

/** Every `stride`-th point, for the exhaustive search. */
void
Thinned(const std::vector<Eigen::Vector3d> & points,
        const std::vector<double> & weights,
        std::size_t stride,
        std::vector<Eigen::Vector3d> & thinPoints,
        std::vector<double> & thinWeights)
{
  thinPoints.clear();
  thinWeights.clear();
  for (std::size_t i = 0; i < points.size(); i += stride)
  {
    thinPoints.push_back(points[i]);
    thinWeights.push_back(weights[i]);
  }
}

/** What RefineByImage found. */
struct ImageStage
{
  double initialValue = 0, finalValue = 0, blur = 0, response = 1;
};

/** The image stage from the transform's pose (VesselImageMetric, one view): the model's blur and
 * response that look most like the frame there, then the view's depth every millimetre up to
 * ±10 mm, then Powell's method in coordinates along the view's axes. Leaves the transform at the
 * pose found. */
ImageStage
RefineByImage(VesselImageMetric & image,
              double L,
              const Eigen::Vector3d & treeCentre,
              const ProjectionView & view,
              unsigned iterations)
{
  using ParametersType = itk::OptimizerParameters<double>;
  ImageStage stage;
  // How blurred the frame is, and how its grey levels answer the attenuation, as the rendered tree
  // must be to look like it (a sharper model than the frame rewards a larger magnification, which
  // widens its vessels): what correlates best where the centrelines put the tree.
  stage.initialValue = std::numeric_limits<double>::infinity();
  for (const double response : { 0.0, 0.5, 1.0, 2.0 })
  {
    for (const double blur : { 0.0, 0.35, 0.7, 1.0, 1.4, 2.0, 3.0 })
    {
      image.SetBlur(blur);
      image.SetResponse(response);
      const double value = image.GetValue();
      if (value < stage.initialValue)
      {
        stage.initialValue = value;
        stage.blur = blur;
        stage.response = response;
      }
    }
  }
  image.SetBlur(stage.blur);
  image.SetResponse(stage.response);

  // The optimiser's coordinates: rotations about, and translations along, the view's axes (across
  // its ray twice, and its ray through the tree's centre), so that the depth, which the centrelines
  // barely tell (the projection only scales, by about 0.13% a millimetre), is one coordinate
  // instead of a narrow diagonal valley. Rotations in mm of point motion (L·θ).
  auto * euler = dynamic_cast<itk::Euler3DTransform<double> *>(image.GetTransform());
  const ParametersType p0 = euler->GetParameters();
  const Eigen::Matrix4d pose = image.TransformMatrix();
  const Eigen::Vector3d moved = Moved(pose, treeCentre);
  const Eigen::Vector3d ray = (moved - view.Source()).normalized();
  const Eigen::Vector3d across = (view.UAxis() - view.UAxis().dot(ray) * ray).normalized();
  const std::array<Eigen::Vector3d, 3> axes { across, ray.cross(across), ray };
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(p0.Size(), 6);
  auto turned = itk::Euler3DTransform<double>::New();
  turned->SetCenter(euler->GetCenter());
  turned->SetParameters(p0);
  const Eigen::Matrix3d r0 = pose.topLeftCorner<3, 3>();
  const double epsilon = 1e-5;
  for (int k = 0; k < 3; ++k)
  {
    // A turn about the centre: the matrix changes, the translation (of the centre) stays.
    const Eigen::Matrix3d r = Eigen::AngleAxisd(epsilon, axes[k]).toRotationMatrix() * r0;
    itk::Matrix<double, 3, 3> m;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        m(a, b) = r(a, b);
    turned->SetMatrix(m);
    const ParametersType q = turned->GetParameters();
    for (int a = 0; a < 3; ++a)
    {
      basis(a, k) = std::remainder(q[a] - p0[a], 2 * M_PI) / (epsilon * L);
      basis(3 + a, 3 + k) = axes[k][a];
    }
  }
  // Within 20 mm of the start across the ray and in the turns, 30 mm along it (the stage also
  // rescues poses the centrelines left more than 10 mm off).
  image.SetBasis(p0, basis, { 20, 20, 20, 20, 20, 30 });
  // The depth first: a local optimiser does not cross the shallow ridges between depths.
  ParametersType coordinates(6);
  coordinates.Fill(0.0);
  ParametersType best = coordinates;
  double bestValue = stage.initialValue;
  for (int d = -10; d <= 10; ++d)
  {
    coordinates[5] = d;
    image.SetParameters(coordinates);
    const double value = image.GetValue();
    if (value < bestValue)
    {
      bestValue = value;
      best = coordinates;
    }
  }
  image.SetParameters(best);
  auto powell = itk::PowellOptimizerv4<double>::New();
  powell->SetMetric(&image);
  ParametersType unit(6);
  unit.Fill(1.0);
  powell->SetScales(unit);
  powell->SetStepLength(1.0);
  powell->SetStepTolerance(0.01);
  powell->SetValueTolerance(1e-8);
  powell->SetMaximumIteration(iterations);
  powell->SetMaximumLineIteration(12);
  powell->StartOptimization();
  ParametersType found = powell->GetCurrentPosition();
  image.SetParameters(found);
  stage.finalValue = image.GetValue();
  if (!(stage.finalValue <= bestValue))
  {
    image.SetParameters(best);
    stage.finalValue = bestValue;
  }
  return stage;
}

} // namespace

PoseRegistrationResult
RegisterPose(const CompiledScene & tree,
             const ProjectionGeometry & views,
             const std::vector<cv::Mat> & frames,
             const std::vector<std::string> & frameNames,
             const PoseRegistrationOptions & options,
             const std::string & treeName)
{
  const auto start = Clock::now();
  options.Validate();
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  SampleCentrelinePoints(tree, options.pointStepMm, points, weights);
  if (points.empty() || std::accumulate(weights.begin(), weights.end(), 0.0) <= 0)
  {
    throw InputError(treeName, "cylinders", "no centreline to register (the tree has no cylinder of any length)");
  }
  for (Eigen::Vector3d & x : points)
  {
    x = Moved(options.initial, x);
  }
  CheckInputs(points, views, frames, frameNames, treeName, options);

  PoseRegistrationResult result;
  result.points = points.size();
  double totalWeight = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    result.centre += weights[i] * points[i];
    totalWeight += weights[i];
  }
  result.centre /= totalWeight;
  double spread = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    spread += weights[i] * (points[i] - result.centre).squaredNorm();
  }
  // The points' RMS distance from the centre: a rotation of θ moves them by about L·θ.
  const double L = std::max(1.0, std::sqrt(spread / totalWeight));

  // The frames' vessel maps, level by level; views in parallel (one thread each).
  const auto mapStart = Clock::now();
  std::vector<std::vector<std::shared_ptr<const VesselDistanceMap>>> maps(options.levels.size());
  {
    std::vector<std::future<std::vector<std::shared_ptr<const VesselDistanceMap>>>> perView;
    for (std::size_t v = 0; v < frames.size(); ++v)
    {
      perView.push_back(std::async(std::launch::async,
                                   [&, v]
                                   {
                                     std::vector<std::shared_ptr<const VesselDistanceMap>> levels;
                                     for (const PoseRegistrationLevel & level : options.levels)
                                     {
                                       levels.push_back(
                                         std::make_shared<VesselDistanceMap>(frames[v], level.factor, options.vessels));
                                     }
                                     return levels;
                                   }));
    }
    for (std::size_t v = 0; v < frames.size(); ++v)
    {
      const auto levels = perView[v].get();
      for (std::size_t l = 0; l < levels.size(); ++l)
      {
        if (levels[l]->Empty())
        {
          throw InputError(v < frameNames.size() ? frameNames[v] : "frame " + std::to_string(v),
                           "image",
                           "no vessel found in it at 1/" + std::to_string(options.levels[l].factor) + " resolution");
        }
        maps[l].push_back(levels[l]);
      }
    }
  }
  result.mapSeconds = Seconds(mapStart);
  for (const auto & map : maps.back())
  {
    result.vesselCentrelines.push_back(map->Centrelines());
  }

  using ParametersType = itk::OptimizerParameters<double>;
  using Euler = itk::Euler3DTransform<double>;
  using Similarity = itk::Similarity3DTransform<double>;
  itk::Transform<double, 3, 3>::Pointer transform;
  itk::Point<double, 3> centre;
  for (int k = 0; k < 3; ++k)
  {
    centre[k] = result.centre[k];
  }
  // The optimisers' parameters are in mm of point motion (CentrelineDistanceMetric::SetParameterUnits):
  // a rotation of θ moves points by about L·θ, a versor component q by about 2·L·q, a scale change
  // σ by L·σ.
  std::vector<double> units;
  if (options.scale)
  {
    auto similarity = Similarity::New();
    similarity->SetCenter(centre);
    transform = similarity;
    result.transform = "Similarity3DTransform";
    result.parameterNames = { "versor_x",         "versor_y",         "versor_z", "translation_x_mm",
                              "translation_y_mm", "translation_z_mm", "scale" };
    units = { 2 * L, 2 * L, 2 * L, 1, 1, 1, L };
  }
  else
  {
    auto euler = Euler::New();
    euler->SetCenter(centre);
    transform = euler;
    result.transform = "Euler3DTransform";
    result.parameterNames = { "angle_x_rad",      "angle_y_rad",      "angle_z_rad",
                              "translation_x_mm", "translation_y_mm", "translation_z_mm" };
    units = { L, L, L, 1, 1, 1 };
  }
  ParametersType scales(transform->GetNumberOfParameters());
  scales.Fill(1.0);

  auto metric = CentrelineDistanceMetric::New();
  metric->SetTransform(transform);
  metric->SetParameterUnits(units, options.scale);
  const auto useLevel = [&](std::size_t l, bool thin)
  {
    metric->ClearViews();
    for (std::size_t v = 0; v < frames.size(); ++v)
    {
      metric->AddView(views.View(v).ProjectionMatrix(), maps[l][v]);
    }
    metric->SetRobustWidth(options.levels[l].robustWidthPixels);
    if (thin)
    {
      std::vector<Eigen::Vector3d> thinPoints;
      std::vector<double> thinWeights;
      Thinned(points, weights, 4, thinPoints, thinWeights);
      metric->SetPoints(thinPoints, thinWeights);
    }
    else
    {
      metric->SetPoints(points, weights);
    }
    metric->Initialize();
  };
  const std::size_t finest = options.levels.size() - 1;
  useLevel(finest, false);
  result.initialValue = metric->GetValue();

  // Where the descents start: the exhaustive search's best local minima over the translation grid
  // (a tree can fit a neighbouring vessel, or the catheter, nearly as well as its own), or the
  // initial pose alone without a search.
  const ParametersType initialParameters = transform->GetParameters();
  std::vector<std::pair<double, ParametersType>> starts;
  if (options.searchMm > 0 && options.searchStepMm > 0)
  {
    useLevel(0, true);
    auto search = itk::ExhaustiveOptimizerv4<double>::New();
    search->SetMetric(metric);
    itk::ExhaustiveOptimizerv4<double>::StepsType steps(transform->GetNumberOfParameters());
    steps.Fill(0);
    const auto n = static_cast<int>(std::floor(options.searchMm / options.searchStepMm));
    steps[3] = steps[4] = steps[5] = static_cast<itk::SizeValueType>(n);
    search->SetNumberOfSteps(steps);
    search->SetStepLength(options.searchStepMm);
    search->SetScales(scales);
    const int side = 2 * n + 1;
    std::vector<double> grid(static_cast<std::size_t>(side) * side * side, 1.0);
    // The value at every grid point of the translation (parameters 3–5), x fastest.
    auto recorder = IterationObserver::New();
    recorder->onIteration = [&](const itk::Object &)
    {
      const auto & index = search->GetCurrentIndex();
      grid[static_cast<std::size_t>((index[5] * side + index[4]) * side + index[3])] = search->GetCurrentValue();
    };
    search->AddObserver(itk::IterationEvent(), recorder);
    search->StartOptimization();
    const ParametersType best = search->GetMinimumMetricValuePosition();
    for (int k = 0; k < 3; ++k)
    {
      result.searchTranslation[k] = best[3 + k];
    }
    for (const auto & [value, index] : GridMinima(grid, side, options.searchStarts))
    {
      ParametersType position = initialParameters;
      for (int k = 0; k < 3; ++k)
      {
        position[3 + k] = initialParameters[3 + k] + (index[k] - n) * options.searchStepMm;
      }
      starts.emplace_back(value, position);
    }
  }
  // The pose as given is always a start too: a good initial pose must not be lost to the search.
  // It has no search value (NaN, null in the report).
  starts.emplace_back(std::numeric_limits<double>::quiet_NaN(), initialParameters);

  // Each start descends through every level; the lowest value at the finest level wins.
  struct Descent
  {
    double value = 0;
    double searchValue = 0;
    ParametersType parameters;
    std::vector<PoseRegistrationLevelReport> reports;
  };
  std::vector<Descent> descended;
  for (auto & [searchValue, position] : starts)
  {
    transform->SetParameters(position);
    std::vector<PoseRegistrationLevelReport> reports;
    for (std::size_t l = 0; l < options.levels.size(); ++l)
    {
      const PoseRegistrationLevel & level = options.levels[l];
      useLevel(l, false);
      auto optimizer = itk::RegularStepGradientDescentOptimizerv4<double>::New();
      optimizer->SetMetric(metric);
      optimizer->SetScales(scales);
      optimizer->SetLearningRate(level.stepMm);
      optimizer->SetMinimumStepLength(level.stepMm * 0.01);
      optimizer->SetRelaxationFactor(0.6);
      optimizer->SetGradientMagnitudeTolerance(1e-12);
      optimizer->SetNumberOfIterations(level.iterations);
      optimizer->SetDoEstimateLearningRateAtEachIteration(false);
      optimizer->SetDoEstimateLearningRateOnce(false);
      optimizer->SetReturnBestParametersAndValue(true);
      PoseRegistrationLevelReport report;
      report.level = level;
      auto recorder = IterationObserver::New();
      recorder->onIteration = [&](const itk::Object &) { report.values.push_back(optimizer->GetCurrentMetricValue()); };
      optimizer->AddObserver(itk::IterationEvent(), recorder);
      optimizer->StartOptimization();
      report.stop = optimizer->GetStopConditionDescription();
      reports.push_back(std::move(report));
    }
    descended.push_back({ metric->GetValue(), searchValue, transform->GetParameters(), std::move(reports) });
  }

  // The best descents are polished at the finest level, derivative-free: along a single view's depth
  // the robust kernel's valley is flat and narrow, where a gradient step zig-zags and stops short.
  std::sort(descended.begin(), descended.end(), [](const auto & a, const auto & b) { return a.value < b.value; });
  useLevel(finest, false);
  double bestValue = std::numeric_limits<double>::infinity();
  ParametersType bestParameters = initialParameters;
  for (std::size_t k = 0; k < descended.size(); ++k)
  {
    Descent & d = descended[k];
    transform->SetParameters(d.parameters);
    if (k < options.polishStarts && options.polishIterations > 0)
    {
      auto polish = itk::AmoebaOptimizerv4::New();
      polish->SetMetric(metric);
      ParametersType delta(transform->GetNumberOfParameters());
      delta.Fill(0.3); // mm of point motion along every parameter
      polish->SetInitialSimplexDelta(delta);
      polish->SetParametersConvergenceTolerance(1e-4);
      polish->SetFunctionConvergenceTolerance(1e-8);
      polish->SetNumberOfIterations(options.polishIterations);
      polish->SetOptimizeWithRestarts(true);
      polish->StartOptimization();
      d.value = metric->GetValue();
      d.parameters = transform->GetParameters();
    }
    result.startValues.push_back({ d.searchValue, d.value });
    if (d.value < bestValue)
    {
      bestValue = d.value;
      bestParameters = d.parameters;
      result.levels = d.reports;
    }
  }
  transform->SetParameters(bestParameters);

  // Last, the tree itself against the frames' vessels (VesselImageMetric), from where the best
  // descents put it: what a detected centreline's fraction of a pixel hides (one view's depth) is
  // in the vessels' edges, and a tree laid on the wrong vessels, which the centrelines can score
  // as well as the right ones, correlates worse. The lowest image value wins, among the poses
  // whose centreline value stays close to the best.
  const bool pointSources =
    std::none_of(views.Views().begin(), views.Views().end(), [](const ProjectionView & v) { return v.IsParallel(); });
  if (options.imageIterations > 0 && !options.scale && pointSources)
  {
    const auto imageStart = Clock::now();
    auto image = VesselImageMetric::New();
    image->SetTransform(transform);
    image->SetParameterUnits(units, options.scale);
    image->SetTree(&tree, options.initial);
    // Each of N views at 1/N of the resolution (times imageFactor): the same pixels compared, and
    // the same time taken, whatever the number of views; one view needs its full resolution for
    // its depth, which several views see in each other.
    result.imageFactor = options.imageFactor * static_cast<unsigned>(frames.size());
    for (std::size_t v = 0; v < frames.size(); ++v)
    {
      image->AddView(views.View(v), frames[v], result.imageFactor);
    }
    auto threader = itk::MultiThreaderBase::New();
    image->SetThreader(threader);
    image->Initialize();
    const double centrelineBound = 1.2 * bestValue + 0.005;
    // The winner first, then the next best descents.
    std::vector<const Descent *> candidates;
    for (const Descent & d : descended)
    {
      if (d.value == bestValue && d.parameters == bestParameters)
      {
        candidates.insert(candidates.begin(), &d);
      }
      else if (d.value <= centrelineBound)
      {
        candidates.push_back(&d);
      }
    }
    double bestImage = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < candidates.size() && k < options.imageStarts; ++k)
    {
      image->SetBasis({}, {});
      transform->SetParameters(candidates[k]->parameters);
      const ImageStage stage = RefineByImage(*image, L, result.centre, views.View(0), options.imageIterations);
      useLevel(finest, false);
      if (metric->GetValue() <= centrelineBound && stage.finalValue < bestImage)
      {
        bestImage = stage.finalValue;
        bestParameters = transform->GetParameters();
        result.imageInitialValue = stage.initialValue;
        result.imageFinalValue = stage.finalValue;
        result.imageBlur = stage.blur;
        result.imageResponse = stage.response;
        result.levels = candidates[k]->reports;
      }
    }
    image->SetBasis({}, {});
    result.imageRenders = image->GetNumberOfRenders();
    result.imageSeconds = Seconds(imageStart);
    transform->SetParameters(bestParameters);
  }

  useLevel(finest, false);
  result.finalValue = metric->GetValue();

  const auto & p = transform->GetParameters();
  result.parameters.assign(p.begin(), p.end());
  result.matrix = metric->TransformMatrix() * options.initial;
  result.seconds = Seconds(start);
  return result;
}

double
MeanPointDistance(const std::vector<Eigen::Vector3d> & points,
                  const Eigen::Matrix4d & estimated,
                  const Eigen::Matrix4d & truth)
{
  double sum = 0;
  for (const Eigen::Vector3d & x : points)
  {
    sum += (Moved(estimated, x) - Moved(truth, x)).norm();
  }
  return points.empty() ? 0.0 : sum / static_cast<double>(points.size());
}

double
MeanInPlaneDistance(const std::vector<Eigen::Vector3d> & points,
                    const Eigen::Matrix4d & estimated,
                    const Eigen::Matrix4d & truth,
                    const ProjectionView & view)
{
  double sum = 0;
  for (const Eigen::Vector3d & x : points)
  {
    const Eigen::Vector3d t = Moved(truth, x);
    const Eigen::Vector3d e = Moved(estimated, x) - t;
    const Eigen::Vector3d ray =
      view.IsParallel() ? view.RayDirection() : Eigen::Vector3d((t - view.Source()).normalized());
    sum += (e - e.dot(ray) * ray).norm();
  }
  return points.empty() ? 0.0 : sum / static_cast<double>(points.size());
}

namespace
{

nlohmann::ordered_json
MatrixJson(const Eigen::Matrix4d & m)
{
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int r = 0; r < 4; ++r)
  {
    rows.push_back({ m(r, 0), m(r, 1), m(r, 2), m(r, 3) });
  }
  return rows;
}

} // namespace

nlohmann::ordered_json
PoseToJson(const PoseRegistrationResult & result)
{
  nlohmann::ordered_json j;
  j["format"] = "vesseldrr-pose/1";
  j["matrix"] = MatrixJson(result.matrix);
  j["transform"] = result.transform;
  j["centre_mm"] = { result.centre.x(), result.centre.y(), result.centre.z() };
  nlohmann::ordered_json parameters;
  for (std::size_t k = 0; k < result.parameters.size(); ++k)
  {
    parameters[result.parameterNames.at(k)] = result.parameters[k];
  }
  j["parameters"] = parameters;
  const double s = SimilarityScale(result.matrix);
  const Eigen::AngleAxisd turn(Eigen::Matrix3d(result.matrix.topLeftCorner<3, 3>() / s));
  j["rotation_deg"] = turn.angle() * 180.0 / 3.14159265358979323846;
  j["scale"] = s;
  return j;
}

nlohmann::ordered_json
RegistrationReportToJson(const PoseRegistrationResult & result, const PoseRegistrationOptions & options)
{
  nlohmann::ordered_json j;
  j["format"] = "vesseldrr-registration-report/1";
  j["transform"] = result.transform;
  j["points"] = result.points;
  j["point_step_mm"] = options.pointStepMm;
  nlohmann::ordered_json searched; // null without a search
  if (options.searchMm > 0)
  {
    searched = { result.searchTranslation.x(), result.searchTranslation.y(), result.searchTranslation.z() };
  }
  j["search"] = { { "range_mm", options.searchMm },
                  { "step_mm", options.searchStepMm },
                  { "translation_mm", searched } };
  j["starts"] = nlohmann::ordered_json::array();
  for (const auto & start : result.startValues)
  {
    j["starts"].push_back({ { "search_value", start[0] }, { "final_value", start[1] } });
  }
  j["initial_value"] = result.initialValue;
  j["final_value"] = result.finalValue;
  j["levels"] = nlohmann::ordered_json::array();
  for (const PoseRegistrationLevelReport & level : result.levels)
  {
    j["levels"].push_back({ { "factor", level.level.factor },
                            { "robust_width_px", level.level.robustWidthPixels },
                            { "first_step_mm", level.level.stepMm },
                            { "iterations", level.values.size() },
                            { "stop", level.stop },
                            { "values", level.values } });
  }
  nlohmann::ordered_json image; // null where there was no image stage
  if (result.imageRenders > 0)
  {
    image = { { "factor", result.imageFactor },          { "blur_px", result.imageBlur },
              { "response", result.imageResponse },      { "initial_value", result.imageInitialValue },
              { "final_value", result.imageFinalValue }, { "renders", result.imageRenders },
              { "seconds", result.imageSeconds } };
  }
  j["image"] = image;
  j["seconds"] = result.seconds;
  j["vessel_map_seconds"] = result.mapSeconds;
  return j;
}

Eigen::Matrix4d
ReadPoseMatrix(const std::string & file)
{
  const nlohmann::json j = ReadJsonFile(file);
  if (!j.is_object() || !j.contains("matrix"))
  {
    throw InputError(file, "matrix", "missing: expected a pose file (vdrr-register's pose.json)");
  }
  const nlohmann::json & rows = j["matrix"];
  Eigen::Matrix4d m;
  if (!rows.is_array() || rows.size() != 4)
  {
    throw InputError(file, "matrix", "expected 4 rows of 4 numbers");
  }
  for (int r = 0; r < 4; ++r)
  {
    if (!rows[r].is_array() || rows[r].size() != 4)
    {
      throw InputError(file, "matrix[" + std::to_string(r) + "]", "expected 4 numbers");
    }
    for (int c = 0; c < 4; ++c)
    {
      if (!rows[r][c].is_number() || !std::isfinite(rows[r][c].get<double>()))
      {
        throw InputError(
          file, "matrix[" + std::to_string(r) + "][" + std::to_string(c) + "]", "expected a finite number");
      }
      m(r, c) = rows[r][c].get<double>();
    }
  }
  try
  {
    SimilarityScale(m);
  }
  catch (const std::invalid_argument & e)
  {
    throw InputError(file, "matrix", e.what());
  }
  return m;
}

} // namespace vdrr
