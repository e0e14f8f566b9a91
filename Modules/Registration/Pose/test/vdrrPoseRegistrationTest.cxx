#include "vdrrPoseRegistration.h"

#include "vdrrCleanRegistrationCase.h"
#include "vdrrInputError.h"
#include "vdrrJsonWriter.h"
#include "vdrrSceneTransform.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace
{

std::vector<std::string>
Names(const vdrr::RegistrationCase & c)
{
  std::vector<std::string> names;
  for (std::size_t v = 0; v < c.views.NumberOfViews(); ++v)
  {
    names.push_back(c.views.View(v).Name() + ".png");
  }
  return names;
}

std::vector<Eigen::Vector3d>
Points(const vdrr::CompiledScene & tree)
{
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  vdrr::SampleCentrelinePoints(tree, 1.0, points, weights);
  return points;
}

std::string
ErrorOf(const std::function<void()> & f)
{
  try
  {
    f();
  }
  catch (const vdrr::InputError & e)
  {
    return e.what();
  }
  return "";
}

} // namespace

TEST(PoseRegistration, AStartAtTheTruthStaysPut)
{
  const vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(2, 2);
  const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
  vdrr::PoseRegistrationOptions options;
  options.initial = c.answer;
  const vdrr::PoseRegistrationResult result = vdrr::RegisterPose(start, c.views, c.frames, Names(c), options);
  EXPECT_LT(vdrr::MeanPointDistance(Points(start), result.matrix, c.answer), 0.2);
  // The image stage decides the last fraction of a millimetre: its value does not rise, and the
  // centrelines' stays within the band it keeps them in.
  EXPECT_GT(result.imageRenders, 0u);
  EXPECT_LE(result.imageFinalValue, result.imageInitialValue);
  EXPECT_LE(result.finalValue, 1.2 * result.initialValue + 0.005);
  // Without it, the centreline descent alone does not raise its value either.
  vdrr::PoseRegistrationOptions centrelinesOnly = options;
  centrelinesOnly.imageIterations = 0;
  const vdrr::PoseRegistrationResult alone = vdrr::RegisterPose(start, c.views, c.frames, Names(c), centrelinesOnly);
  EXPECT_LT(vdrr::MeanPointDistance(Points(start), alone.matrix, c.answer), 0.2);
  EXPECT_LE(alone.finalValue, alone.initialValue);
}

TEST(PoseRegistration, RecoversAKnownOffsetFromTwoCleanViews)
{
  const vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(1, 2);
  const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
  const std::vector<Eigen::Vector3d> points = Points(start);
  ASSERT_GT(vdrr::MeanPointDistance(points, Eigen::Matrix4d::Identity(), c.answer), 3.0); // a real offset
  const vdrr::PoseRegistrationResult result = vdrr::RegisterPose(start, c.views, c.frames, Names(c));
  EXPECT_LT(vdrr::MeanPointDistance(points, result.matrix, c.answer), 0.5);
  EXPECT_EQ(result.transform, "Euler3DTransform");
  EXPECT_EQ(result.parameters.size(), 6u);
  ASSERT_FALSE(result.levels.empty());
  EXPECT_FALSE(result.levels.back().values.empty());
  EXPECT_LT(result.finalValue, result.initialValue);
}

TEST(PoseRegistration, OneViewFindsThePoseInThePlaneOfTheView)
{
  const vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(3, 1);
  const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
  const vdrr::PoseRegistrationResult result = vdrr::RegisterPose(start, c.views, c.frames, Names(c));
  EXPECT_LT(vdrr::MeanInPlaneDistance(Points(start), result.matrix, c.answer, c.views.View(0)), 0.3);
}

// A registration depends on its inputs alone: not on what the process ran or drew before (ITK's
// AmoebaOptimizerv4 restarts drew their signs from rand(); RegisterPose restarts it itself).
TEST(PoseRegistration, TheSameInputsGiveTheSamePoseWhateverRanBefore)
{
  const vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(5, 1);
  const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
  vdrr::PoseRegistrationOptions options;
  options.imageIterations = 0;
  std::srand(1);
  const vdrr::PoseRegistrationResult first = vdrr::RegisterPose(start, c.views, c.frames, Names(c), options);
  std::srand(2);
  for (int k = 0; k < 17; ++k)
  {
    (void)std::rand();
  }
  const vdrr::PoseRegistrationResult second = vdrr::RegisterPose(start, c.views, c.frames, Names(c), options);
  EXPECT_EQ(first.matrix, second.matrix);
  EXPECT_EQ(first.finalValue, second.finalValue);
}

TEST(PoseRegistration, FindsAScaleWhenAskedTo)
{
  vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(0, 2);
  // The start is also 4% too large, about the tree's centre.
  const Eigen::Vector3d centre = vdrr::SceneCentre(c.start);
  Eigen::Matrix4d grow = Eigen::Matrix4d::Identity();
  grow.topLeftCorner<3, 3>() *= 1.04;
  grow.topRightCorner<3, 1>() = centre - 1.04 * centre;
  const vdrr::Scene grown = vdrr::SimilarityTransformedScene(c.start, grow);
  const Eigen::Matrix4d answer = c.answer * grow.inverse();
  const vdrr::CompiledScene start(grown, vdrr::SceneGeometryOptions());
  vdrr::PoseRegistrationOptions options;
  options.scale = true;
  const vdrr::PoseRegistrationResult result = vdrr::RegisterPose(start, c.views, c.frames, Names(c), options);
  EXPECT_EQ(result.transform, "Similarity3DTransform");
  EXPECT_LT(vdrr::MeanPointDistance(Points(start), result.matrix, answer), 0.5);
  EXPECT_NEAR(std::cbrt(result.matrix.topLeftCorner<3, 3>().determinant()), 1 / 1.04, 0.005);
}

TEST(PoseRegistration, RefusesFramesAndTreesThatDoNotFitTheViews)
{
  const vdrr::RegistrationCase c = vdrr::CleanRegistrationCase(4, 2);
  const vdrr::CompiledScene start(c.start, vdrr::SceneGeometryOptions());
  // A frame of the wrong size.
  std::vector<cv::Mat> small = c.frames;
  cv::resize(c.frames[1], small[1], cv::Size(256, 256));
  EXPECT_NE(ErrorOf([&] { vdrr::RegisterPose(start, c.views, small, Names(c)); }).find("256x256 does not match view"),
            std::string::npos);
  // One frame for two views.
  EXPECT_NE(
    ErrorOf([&] { vdrr::RegisterPose(start, c.views, { c.frames[0] }, Names(c)); }).find("1 frames for 2 views"),
    std::string::npos);
  // A tree no view sees.
  vdrr::PoseRegistrationOptions far;
  far.initial(0, 3) = 5000;
  EXPECT_NE(ErrorOf([&] { vdrr::RegisterPose(start, c.views, c.frames, Names(c), far, "far.scene.json"); })
              .find("far.scene.json: pose: no view sees any point"),
            std::string::npos);
  // A frame without vessels.
  std::vector<cv::Mat> blank = c.frames;
  blank[0] = cv::Mat(c.frames[0].size(), CV_8U, cv::Scalar(128));
  EXPECT_NE(ErrorOf([&] { vdrr::RegisterPose(start, c.views, blank, Names(c)); }).find("no vessel found"),
            std::string::npos);
  // A colour frame.
  std::vector<cv::Mat> colour = c.frames;
  colour[0] = cv::Mat(c.frames[0].size(), CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_NE(ErrorOf([&] { vdrr::RegisterPose(start, c.views, colour, Names(c)); }).find("one channel of 8 or 16 bits"),
            std::string::npos);
}

TEST(PoseRegistration, APoseFileReadsBackAndOnlySimilaritiesAreRead)
{
  vdrr::PoseRegistrationResult result;
  result.matrix.topLeftCorner<3, 3>() = 1.1 * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  result.matrix.topRightCorner<3, 1>() = Eigen::Vector3d(1, -2, 3);
  result.transform = "Similarity3DTransform";
  const auto directory = std::filesystem::temp_directory_path() / "vdrr-pose-test";
  std::filesystem::create_directories(directory);
  const std::string file = (directory / "pose.json").string();
  vdrr::WriteJsonFile(vdrr::PoseToJson(result), file);
  EXPECT_LT((vdrr::ReadPoseMatrix(file) - result.matrix).norm(), 1e-12);
  const std::string shear = (directory / "shear.pose.json").string();
  std::ofstream(shear) << R"({"matrix": [[1, 0.2, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})";
  EXPECT_NE(
    ErrorOf([&] { vdrr::ReadPoseMatrix(shear); }).find("shear.pose.json: matrix: the transform is not a rotation"),
    std::string::npos);
  const std::string rows = (directory / "rows.pose.json").string();
  std::ofstream(rows) << R"({"matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]})";
  EXPECT_NE(ErrorOf([&] { vdrr::ReadPoseMatrix(rows); }).find("rows.pose.json: matrix: expected 4 rows"),
            std::string::npos);
  std::filesystem::remove_all(directory);
}
