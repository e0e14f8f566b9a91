#include "vdrrRealismReport.h"
#include "vdrrComparisonPanel.h"
#include "vdrrComparisonTestImages.h"
#include "vdrrInputError.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>

namespace
{

cv::Mat
Drawn(std::uint64_t seed, double width = 7, double contrast = 0.25, double noise = 2)
{
  return vdrr::test::DrawAngiogramLike(256, vdrr::test::TreeLines(256, width), 200, contrast, noise, seed);
}

TEST(ComparePair, IdenticalImages)
{
  const cv::Mat a = Drawn(1);
  const vdrr::PairComparison c = vdrr::ComparePair(a, a);
  EXPECT_NEAR(c.ssim, 1, 1e-12);
  EXPECT_TRUE(std::isinf(c.psnr) && c.psnr > 0);
  EXPECT_NEAR(c.ncc, 1, 1e-12);
  EXPECT_NEAR(c.bhattacharyya, 0, 1e-3); // compareHist's √(1 − Σ√(ab)) in float
  EXPECT_EQ(c.chiSquare, 0);
  EXPECT_EQ(c.earthMovers, 0);
  EXPECT_FALSE(c.resized);
  const nlohmann::json j = vdrr::ToJson(c);
  EXPECT_TRUE(j["psnr"].is_null());
  EXPECT_TRUE(j["identical"].get<bool>());
  EXPECT_EQ(j["differences"]["mean"].get<double>(), 0);
}

TEST(ComparePair, InvertedImageHasNccMinusOne)
{
  const cv::Mat a = Drawn(2);
  const cv::Mat inverted = 255 - a;
  const vdrr::PairComparison c = vdrr::ComparePair(a, inverted);
  EXPECT_NEAR(c.ncc, -1, 1e-12);
  EXPECT_LT(c.ssim, 0.5); // not below 0: SSIM's C2 outweighs the noise's anticorrelation in flat parts
  EXPECT_TRUE(std::isfinite(c.psnr));
  EXPECT_GT(c.earthMovers, 0.1);
}

TEST(ComparePair, NoiseLowersSsimAndPsnrAsExpected)
{
  const cv::Mat clean = Drawn(3, 7, 0.25, 0);
  cv::Mat noise(clean.size(), CV_16S);
  cv::RNG rng(6);
  rng.fill(noise, cv::RNG::NORMAL, 0, 5);
  cv::Mat noisy;
  cv::add(clean, noise, noisy, cv::noArray(), CV_8U);
  const vdrr::PairComparison c = vdrr::ComparePair(clean, noisy);
  // PSNR = 10·log10(255²/σ²) for σ = 5 gray levels (clipping is negligible around 200).
  EXPECT_NEAR(c.psnr, 10 * std::log10(255.0 * 255 / 25), 0.2);
  EXPECT_LT(c.ssim, 0.9);
  EXPECT_GT(c.ssim, 0.3);
  // NCC of signal plus independent noise: σ_s / √(σ_s² + σ_n²).
  cv::Scalar mean;
  cv::Scalar deviation;
  cv::meanStdDev(clean, mean, deviation);
  EXPECT_NEAR(c.ncc, deviation[0] / std::hypot(deviation[0], 5.0), 0.01);
}

TEST(ComparePair, DifferentSizesAndDepthsAreResizedAndNormalised)
{
  const cv::Mat a = Drawn(4);
  cv::Mat b;
  cv::resize(a, b, cv::Size(384, 384), 0, 0, cv::INTER_LINEAR);
  b.convertTo(b, CV_16U, 257); // the same intensities in 16 bits
  const vdrr::PairComparison c = vdrr::ComparePair(vdrr::NamedImage { "a", a }, vdrr::NamedImage { "b", b });
  EXPECT_TRUE(c.resized);
  EXPECT_EQ(c.sizeB, cv::Size(384, 384));
  EXPECT_GT(c.ssim, 0.9);
  EXPECT_GT(c.ncc, 0.98);
  EXPECT_TRUE(vdrr::ToJson(c).contains("note"));
}

TEST(RealismReport, AReferenceIsWithinTheRangeOfReferencesThatIncludeIt)
{
  const std::vector<vdrr::NamedImage> references { { "r1", Drawn(7, 7) },
                                                   { "r2", Drawn(8, 5, 0.3) },
                                                   { "r3", Drawn(9, 9, 0.2, 3) } };
  const vdrr::RealismReport report = vdrr::CompareWithReferences(references, { references[1] });
  ASSERT_EQ(report.statistics.size(), vdrr::ScalarStatistics(report.references[0]).size());
  for (const auto & c : report.statistics)
  {
    ASSERT_EQ(c.synthetic.size(), 1u);
    EXPECT_TRUE(c.withinRange[0]) << c.statistic << " = " << c.synthetic[0];
    EXPECT_TRUE(c.syntheticMedianWithinRange) << c.statistic;
    EXPECT_LE(c.referenceMin, c.referenceMedian);
    EXPECT_LE(c.referenceMedian, c.referenceMax);
    EXPECT_LT(std::abs(c.z[0]), 2) << c.statistic;
  }
  const std::string table = vdrr::MarkdownTable(report);
  EXPECT_EQ(
    table.rfind("| statistic | ours (median over 1 synthetic) | reference range [min, max] (3 real) | in range |", 0),
    0u);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), static_cast<long>(report.statistics.size() + 2));
  EXPECT_EQ(table.find("| no |"), std::string::npos);
  const nlohmann::json j = vdrr::ToJson(report);
  EXPECT_EQ(j["statistics"].size(), report.statistics.size());
  EXPECT_EQ(j["references"].size(), 3u);
}

TEST(RealismReport, AnUnlikeImageIsOutOfRange)
{
  const std::vector<vdrr::NamedImage> references { { "r1", Drawn(7) }, { "r2", Drawn(8) }, { "r3", Drawn(9) } };
  // Much noisier and without vessel contrast.
  const cv::Mat unlike = Drawn(10, 7, 0.02, 25);
  const vdrr::RealismReport report = vdrr::CompareWithReferences(references, { { "unlike", unlike } });
  for (const auto & c : report.statistics)
  {
    if (c.statistic == "noiseStd")
    {
      EXPECT_FALSE(c.withinRange[0]);
      EXPECT_GT(c.z[0], 10);
    }
  }
  EXPECT_THROW(vdrr::CompareWithReferences({}, references), std::invalid_argument);
}

TEST(ComparisonPanel, HasTheImagesAndTheirVesselnessSideBySide)
{
  const vdrr::NamedImage a { "a", Drawn(1) };
  const vdrr::NamedImage b { "b", Drawn(2) };
  const cv::Mat panel = vdrr::MakeComparisonPanel({ { a, true }, { b, true } }, "caption");
  EXPECT_EQ(panel.type(), CV_8UC3);
  EXPECT_EQ(panel.cols, 2 * (256 + 2));
  EXPECT_EQ(panel.rows, 2 * (24 + 256) + 24);
}

// The images the application tests read (test/Data/drawn) are the ones these recipes draw;
// VDRR_REGENERATE_TEST_DATA=1 rewrites them.
TEST(DrawnTestData, FilesMatchTheirRecipes)
{
  const std::filesystem::path data = VDRR_COMPARISON_TEST_DATA_DIR;
  const cv::Mat a = Drawn(21, 7);
  const cv::Mat b = Drawn(22, 5, 0.3, 3);
  const cv::Mat floating(8, 8, CV_32F, cv::Scalar(0.5));
  if (std::getenv("VDRR_REGENERATE_TEST_DATA"))
  {
    ASSERT_TRUE(cv::imwrite((data / "drawn" / "lines-a.png").string(), a));
    ASSERT_TRUE(cv::imwrite((data / "drawn" / "lines-b.png").string(), b));
    ASSERT_TRUE(cv::imwrite((data / "float.tiff").string(), floating));
  }
  EXPECT_EQ(cv::norm(cv::imread((data / "drawn" / "lines-a.png").string(), cv::IMREAD_UNCHANGED), a, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(cv::imread((data / "drawn" / "lines-b.png").string(), cv::IMREAD_UNCHANGED), b, cv::NORM_INF), 0);
  const cv::Mat f = cv::imread((data / "float.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(f.type(), CV_32F);
  EXPECT_EQ(cv::norm(f, floating, cv::NORM_INF), 0);
}

} // namespace

namespace
{

TEST(GrayImage, ReadsColourAsGrayAndSixteenBitAsItIs)
{
  const std::filesystem::path directory = std::filesystem::temp_directory_path() / "vdrr-gray-image-test";
  std::filesystem::create_directories(directory);
  cv::Mat colour(16, 16, CV_8UC3, cv::Scalar(10, 100, 200));
  ASSERT_TRUE(cv::imwrite((directory / "colour.png").string(), colour));
  cv::Mat deep(16, 16, CV_16U, cv::Scalar(40000));
  ASSERT_TRUE(cv::imwrite((directory / "deep.png").string(), deep));
  const cv::Mat gray = vdrr::ReadGrayImage((directory / "colour.png").string());
  EXPECT_EQ(gray.type(), CV_8U);
  EXPECT_NEAR(gray.at<unsigned char>(0, 0), 0.114 * 10 + 0.587 * 100 + 0.299 * 200, 1);
  const cv::Mat sixteen = vdrr::ReadGrayImage((directory / "deep.png").string());
  EXPECT_EQ(sixteen.type(), CV_16U);
  EXPECT_EQ(sixteen.at<unsigned short>(3, 3), 40000);
  const std::vector<vdrr::NamedImage> images = vdrr::ReadGrayImageDirectory(directory.string());
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].name, "colour.png");
  EXPECT_THROW(vdrr::ReadGrayImage((directory / "absent.png").string()), vdrr::InputError);
  std::filesystem::remove_all(directory);
}

} // namespace
