#ifndef vdrrProjectorTestScenes_h
#define vdrrProjectorTestScenes_h

// Small scenes and geometries shared by the projector tests.
#include "vdrrExactProjector.h"
#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionErrors.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"

#include "itkMultiThreaderBase.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace vdrr::test
{

inline CylinderSpec
StraightCylinder(const std::string & name,
                 const Eigen::Vector3d & a,
                 const Eigen::Vector3d & b,
                 double r0,
                 double r1,
                 double mu)
{
  CylinderSpec c;
  c.name = name;
  c.mu = mu;
  c.trajectory.type = TrajectorySpec::Type::Hermite;
  c.trajectory.p0 = a;
  c.trajectory.p1 = b;
  c.trajectory.t0 = b - a;
  c.trajectory.t1 = b - a;
  c.radius = RadiusProfile({ { 0.0, r0 }, { 1.0, r1 } }, ProfileParameter::Distance);
  return c;
}

inline Scene
OneObject(std::vector<CylinderSpec> cylinders, std::optional<CsgExpression> expression = {})
{
  Scene scene;
  SceneObject object;
  object.name = "object";
  object.cylinders = std::move(cylinders);
  object.expression = std::move(expression);
  scene.objects.push_back(object);
  return scene;
}

/** A trunk along x and two branches starting inside it: a union where exactly-once matters. */
inline Scene
BranchingUnion()
{
  return OneObject({ StraightCylinder("trunk", { -20, 0, 0 }, { 20, 0, 0 }, 3, 2.5, 0.02),
                     StraightCylinder("upper", { 0, 0, 0 }, { 15, 2, 14 }, 2, 1.5, 0.03),
                     StraightCylinder("lower", { 5, 1, 0 }, { 20, -3, -12 }, 1.8, 1.2, 0.04) });
}

/** A PA C-arm view with an odd detector, so that the central column's rays lie in the plane x = 0. */
inline ProjectionView
PAView(unsigned columns, unsigned rows, double spacing, double sid = 1200, double sod = 800)
{
  DetectorSpec detector;
  detector.size = { columns, rows };
  detector.spacing = Eigen::Vector2d(spacing, spacing);
  CArmAngles angles;
  angles.sid = sid;
  angles.sod = sod;
  return ProjectionView::FromCArm("PA", angles, detector);
}

/** Run a projector directly (no ITK pipeline) with the given number of work units. */
inline std::vector<float>
Render(Projector & projector, const CompiledScene & scene, const ProjectionGeometry & geometry, unsigned workUnits)
{
  const auto & d = geometry.View(0).Detector();
  std::vector<float> image(static_cast<std::size_t>(d.size[0]) * d.size[1] * geometry.NumberOfViews(), 0.0f);
  auto threader = itk::MultiThreaderBase::New();
  threader->SetMaximumNumberOfThreads(std::max(workUnits, threader->GetMaximumNumberOfThreads()));
  threader->SetNumberOfWorkUnits(workUnits);
  ProjectionTarget target;
  target.lineIntegrals = image.data();
  target.threader = threader;
  projector.Project(scene, geometry, target);
  return image;
}

/** How a projector's line integrals compare with the closed form on a side-on cylinder. */
struct SideOnError
{
  double meanRelative = 0;
  double maxRelative = 0;
  int pixels = 0;
};

/** Section options with chord length d. */
inline SceneGeometryOptions
Sections(double d)
{
  SceneGeometryOptions o;
  o.sectionLength = d;
  return o;
}

/** A straight cylinder (r = 2 mm, μ = 0.02, length 2·halfLength) seen side-on. The axis is oblique
 * to the lattice (and voxel grid), as a vessel is: a ray parallel to a lattice axis meets each
 * lattice line at one offset, so a sampler's quadrature error would not average out along it.
 * Source 800 mm from the axis, detector (31 × 101 pixels of 0.06 mm) 1200 mm from the source; its
 * column 15 (u = 0) lies in the plane through the source perpendicular to the axis. */
struct SideOnCylinder
{
  double r = 2.0;
  double mu = 0.02;
  Eigen::Vector3d centre { 0.3, -0.2, 0.1 };
  Eigen::Vector3d axis = Eigen::Vector3d(1, 0.37, 0.23).normalized();
  Eigen::Vector3d source;
  CompiledScene scene;
  ProjectionView view;

  explicit SideOnCylinder(double halfLength)
    : source(centre + 800 * axis.cross(Eigen::Vector3d(0.2, 0.1, 1)).normalized())
    , scene(OneObject({ StraightCylinder("c", centre - halfLength * axis, centre + halfLength * axis, r, r, mu) }),
            Sections(0.5))
  {
    const Eigen::Vector3d toSource = (source - centre).normalized();
    const Eigen::Vector3d vAxis = toSource.cross(axis);
    DetectorSpec detector;
    detector.size = { 31, 101 };
    detector.spacing = Eigen::Vector2d(0.06, 0.06);
    const Eigen::Vector3d detectorCentre = source - 1200 * toSource;
    view = ProjectionView::FromExplicit(
      "side-on", source, detectorCentre - 15 * 0.06 * axis - 50 * 0.06 * vAxis, axis, vAxis, detector);
  }
};

/** The side-on cylinder's central column against 2μ√(r² − b²) (its rays are perpendicular to the
 * axis). Pixels whose ray passes within `band` of the silhouette are left out, where every sampling
 * method blurs the edge by construction. */
inline SideOnError
SideOnCylinderError(Projector & projector, double band, double halfLength)
{
  const SideOnCylinder c(halfLength);
  const double r = c.r;
  const double mu = c.mu;
  const Eigen::Vector3d & centre = c.centre;
  const Eigen::Vector3d & source = c.source;
  const ProjectionView & view = c.view;
  const ProjectionGeometry geometry({ view });
  const std::vector<float> image = Render(projector, c.scene, geometry, 2);
  SideOnError e;
  for (unsigned j = 0; j < 101; ++j)
  {
    const Eigen::Vector3d direction = (view.PixelCentre(15, j) - source).normalized();
    const double b = (centre - source - (centre - source).dot(direction) * direction).norm();
    if (b > r - band)
    {
      continue;
    }
    const double exact = 2 * mu * std::sqrt(r * r - b * b);
    const double relative = std::abs(image[j * 31 + 15] - exact) / exact;
    e.meanRelative += relative;
    e.maxRelative = std::max(e.maxRelative, relative);
    ++e.pixels;
  }
  e.meanRelative /= e.pixels;
  return e;
}

/** A 1×1 detector whose only pixel centre is `end`: the view's one ray runs from `source` to `end`. */
inline ProjectionView
RayView(const Eigen::Vector3d & source, const Eigen::Vector3d & end)
{
  const Eigen::Vector3d d = (end - source).normalized();
  Eigen::Index least = 0;
  d.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d u = d.cross(Eigen::Vector3d::Unit(least)).normalized();
  const Eigen::Vector3d v = d.cross(u);
  DetectorSpec detector;
  detector.size = { 1, 1 };
  detector.spacing = Eigen::Vector2d(1, 1);
  return ProjectionView::FromExplicit("ray", source, end, u, v, detector);
}

struct Ray
{
  Eigen::Vector3d source, end;
};

/** Relative L1 distance Σ|a − b| / Σ|b| of two images, as the benchmarks measure it. */
inline double
RelativeL1(const std::vector<float> & a, const std::vector<float> & b)
{
  return CompareProjections(a.data(), b.data(), a.size(), 1, 1).relativeL1;
}

/** Line integrals along the given rays, by the exact projector (one 1×1 view per ray). */
inline std::vector<double>
Integrals(const CompiledScene & scene, const std::vector<Ray> & rays, unsigned workUnits = 2)
{
  std::vector<ProjectionView> views;
  for (const Ray & r : rays)
  {
    views.push_back(RayView(r.source, r.end));
  }
  auto projector = ExactProjector::New();
  const std::vector<float> image = Render(*projector, scene, ProjectionGeometry(views), workUnits);
  return std::vector<double>(image.begin(), image.end());
}

/** A ray along direction d through point x, from 800 mm before x to 400 mm after it. */
inline Ray
Through(const Eigen::Vector3d & x, const Eigen::Vector3d & d)
{
  const Eigen::Vector3d u = d.normalized();
  return { x - 800 * u, x + 400 * u };
}

/** |a − b| <= tol·|b|, with an absolute floor for values near zero. */
inline ::testing::AssertionResult
Near(double actual, double expected, double relative, double absolute = 1e-12)
{
  const double error = std::abs(actual - expected);
  if (error <= relative * std::abs(expected) + absolute)
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "got " << actual << ", expected " << expected << " (relative error "
                                       << error / std::abs(expected) << ")";
}

} // namespace vdrr::test

#endif
