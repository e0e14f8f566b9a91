#ifndef vdrrAngiogramTestViews_h
#define vdrrAngiogramTestViews_h

#include "vdrrAngiogramOptions.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrSceneJson.h"

#include <string>

namespace vdrr::test
{

/** Two clinical-looking views of the coronary tree on a small detector. */
inline ProjectionGeometry
CoronaryViews(unsigned pixels, double spacing)
{
  DetectorSpec detector;
  detector.size = { pixels, pixels };
  detector.spacing = Eigen::Vector2d(spacing, spacing);
  CArmAngles lao;
  lao.primaryDeg = 30;
  lao.secondaryDeg = 20;
  lao.sid = 1100;
  lao.sod = 750;
  CArmAngles rao = lao;
  rao.primaryDeg = -30;
  rao.secondaryDeg = -20;
  ProjectionGeometry geometry;
  geometry.AddView(ProjectionView::FromCArm("LAO30_CRA20", lao, detector));
  geometry.AddView(ProjectionView::FromCArm("RAO30_CAU20", rao, detector));
  return geometry;
}

/** Settings for a quick frame: no thorax, a 150 mm water slab for the patient. */
inline AngiogramSettings
WaterSlabSettings()
{
  AngiogramSettings settings;
  settings.imaging.anatomy = false;
  settings.imaging.waterSlabMm = 150;
  return settings;
}

/** The committed LCA tree (Data/Scenes/lca.scene.json). */
inline Scene
Coronaries()
{
  return ReadSceneFile(std::string(VDRR_DATA_DIR) + "/Scenes/lca.scene.json").scene;
}

} // namespace vdrr::test

#endif
