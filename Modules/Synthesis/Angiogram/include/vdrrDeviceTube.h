#ifndef vdrrDeviceTube_h
#define vdrrDeviceTube_h

// What every device (the guiding catheter, the guidewire) is made of on the material seam: one
// scene object of one material, one centreline tube of constant radius.

#include "vdrrMaterials.h"
#include "vdrrScene.h"

#include <string>
#include <utility>
#include <vector>

namespace vdrr
{

/** μ per mm of a metal filling `fraction` of a device's volume (0.1 × fraction × its density):
 * the object's line integral is then the metal's mass thickness in g/cm². */
inline double
MetalMassThicknessPerMm(Material metal, double fraction)
{
  return 0.1 * fraction * NominalDensity(metal);
}

/** An object `name` of `material` with μ `mu` per mm, holding one cylinder `name` along `points`
 * (a centreline) of constant `radius` mm. */
inline SceneObject
DeviceTube(const std::string & name, Material material, double mu, std::vector<Eigen::Vector3d> points, double radius)
{
  SceneObject object;
  object.name = name;
  object.material = ToString(material);
  object.mu = mu;
  CylinderSpec tube;
  tube.name = name;
  tube.trajectory.type = TrajectorySpec::Type::Centreline;
  tube.trajectory.points = std::move(points);
  tube.radius = RadiusProfile(radius);
  object.cylinders.push_back(std::move(tube));
  return object;
}

} // namespace vdrr

#endif
