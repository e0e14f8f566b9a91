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
PoseRegistrationOptions::SearchRangeDeg()
{
  return ValueRange::Closed(0, 90);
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
  RequireInRange("search_deg", searchDeg, SearchRangeDeg(), "a search range", "degrees");
  RequireInRange("search_tilt_deg", searchTiltDeg, SearchRangeDeg(), "a search range", "degrees");
  RequireInRange("point_step_mm", pointStepMm, PointStepMm(), "a point spacing", "mm");
  RequireInRange("image_iterations", imageIterations, ValueRange::Closed(0, 1000).Integers(), "a count");
  RequireInRange("image_starts", imageStarts, ValueRange::Closed(1, 64).Integers(), "a count");
  RequireInRange("image_separation_mm", imageSeparationMm, ValueRange::Closed(0, 1000), "a distance", "mm");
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

/** The `count` lowest local minima (no lower value among the 26 neighbours) of a grid of
 * side[0] × side[1] × side[2] values (the first index fastest), with their indices. */
std::vector<std::pair<double, std::array<int, 3>>>
GridMinima(const std::vector<double> & grid, const std::array<int, 3> & side, unsigned count)
{
  std::vector<std::pair<double, std::array<int, 3>>> minima;
  const auto index = [&](int x, int y, int z) { return (z * side[1] + y) * side[0] + x; };
  for (int z = 0; z < side[2]; ++z)
  {
    for (int y = 0; y < side[1]; ++y)
    {
      for (int x = 0; x < side[0]; ++x)
      {
        const double value = grid[static_cast<std::size_t>(index(x, y, z))];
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
              if ((dx || dy || dz) && nx >= 0 && ny >= 0 && nz >= 0 && nx < side[0] && ny < side[1] && nz < side[2])
              {
                // Ties go to the earlier point, so a flat valley gives one minimum.
                const double other = grid[static_cast<std::size_t>(index(nx, ny, nz))];
                lowest = other > value || (other == value && index(nx, ny, nz) > index(x, y, z));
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

/** Coordinates along a view's axes at the metric's present pose (its Euler3DTransform's
 * parameters per unit of each, for PoseMetricBase::SetBasis): rotations about, and translations
 * along, the directions across the view's ray twice and its ray through the tree's centre (in that
 * order), rotations in mm of point motion (L·θ). In them one view's depth, which its projection
 * barely shows (it only scales it, by about 0.13% a millimetre), is one coordinate instead of a
 * narrow diagonal valley of the transform's own parameters. */
Eigen::MatrixXd
ViewAxesBasis(const PoseMetricBase & metric, double L, const Eigen::Vector3d & treeCentre, const ProjectionView & view)
{
  using ParametersType = itk::OptimizerParameters<double>;
  const auto & euler = dynamic_cast<const itk::Euler3DTransform<double> &>(*metric.GetTransform());
  const ParametersType p0 = euler.GetParameters();
  const Eigen::Matrix4d pose = metric.TransformMatrix();
  const Eigen::Matrix3d r0 = pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d ray = (Moved(pose, treeCentre) - view.Source()).normalized();
  const Eigen::Vector3d across = (view.UAxis() - view.UAxis().dot(ray) * ray).normalized();
  const std::array<Eigen::Vector3d, 3> axes { across, ray.cross(across), ray };
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(p0.Size(), 6);
  auto turned = itk::Euler3DTransform<double>::New();
  turned->SetCenter(euler.GetCenter());
  turned->SetParameters(p0);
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
  return basis;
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

/** AmoebaOptimizerv4 from the metric's parameters, then restarted from the best point found with a
 * simplex half the size of the last and of the other sign, until a restart neither lowers the
 * value by 1e-8 nor moves by 1e-4, or `iterations` evaluations are spent. (The optimiser's own
 * restarts draw each sign from rand(), which made a registration depend on whatever the process
 * had drawn before.) Leaves the metric at the best point. */
void
Polish(PoseMetricBase & metric, unsigned iterations)
{
  using ParametersType = itk::OptimizerParameters<double>;
  const double parameterTolerance = 1e-4;
  const double valueTolerance = 1e-8;
  ParametersType best = metric.GetParameters();
  double bestValue = metric.GetValue();
  double size = 0.3; // mm of point motion along every parameter
  unsigned spent = 0;
  for (unsigned restart = 0; spent < iterations; ++restart)
  {
    ParametersType start = best;
    metric.SetParameters(start);
    auto amoeba = itk::AmoebaOptimizerv4::New();
    amoeba->SetMetric(&metric);
    ParametersType delta(metric.GetNumberOfParameters());
    delta.Fill(restart % 2 == 0 ? size : -size);
    amoeba->SetInitialSimplexDelta(delta);
    amoeba->SetParametersConvergenceTolerance(parameterTolerance);
    amoeba->SetFunctionConvergenceTolerance(valueTolerance);
    amoeba->SetNumberOfIterations(iterations - spent);
    amoeba->SetOptimizeWithRestarts(false);
    amoeba->StartOptimization();
    spent += std::max<unsigned>(1, static_cast<unsigned>(amoeba->GetCurrentIteration()));
    const ParametersType found = metric.GetParameters();
    const double value = metric.GetValue();
    double moved = 0;
    for (unsigned k = 0; k < found.Size(); ++k)
    {
      moved = std::max(moved, std::abs(found[k] - best[k]));
    }
    const bool converged = restart > 0 && std::abs(bestValue - value) < valueTolerance && moved < parameterTolerance;
    if (value < bestValue)
    {
      bestValue = value;
      best = found;
    }
    if (converged)
    {
      break;
    }
    size *= 0.5;
  }
  metric.SetParameters(best);
}

/** What RefineByImage found. */
struct ImageStage
{
  double initialValue = 0, finalValue = 0, blur = 0, response = 1;
};

/** The model's blur and response that look most like the frames at the transform's pose (how
 * blurred the frame is, and how its grey levels answer the attenuation, as the rendered tree must
 * be to look like it: a sharper model than the frame rewards a larger magnification, which widens
 * its vessels), set on the metric; with the value there. */
ImageStage
ChooseImageModel(VesselImageMetric & image)
{
  ImageStage stage;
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
  return stage;
}

/** The image stage from the transform's pose (VesselImageMetric, one view, its model chosen; `stage`
 * holds the model and the value at the pose): the view's depth every millimetre up to ±10 mm, then
 * Powell's method in coordinates along the view's axes. Leaves the transform at the pose found. */
ImageStage
RefineByImage(VesselImageMetric & image,
              double L,
              const Eigen::Vector3d & treeCentre,
              const ProjectionView & view,
              unsigned iterations,
              ImageStage stage)
{
  using ParametersType = itk::OptimizerParameters<double>;
  // The optimiser's coordinates: along the view's axes, its depth one of them.
  const ParametersType p0 = image.GetTransform()->GetParameters();
  const Eigen::MatrixXd basis = ViewAxesBasis(image, L, treeCentre, view);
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
  // Unit scales for every optimiser: its parameters are already in mm of point motion (a basis
  // along a view's axes has as many coordinates as the Euler transform has parameters).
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

  // Where the descents start: the exhaustive search's best local minima (a tree can fit a
  // neighbouring vessel, or the catheter, nearly as well as its own), or the initial pose alone
  // without a search. Several views: over the translation (parameters 3–5) on a grid. One view
  // (from a point source, without a scale): in coordinates along its axes (ViewAxesBasis), over the
  // two translations across its ray and the turn about it (steps of as many mm of point motion, up
  // to ±searchDeg), for each of 5 × 5 tilts about the two axes across the ray (up to ±searchTiltDeg):
  // a tilt changes how the tree is foreshortened, and an untilted grid missed the true pose in 4 of
  // 50 held-out cases. Its depth is not searched: moved along the ray, the tree's projection only
  // shrinks or grows a little, and a smaller projection lies near more of the frame's vessels and
  // edges at a coarse level's wide kernel.
  const ParametersType initialParameters = transform->GetParameters();
  std::vector<std::pair<double, ParametersType>> starts;
  if (options.searchMm > 0 && options.searchStepMm > 0)
  {
    useLevel(0, true);
    const bool viewAxes = frames.size() == 1 && !options.scale && !views.View(0).IsParallel();
    if (viewAxes)
    {
      metric->SetBasis(initialParameters, ViewAxesBasis(*metric, L, result.centre, views.View(0)));
    }
    const Eigen::Vector3d centreAtStart = Moved(metric->TransformMatrix(), result.centre);
    const auto n = static_cast<int>(std::floor(options.searchMm / options.searchStepMm));
    const auto turns = static_cast<int>(std::floor(L * options.searchDeg * M_PI / 180 / options.searchStepMm));
    // The grid's axes (the first fastest): parameters 3, 4 and 5, or 3, 4 and 2 along the view.
    const std::array<unsigned, 3> axes =
      viewAxes ? std::array<unsigned, 3> { 3, 4, 2 } : std::array<unsigned, 3> { 3, 4, 5 };
    const std::array<int, 3> half { n, n, viewAxes ? turns : n };
    const std::array<int, 3> side { 2 * half[0] + 1, 2 * half[1] + 1, 2 * half[2] + 1 };
    const int tilts = viewAxes && options.searchTiltDeg > 0 ? 2 : 0;
    const double tiltMm = L * 0.5 * options.searchTiltDeg * M_PI / 180;
    // Each tilt's grid: steps along its three axes, the others left at the tilt.
    itk::ExhaustiveOptimizerv4<double>::StepsType steps(metric->GetNumberOfParameters());
    steps.Fill(0);
    for (int k = 0; k < 3; ++k)
    {
      steps[axes[k]] = static_cast<itk::SizeValueType>(half[k]);
    }
    const ParametersType centre = metric->GetParameters();
    std::vector<std::pair<double, ParametersType>> minima;
    for (int a = -tilts; a <= tilts; ++a)
    {
      for (int b = -tilts; b <= tilts; ++b)
      {
        ParametersType origin = centre;
        if (tilts > 0)
        {
          origin[0] += a * tiltMm;
          origin[1] += b * tiltMm;
        }
        metric->SetParameters(origin);
        auto search = itk::ExhaustiveOptimizerv4<double>::New();
        search->SetMetric(metric);
        search->SetNumberOfSteps(steps);
        search->SetStepLength(options.searchStepMm);
        search->SetScales(scales);
        std::vector<double> grid(static_cast<std::size_t>(side[0]) * side[1] * side[2], 1.0);
        auto recorder = IterationObserver::New();
        recorder->onIteration = [&](const itk::Object &)
        {
          const auto & index = search->GetCurrentIndex();
          grid[static_cast<std::size_t>((index[axes[2]] * side[1] + index[axes[1]]) * side[0] + index[axes[0]])] =
            search->GetCurrentValue();
        };
        search->AddObserver(itk::IterationEvent(), recorder);
        search->StartOptimization();
        for (const auto & [value, index] : GridMinima(grid, side, options.searchStarts))
        {
          ParametersType position = origin;
          for (int k = 0; k < 3; ++k)
          {
            position[axes[k]] += (index[k] - half[k]) * options.searchStepMm;
          }
          metric->SetParameters(position);
          minima.emplace_back(value, transform->GetParameters());
        }
      }
    }
    metric->SetBasis({}, {});
    // The best of every tilt's minima (stable: equal values keep the tilts' order).
    std::stable_sort(minima.begin(), minima.end(), [](const auto & x, const auto & y) { return x.first < y.first; });
    if (minima.size() > options.searchStarts)
    {
      minima.resize(options.searchStarts);
    }
    starts = minima;
    // (A grid always has a lowest point, so there is a first start.)
    transform->SetParameters(starts.front().second);
    result.searchTranslation = Moved(metric->TransformMatrix(), result.centre) - centreAtStart;
    transform->SetParameters(initialParameters);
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
      Polish(*metric, options.polishIterations);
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
    // How much worse than the winner's end another candidate may start and still be refined.
    const double imageScreenMargin = 0.05;
    // The winner first, then the next best descents that lie elsewhere: more than
    // imageSeparationMm (mean point distance) from every candidate before them. Near ones would
    // only let the stage choose among depths that the frame tells apart no better than the
    // centrelines did; distant ones are the other vessels a tree can be laid on.
    const auto poseOf = [&](const ParametersType & parameters)
    {
      transform->SetParameters(parameters);
      return metric->TransformMatrix();
    };
    std::vector<const Descent *> candidates;
    std::vector<Eigen::Matrix4d> candidatePoses;
    const auto consider = [&](const Descent & d)
    {
      const Eigen::Matrix4d pose = poseOf(d.parameters);
      for (const Eigen::Matrix4d & other : candidatePoses)
      {
        if (MeanPointDistance(points, pose, other) <= options.imageSeparationMm)
        {
          return;
        }
      }
      candidates.push_back(&d);
      candidatePoses.push_back(pose);
    };
    for (const Descent & d : descended)
    {
      if (d.value == bestValue && d.parameters == bestParameters)
      {
        consider(d);
      }
    }
    for (const Descent & d : descended)
    {
      if (d.value <= centrelineBound && candidates.size() < options.imageStarts)
      {
        consider(d);
      }
    }
    double bestImage = std::numeric_limits<double>::infinity();
    ImageStage model;
    for (std::size_t k = 0; k < candidates.size(); ++k)
    {
      image->SetBasis({}, {});
      transform->SetParameters(candidates[k]->parameters);
      // The model is the frames', chosen at the winner's pose; another candidate is refined only
      // if it already correlates about as well where it starts as the winner ended.
      ImageStage start = model;
      if (k == 0)
      {
        model = ChooseImageModel(*image);
        start = model;
      }
      else
      {
        start.initialValue = image->GetValue();
        if (!(start.initialValue < bestImage + imageScreenMargin))
        {
          continue;
        }
      }
      const ImageStage stage = RefineByImage(*image, L, result.centre, views.View(0), options.imageIterations, start);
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
                  { "range_deg", options.searchDeg },
                  { "tilt_deg", options.searchTiltDeg },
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
