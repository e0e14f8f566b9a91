#include "vdrrAorticReflux.h"

#include "vdrrContrastBolus.h"
#include "vdrrGeneralizedCylinder.h"
#include "vdrrGuidingCatheter.h"
#include "vdrrMaterials.h"

#include <array>
#include <stdexcept>

namespace vdrr
{

std::vector<SceneObject>
AorticReflux(const Scene & vessels, int rootCylinder, double fraction, double iodineMgPerMl)
{
  if (rootCylinder < 0)
  {
    throw std::invalid_argument("AorticReflux: no root cylinder " + std::to_string(rootCylinder));
  }
  std::vector<SceneObject> cloud;
  if (!(fraction > 0))
  {
    return cloud;
  }
  const std::shared_ptr<const Trajectory> root = MakeTrajectory(vessels.Cylinder(rootCylinder).trajectory);
  const AorticRootFrame aorta = AorticRoot(root->Evaluate(0), root->Derivative(0));
  // Along the ascending aorta, from the sinuses 10 mm below the root's centre (leaning toward the
  // ostium's sinus) to 45 mm above it.
  const std::vector<Eigen::Vector3d> axis { aorta.centre - 10 * aorta.ascending + 5 * aorta.across,
                                            aorta.centre + 4 * aorta.across,
                                            aorta.centre + 20 * aorta.ascending,
                                            aorta.centre + 45 * aorta.ascending };
  struct Layer
  {
    const char * suffix;
    double radius;        ///< mm at its widest
    double concentration; ///< of the injected
  };
  static const std::array<Layer, 3> layers { { { "_core", 5, 1.0 }, { "_middle", 8.5, 0.6 }, { "_outer", 12, 0.3 } } };
  for (const Layer & layer : layers)
  {
    SceneObject object;
    object.name = std::string(AorticRefluxName) + layer.suffix;
    object.material = ToString(Material::Iodine);
    object.mu = IodineMassThicknessPerMm * iodineMgPerMl * fraction * layer.concentration;
    CylinderSpec tube;
    tube.name = object.name;
    tube.trajectory.type = TrajectorySpec::Type::Centreline;
    tube.trajectory.points = axis;
    const double r = layer.radius;
    // Tear-shaped: narrow in the sinus's floor, widest beside the ostium, thinning upward.
    tube.radius =
      RadiusProfile({ { 0, 0.35 * r }, { 0.2, r }, { 0.45, 0.85 * r }, { 1, 0.15 * r } }, ProfileParameter::Distance);
    object.cylinders.push_back(std::move(tube));
    cloud.push_back(std::move(object));
  }
  return cloud;
}

} // namespace vdrr
