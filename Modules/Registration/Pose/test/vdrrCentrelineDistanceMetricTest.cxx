#include "vdrrCentrelineDistanceMetric.h"

#include "itkEuler3DTransform.h"
#include "itkSimilarity3DTransform.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

/** A frame of two dark crossing curves and a C-arm view whose detector is its size. */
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

} // namespace

// The analytic derivative is the negative gradient of the value (ITK v4's convention), for both
// transforms, at the bilinear (coarse) and the sub-pixel (finest) maps.
TEST(CentrelineDistanceMetric, DerivativeIsTheNegativeGradientOfTheValue)
{
  const vdrr::ProjectionView view = vdrr::ProjectionView::FromCArm(
    "AP", vdrr::CArmAngles { 10, -5, 1000, 750 }, vdrr::DetectorSpec { { { 256, 256 } }, Eigen::Vector2d(0.6, 0.6) });
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (int k = 0; k < 60; ++k)
  {
    points.emplace_back(-20 + 0.7 * k, 5 * std::sin(0.1 * k), -30 + k);
    weights.push_back(1.0 + 0.01 * k);
  }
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
