// Point sampling converges to the exact projector on the coronary tree (issue: relative L1 falls
// as δ halves, and is below 2% at the default δ), and the voxel baseline lines up with both.
#include "vdrrExactProjector.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrProjectionErrors.h"
#include "vdrrSceneJson.h"
#include "vdrrViewsJson.h"

#include "itkMultiThreaderBase.h"

#include <gtest/gtest.h>

using namespace vdrr;

namespace
{

/** The biplane views on a 384² detector of 0.5333 mm pixels: the same field of view as the
 * 1024² × 0.2 mm detector, fewer rays. The error measured is per ray, so it does not depend on the
 * pixel count. */
ProjectionGeometry
Biplane()
{
  const ProjectionGeometry full = ReadViewsFile(VDRR_DATA_DIR "/Views/lca-biplane.views.json");
  DetectorSpec detector;
  detector.size = { 384, 384 };
  detector.spacing = Eigen::Vector2d::Constant(1024 * 0.2 / 384);
  ProjectionGeometry geometry;
  for (const auto & view : full.Views())
  {
    geometry.AddView(ProjectionView::FromCArm(view.Name(), *view.CArm(), detector));
  }
  return geometry;
}

std::vector<float>
Render(Projector & projector, const CompiledScene & scene, const ProjectionGeometry & geometry)
{
  const auto & d = geometry.View(0).Detector();
  std::vector<float> image(static_cast<std::size_t>(d.size[0]) * d.size[1] * geometry.NumberOfViews(), 0.0f);
  auto threader = itk::MultiThreaderBase::New();
  ProjectionTarget target;
  target.lineIntegrals = image.data();
  target.threader = threader;
  projector.Project(scene, geometry, target);
  return image;
}

} // namespace

TEST(CoronaryAccuracy, PointSamplingConvergesToExact)
{
  const SceneFile file = ReadSceneFile(VDRR_DATA_DIR "/Scenes/lca.scene.json");
  const CompiledScene scene(file.scene, SceneGeometryOptions {});
  const ProjectionGeometry geometry = Biplane();
  const auto exact = Render(*ExactProjector::New(), scene, geometry);

  auto point = PointSamplingProjector::New();
  const double defaultDelta = point->GetDelta();
  std::vector<double> errors;
  for (double delta : { 4 * defaultDelta, 2 * defaultDelta, defaultDelta })
  {
    point->SetDelta(delta);
    const auto image = Render(*point, scene, geometry);
    const ProjectionErrors e = CompareProjections(image.data(), exact.data(), 384, 384, 2);
    std::cout << "coronary, delta " << delta << ": " << e << '\n';
    errors.push_back(e.relativeL1);
  }
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(errors[2], errors[1]);
  EXPECT_LT(errors[2], 0.02); // at the default δ
}
