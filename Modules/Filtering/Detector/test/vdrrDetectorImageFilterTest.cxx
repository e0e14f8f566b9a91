#include "vdrrDetectorImageFilter.h"

#include "vdrrInputError.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace
{

using ImageType = vdrr::DetectorImageFilter::ImageType;

ImageType::Pointer
MakeImage(unsigned size, double spacingMm, const std::function<float(int, int)> & value)
{
  auto image = ImageType::New();
  ImageType::SizeType s { { size, size } };
  image->SetRegions(ImageType::RegionType(s));
  const double spacing[] = { spacingMm, spacingMm };
  image->SetSpacing(spacing);
  image->Allocate();
  for (itk::ImageRegionIterator<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(value(static_cast<int>(it.GetIndex()[0]), static_cast<int>(it.GetIndex()[1])));
  }
  return image;
}

ImageType::Pointer
Detect(const ImageType * input, const vdrr::DetectorParameters & p, unsigned workUnits = 0)
{
  auto filter = vdrr::DetectorImageFilter::New();
  filter->SetInput(input);
  filter->SetParameters(p);
  if (workUnits > 0)
  {
    filter->SetNumberOfWorkUnits(workUnits);
  }
  filter->Update();
  ImageType::Pointer out = filter->GetOutput();
  out->DisconnectPipeline();
  return out;
}

struct Moments
{
  double mean = 0;
  double variance = 0;
};

Moments
MomentsOf(const ImageType * image)
{
  double sum = 0;
  double sum2 = 0;
  double n = 0;
  for (itk::ImageRegionConstIterator<ImageType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    sum += it.Get();
    sum2 += double(it.Get()) * it.Get();
    n += 1;
  }
  const double mean = sum / n;
  return { mean, (sum2 - n * mean * mean) / (n - 1) };
}

bool
Identical(const ImageType * a, const ImageType * b)
{
  itk::ImageRegionConstIterator<ImageType> ia(a, a->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<ImageType> ib(b, b->GetLargestPossibleRegion());
  for (; !ia.IsAtEnd(); ++ia, ++ib)
  {
    if (ia.Get() != ib.Get())
    {
      return false;
    }
  }
  return true;
}

TEST(DetectorImageFilter, FlatFieldIsPoisson)
{
  // 512² pixels; the tolerances are 5 standard errors (mean: √(λ/n); variance: λ·√(2/n) roughly),
  // and the seed is fixed, so the test is not flaky.
  const unsigned n = 512;
  for (double transmission : { 0.5, 0.0015 }) // λ = 1000 (PTRS) and λ = 3 (inversion)
  {
    auto flat = MakeImage(n, 0.2, [&](int, int) { return static_cast<float>(transmission); });
    vdrr::DetectorParameters p;
    p.photonsPerPixel = 2000;
    p.blurSigmaMm = 0;
    p.seed = 7;
    const auto out = Detect(flat, p);
    const double lambda = 2000 * transmission;
    const double pixels = double(n) * n;
    const Moments m = MomentsOf(out);
    EXPECT_NEAR(m.mean, lambda, 5 * std::sqrt(lambda / pixels)) << lambda;
    EXPECT_NEAR(m.variance, lambda, 5 * std::sqrt((2 * lambda * lambda + lambda) / pixels)) << lambda;
    for (itk::ImageRegionConstIterator<ImageType> it(out, out->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
    {
      ASSERT_EQ(it.Get(), std::floor(it.Get())); // counts
      ASSERT_GE(it.Get(), 0.0f);
    }
  }
}

TEST(DetectorImageFilter, PoissonSamplerMatchesThePmfAtSmallAndLargeMeans)
{
  // P(N = 0) for mean 2 is e^−2; for mean 50 the mean and variance are 50.
  int zeros = 0;
  double sum = 0;
  double sum2 = 0;
  const int draws = 200000;
  for (int i = 0; i < draws; ++i)
  {
    zeros += vdrr::CounterBasedPoisson(2.0, std::uint64_t(i)) == 0;
    const double k = vdrr::CounterBasedPoisson(50.0, std::uint64_t(i) + 1000000007ULL);
    sum += k;
    sum2 += k * k;
  }
  const double p0 = std::exp(-2.0);
  EXPECT_NEAR(zeros / double(draws), p0, 5 * std::sqrt(p0 * (1 - p0) / draws));
  const double mean = sum / draws;
  EXPECT_NEAR(mean, 50, 5 * std::sqrt(50.0 / draws));
  EXPECT_NEAR(sum2 / draws - mean * mean, 50, 5 * 50 * std::sqrt(2.0 / draws));
}

TEST(DetectorImageFilter, SameSeedSameImageOnOneAndFourThreads)
{
  auto input = MakeImage(128, 0.2, [](int x, int y) { return 0.2f + 0.6f * float((x * 7 + y * 3) % 64) / 64; });
  vdrr::DetectorParameters p;
  p.photonsPerPixel = 2000;
  p.scatterFraction = 0.2;
  p.scatterSigmaMm = 10;
  p.blurSigmaMm = 0.3;
  p.electronicNoise = 5;
  p.seed = 42;
  const auto one = Detect(input, p, 1);
  const auto four = Detect(input, p, 4);
  const auto again = Detect(input, p, 4);
  EXPECT_TRUE(Identical(one, four));
  EXPECT_TRUE(Identical(four, again));
  p.seed = 43;
  EXPECT_FALSE(Identical(one, Detect(input, p, 4)));
}

TEST(DetectorImageFilter, ScatterFractionIsReached)
{
  // A field with a dark disc: the scatter is not uniform, but over the field Σ S / Σ (S + P) = SF.
  auto input = MakeImage(200,
                         0.5,
                         [](int x, int y)
                         {
                           const double r2 = (x - 80) * (x - 80) + (y - 110) * (y - 110);
                           return r2 < 40 * 40 ? 0.05f : 0.6f;
                         });
  for (double sf : { 0.1, 0.3, 0.6 })
  {
    vdrr::DetectorParameters p;
    p.photonsPerPixel = 0; // noise-free
    p.scatterFraction = sf;
    p.blurSigmaMm = 0;
    const auto out = Detect(input, p);
    double scatter = 0;
    double total = 0;
    itk::ImageRegionConstIterator<ImageType> primary(input, input->GetLargestPossibleRegion());
    for (itk::ImageRegionConstIterator<ImageType> it(out, out->GetLargestPossibleRegion()); !it.IsAtEnd();
         ++it, ++primary)
    {
      scatter += double(it.Get()) - primary.Get();
      total += it.Get();
      ASSERT_GE(it.Get(), primary.Get());
    }
    EXPECT_NEAR(scatter / total, sf, 1e-6);
  }
}

TEST(DetectorImageFilter, BlurConservesTheMeanAndLowersTheVariance)
{
  auto flat = MakeImage(256, 0.2, [](int, int) { return 0.5f; });
  vdrr::DetectorParameters p;
  p.photonsPerPixel = 2000;
  p.blurSigmaMm = 0;
  p.seed = 3;
  const Moments sharp = MomentsOf(Detect(flat, p));
  p.blurSigmaMm = 0.4; // 2 pixels
  const Moments blurred = MomentsOf(Detect(flat, p));
  // Same quanta (keyed per pixel), so only the blur differs: it moves quanta, it does not make any.
  EXPECT_NEAR(blurred.mean, sharp.mean, 1e-4 * sharp.mean);
  EXPECT_LT(blurred.variance, 0.2 * sharp.variance);
  // Noise-free flat field stays flat under the blur.
  p.photonsPerPixel = 0;
  const Moments expected = MomentsOf(Detect(flat, p));
  EXPECT_NEAR(expected.mean, 0.5, 1e-6);
  EXPECT_NEAR(expected.variance, 0, 1e-10);
}

TEST(DetectorImageFilter, ElectronicNoiseIsGaussianWithTheGivenRms)
{
  auto dark = MakeImage(256, 0.2, [](int, int) { return 0.0f; });
  vdrr::DetectorParameters p;
  p.photonsPerPixel = 2000;
  p.blurSigmaMm = 0;
  p.electronicNoise = 10;
  const Moments m = MomentsOf(Detect(dark, p));
  const double pixels = 256.0 * 256.0;
  EXPECT_NEAR(m.mean, 0, 5 * 10 / std::sqrt(pixels));
  EXPECT_NEAR(m.variance, 100, 5 * 100 * std::sqrt(2 / pixels));
}

TEST(DetectorImageFilter, BadParametersAndInputAreErrors)
{
  auto filter = vdrr::DetectorImageFilter::New();
  vdrr::DetectorParameters p;
  p.scatterFraction = 1.0;
  EXPECT_THROW(filter->SetParameters(p), vdrr::InputError);
  p = {};
  p.photonsPerPixel = -1;
  EXPECT_THROW(filter->SetParameters(p), vdrr::InputError);
  p = {};
  p.blurSigmaMm = std::nan("");
  EXPECT_THROW(filter->SetParameters(p), vdrr::InputError);
  auto negative = MakeImage(16, 0.2, [](int x, int) { return x == 3 ? -0.1f : 0.5f; });
  filter->SetParameters(vdrr::DetectorParameters {});
  filter->SetInput(negative);
  EXPECT_THROW(filter->Update(), vdrr::InputError);
}

} // namespace
