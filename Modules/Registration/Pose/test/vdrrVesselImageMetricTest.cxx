// The image stage of one-view registration: the tree rendered at a pose against the frame's
// vessels. Its value must be lowest at the true pose along the view's depth, which is what the
// centrelines barely tell, its coordinates along the view's axes must reproduce the transform's
// parameters, and the stage must take a one-view registration whose centrelines left the depth
// millimetres off to the true depth.
#include "vdrrVesselImageMetric.h"

#include "vdrrCleanRegistrationCase.h"
#include "vdrrPoseRegistration.h"

#include "itkEuler3DTransform.h"

#include <gtest/gtest.h>

TEST(VesselImageMetric, IsLowestAtTheTrueDepth)
{
  const vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(6, 1);
  const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
  auto transform = itk::Euler3DTransform<double>::New();
  auto metric = vdrr::VesselImageMetric::New();
  metric->SetTransform(transform);
  metric->SetTree(&start, c.answer);
  metric->AddView(c.views.View(0), c.frames[0], 2);
  metric->SetBlur(0.5);
  metric->Initialize();
  const double atTruth = metric->GetValue();
  EXPECT_GT(atTruth, 0);
  EXPECT_LT(atTruth, 0.1); // the rendered tree and the frame's vessels nearly alike
  // Along the ray from the source through the tree: 2 and 4 mm nearer and farther all correlate less.
  const Eigen::Vector3d ray = (-c.views.View(0).Source()).normalized();
  for (double depth : { -4.0, -2.0, 2.0, 4.0 })
  {
    itk::Euler3DTransform<double>::OutputVectorType offset;
    for (int k = 0; k < 3; ++k)
      offset[k] = depth * ray[k];
    transform->SetIdentity();
    transform->SetTranslation(offset);
    EXPECT_GT(metric->GetValue(), atTruth) << depth << " mm";
  }
  EXPECT_EQ(metric->GetNumberOfRenders(), 5u);
}

TEST(VesselImageMetric, CoordinatesAlongABasisGiveTheTransformsParameters)
{
  const vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(6, 1);
  const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
  auto transform = itk::Euler3DTransform<double>::New();
  auto metric = vdrr::VesselImageMetric::New();
  metric->SetTransform(transform);
  metric->SetParameterUnits({ 50, 50, 50, 1, 1, 1 }, false);
  metric->SetTree(&start, c.answer);
  metric->AddView(c.views.View(0), c.frames[0], 2);
  metric->Initialize();
  itk::OptimizerParameters<double> origin(6);
  for (unsigned k = 0; k < 6; ++k)
    origin[k] = 0.01 * (k + 1);
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(6, 2);
  basis(0, 0) = 0.5;
  basis(5, 1) = -2;
  metric->SetBasis(origin, basis);
  EXPECT_EQ(metric->GetNumberOfParameters(), 2u);
  itk::OptimizerParameters<double> q(2);
  q[0] = 0.2;
  q[1] = 3;
  metric->SetParameters(q);
  const auto & p = transform->GetParameters();
  EXPECT_DOUBLE_EQ(p[0], 0.01 + 0.1);
  EXPECT_DOUBLE_EQ(p[5], 0.06 - 6);
  EXPECT_DOUBLE_EQ(p[2], 0.03);
  EXPECT_EQ(metric->GetParameters(), q);
  // Back to the transform's own parameters, in mm of motion (units).
  metric->SetBasis({}, {});
  EXPECT_EQ(metric->GetNumberOfParameters(), 6u);
  EXPECT_DOUBLE_EQ(metric->GetParameters()[0], p[0] * 50);
}

TEST(VesselImageMetric, TheImageStageFindsTheDepthOneViewsCentrelinesMiss)
{
  // Case 6 (an LCA seen from RAO 9 / CAU 7): the centrelines alone leave its depth about 2.5 mm off.
  const vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(6, 1);
  const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  vdrr::SampleCentrelinePoints(start, 1.0, points, weights);
  vdrr::PoseRegistrationOptions centrelinesOnly;
  centrelinesOnly.imageIterations = 0;
  const auto without = vdrr::RegisterPose(start, c.views, c.frames, { "frame.png" }, centrelinesOnly);
  const auto with = vdrr::RegisterPose(start, c.views, c.frames, { "frame.png" });
  const double errorWithout = vdrr::MeanPointDistance(points, without.matrix, c.answer);
  const double errorWith = vdrr::MeanPointDistance(points, with.matrix, c.answer);
  EXPECT_EQ(without.imageRenders, 0u);
  EXPECT_GT(with.imageRenders, 0u);
  EXPECT_LE(with.imageFinalValue, with.imageInitialValue);
  EXPECT_LT(errorWith, 1.0);
  EXPECT_LT(errorWith, errorWithout);
}
