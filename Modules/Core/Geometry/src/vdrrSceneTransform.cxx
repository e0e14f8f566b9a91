#include "vdrrSceneTransform.h"

#include "vdrrGeneralizedCylinder.h"

#include <stdexcept>

namespace vdrr
{

Scene
TranslatedScene(const Scene & scene, const Eigen::Vector3d & offset)
{
  Scene moved = scene;
  for (SceneObject & object : moved.objects)
  {
    for (CylinderSpec & cylinder : object.cylinders)
    {
      TrajectorySpec & t = cylinder.trajectory;
      t.p0 += offset;
      t.p1 += offset;
      for (Eigen::Vector3d & p : t.points)
      {
        p += offset;
      }
    }
  }
  return moved;
}

Eigen::Vector3d
SceneCentre(const Scene & scene)
{
  if (scene.NumberOfCylinders() == 0)
  {
    throw std::invalid_argument("the scene has no cylinders to centre");
  }
  return CompiledScene(scene, SceneGeometryOptions()).Bounds().center();
}

} // namespace vdrr
