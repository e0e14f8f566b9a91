#ifndef vdrrProjectorTestScenes_h
#define vdrrProjectorTestScenes_h

// Small scenes and geometries shared by the projector tests.
#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"

#include "itkMultiThreaderBase.h"

#include <vector>

namespace vdrr::test
{

inline CylinderSpec
StraightCylinder(const std::string & name, const Eigen::Vector3d & a, const Eigen::Vector3d & b, double r0, double r1, double mu)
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

} // namespace vdrr::test

#endif
