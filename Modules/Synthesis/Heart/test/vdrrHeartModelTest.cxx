#include "vdrrHeartModel.h"
#include "vdrrInputError.h"

#include <gtest/gtest.h>

#include <limits>

namespace
{

using vdrr::HeartModel;

TEST(HeartModel, FrameIsOrthonormalAndAnatomical)
{
  const HeartModel heart;
  const Eigen::Matrix3d axes = heart.Axes();
  EXPECT_LT((axes.transpose() * axes - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // Long, anterior, lateral-left: a left-handed triple in LPS (see vdrrHeartModel.h).
  EXPECT_NEAR(axes.determinant(), -1.0, 1e-12);
  // Long axis base → apex toward the patient's left (+x), anterior (−y) and inferior (−z).
  EXPECT_GT(axes(0, 0), 0);
  EXPECT_LT(axes(1, 0), 0);
  EXPECT_LT(axes(2, 0), 0);
  // Column 1 is the anterior direction made perpendicular to the long axis, column 2 the left side.
  EXPECT_LT(axes(1, 1), 0);
  EXPECT_GT(axes(0, 2), 0);
  EXPECT_NEAR((heart.Apex() - heart.centre).norm(), heart.semiAxes[0], 1e-12);
}

TEST(HeartModel, FrameFollowsTheLongAxisAndCentre)
{
  HeartModel heart;
  heart.centre = Eigen::Vector3d(5, -3, 12);
  heart.longAxis = Eigen::Vector3d(0, 0, -2);
  const Eigen::Matrix3d axes = heart.Axes();
  EXPECT_LT((axes.col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  EXPECT_LT((axes.col(1) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((axes.col(2) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((heart.Apex() - Eigen::Vector3d(5, -3, 12 - 60)).norm(), 1e-12);
}

TEST(HeartModel, ValidateNamesTheMember)
{
  EXPECT_NO_THROW(HeartModel().Validate("thorax.heart"));
  const auto message = [](const HeartModel & heart)
  {
    try
    {
      heart.Validate("thorax.heart");
    }
    catch (const vdrr::InputError & e)
    {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  HeartModel h;
  h.longAxis = Eigen::Vector3d::Zero();
  EXPECT_EQ(message(h),
            "<input>: thorax.heart.long_axis: expected a non-zero direction not along the antero-posterior axis, "
            "got (0, 0, 0)");
  h = HeartModel();
  h.longAxis = Eigen::Vector3d(0, 3, 0);
  EXPECT_NE(message(h).find("thorax.heart.long_axis"), std::string::npos);
  h = HeartModel();
  h.semiAxes[2] = 0;
  EXPECT_EQ(message(h), "<input>: thorax.heart.semi_axes[2]: expected a positive length in mm, got 0");
  h = HeartModel();
  h.centre.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(h).find("thorax.heart.centre: expected a finite point"), std::string::npos);
}

} // namespace
