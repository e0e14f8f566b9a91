#include "vdrrCentrelineDistanceMetric.h"

#include "itkEuler3DTransform.h"
#include "itkSimilarity3DTransform.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

/** A frame of two dark crossing curves. */
cv::Mat
CurvesFrame()
{
  cv::Mat frame(256, 256, CV_8U);
  for (int r = 0; r < frame.rows; ++r)
  {
    for (int c = 0; c < frame.cols; ++c)
    {
      const double a = c - (100 + 0.002 * (r - 128) * (r - 128));
      const double b = r - (90 + 0.3 * c);
      const double dark = 110 * std::exp(-a * a / 12) + 90 * std::exp(-b * b / 8);
      frame.at<unsigned char>(r, c) = static_cast<unsigned char>(std::lround(std::max(20.0, 210 - dark)));
    }
  }
  return frame;
}

/** The C-arm view that sees CurvesFrame: its detector is the frame's size. */
vdrr::ProjectionView
CurvesView()
{
  return vdrr::ProjectionView::FromCArm(
    "AP", vdrr::CArmAngles { 10, -5, 1000, 750 }, vdrr::DetectorSpec { { { 256, 256 } }, Eigen::Vector2d(0.6, 0.6) });
}

/** 60 points along a wavy line through the view's field, with unequal weights. */
void
CurvePoints(std::vector<Eigen::Vector3d> & points, std::vector<double> & weights)
{
  for (int k = 0; k < 60; ++k)
  {
    points.emplace_back(-20 + 0.7 * k, 5 * std::sin(0.1 * k), -30 + k);
    weights.push_back(1.0 + 0.01 * k);
  }
}

} // namespace

// The analytic derivative is the negative gradient of the value (ITK v4's convention), for both
// transforms, at the bilinear (coarse) and the sub-pixel (finest) maps.
TEST(CentrelineDistanceMetric, DerivativeIsTheNegativeGradientOfTheValue)
{
  const vdrr::ProjectionView view = CurvesView();
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  CurvePoints(points, weights);
  for (const unsigned factor : { 1u, 2u })
  {
    for (const bool similarity : { false, true })
    {
      for (const bool mm : { false, true })
      {
        auto metric = vdrr::CentrelineDistanceMetric::New();
        itk::Transform<double, 3, 3>::Pointer transform;
        if (similarity)
        {
          transform = itk::Similarity3DTransform<double>::New();
        }
        else
        {
          transform = itk::Euler3DTransform<double>::New();
        }
        auto parameters = transform->GetParameters();
        parameters[0] = 0.02;
        parameters[1] = -0.03;
        parameters[3] = 1.5;
        parameters[5] = -2.0;
        transform->SetParameters(parameters);
        metric->SetTransform(transform);
        if (mm)
        {
          // Parameters in mm of point motion, as RegisterPose sets them.
          std::vector<double> units(transform->GetNumberOfParameters(), 1.0);
          units[0] = units[1] = units[2] = 35;
          metric->SetParameterUnits(units, similarity);
        }
        metric->SetPoints(points, weights);
        metric->AddView(view.ProjectionMatrix(), std::make_shared<vdrr::VesselDistanceMap>(CurvesFrame(), factor));
        metric->SetRobustWidth(12);
        metric->Initialize();
        const auto start = metric->GetParameters();
        vdrr::CentrelineDistanceMetric::DerivativeType derivative;
        double value = 0;
        metric->GetValueAndDerivative(value, derivative);
        EXPECT_GT(value, 0);
        EXPECT_LT(value, 1);
        const double steps[] = { 1e-5, 1e-5, 1e-5, 1e-4, 1e-4, 1e-4, 1e-5 };
        for (unsigned k = 0; k < transform->GetNumberOfParameters(); ++k)
        {
          auto p = start;
          const double step = steps[k] * (mm && k < 3 ? 35 : 1);
          p[k] += step;
          metric->SetParameters(p);
          const double up = metric->GetValue();
          p[k] -= 2 * step;
          metric->SetParameters(p);
          const double down = metric->GetValue();
          p[k] += step;
          metric->SetParameters(p);
          const double numeric = (up - down) / (2 * step);
          EXPECT_NEAR(-derivative[k], numeric, 1e-3 * std::max(1.0, std::abs(numeric)))
            << "parameter " << k << ", factor " << factor << (similarity ? ", similarity" : ", euler")
            << (mm ? ", mm" : "");
        }
        if (mm)
        {
          // An update in the optimisers' units moves the transform's parameters by update / units
          // (twice that for a versor's components, which the transform takes as angles).
          auto update = derivative;
          update.Fill(0);
          update[3] = 2.0;
          update[0] = 0.35;
          const auto before = transform->GetParameters();
          metric->UpdateTransformParameters(update);
          EXPECT_NEAR(transform->GetParameters()[3] - before[3], 2.0, 1e-12);
          if (!similarity)
          {
            EXPECT_NEAR(transform->GetParameters()[0] - before[0], 0.01, 1e-12);
          }
          else
          {
            // A rotation of 0.02 rad about x: the versor's x component grows by about 0.01.
            EXPECT_NEAR(transform->GetParameters()[0] - before[0], 0.01, 2e-4);
          }
        }
      }
    }
  }
}

// Along a basis (PoseMetricBase::SetBasis: the one-view search's coordinates along the view's
// axes), the parameters are the coordinates, the transform's are origin + basis·q, the derivative
// is the value's negative gradient in the coordinates, and an update moves the coordinates.
TEST(CentrelineDistanceMetric, ABasisGivesCoordinatesAndTheirDerivative)
{
  const vdrr::ProjectionView view = CurvesView();
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  CurvePoints(points, weights);
  auto transform = itk::Euler3DTransform<double>::New();
  auto origin = transform->GetParameters();
  origin[0] = 0.02;
  origin[4] = 1.0;
  transform->SetParameters(origin);
  auto metric = vdrr::CentrelineDistanceMetric::New();
  metric->SetTransform(transform);
  metric->SetPoints(points, weights);
  metric->AddView(view.ProjectionMatrix(), std::make_shared<vdrr::VesselDistanceMap>(CurvesFrame(), 1));
  metric->SetRobustWidth(12);
  metric->Initialize();
  // Three coordinates: a turn about z (per 35 mm), a move along (1, 1, 0)/√2 and along z.
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(6, 3);
  basis(2, 0) = 1.0 / 35;
  basis(3, 1) = basis(4, 1) = std::sqrt(0.5);
  basis(5, 2) = 1.0;
  metric->SetBasis(origin, basis);
  ASSERT_EQ(metric->GetNumberOfParameters(), 3u);
  vdrr::CentrelineDistanceMetric::ParametersType q(3);
  q[0] = 0.7;
  q[1] = 2.0;
  q[2] = -1.5;
  metric->SetParameters(q);
  const auto p = transform->GetParameters();
  EXPECT_NEAR(p[0], 0.02, 1e-15);
  EXPECT_NEAR(p[2], 0.02, 1e-15);
  EXPECT_NEAR(p[3], std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p[4], 1.0 + std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p[5], -1.5, 1e-15);
  EXPECT_EQ(metric->GetParameters(), q);
  vdrr::CentrelineDistanceMetric::DerivativeType derivative;
  double value = 0;
  metric->GetValueAndDerivative(value, derivative);
  ASSERT_EQ(derivative.Size(), 3u);
  for (unsigned k = 0; k < 3; ++k)
  {
    auto r = q;
    r[k] += 1e-4;
    metric->SetParameters(r);
    const double up = metric->GetValue();
    r[k] -= 2e-4;
    metric->SetParameters(r);
    const double down = metric->GetValue();
    const double numeric = (up - down) / 2e-4;
    EXPECT_NEAR(-derivative[k], numeric, 1e-3 * std::max(1.0, std::abs(numeric))) << "coordinate " << k;
  }
  metric->SetParameters(q);
  vdrr::CentrelineDistanceMetric::DerivativeType update(3);
  update.Fill(0.0);
  update[2] = 0.5;
  metric->UpdateTransformParameters(update);
  EXPECT_NEAR(metric->GetParameters()[2], -1.0, 1e-15);
  EXPECT_NEAR(transform->GetParameters()[5], -1.0, 1e-15);
  // Without a basis again: the parameters in units, the transform where the basis left it.
  metric->SetBasis({}, {});
  EXPECT_EQ(metric->GetNumberOfParameters(), 6u);
  EXPECT_NEAR(metric->GetParameters()[5], -1.0, 1e-15);
}
