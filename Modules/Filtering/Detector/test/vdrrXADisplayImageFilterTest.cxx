#include "vdrrXADisplayImageFilter.h"

#include "vdrrInputError.h"

#include "itkImageRegionConstIterator.h"
#include "itkImageRegionIterator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

namespace
{

using InputType = itk::Image<float, 2>;

InputType::Pointer
MakeImage(unsigned width, unsigned height, const std::function<float(int, int)> & value)
{
  auto image = InputType::New();
  InputType::SizeType s { { width, height } };
  image->SetRegions(InputType::RegionType(s));
  const double spacing[] = { 0.2, 0.2 };
  image->SetSpacing(spacing);
  image->Allocate();
  for (itk::ImageRegionIterator<InputType> it(image, image->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    it.Set(value(static_cast<int>(it.GetIndex()[0]), static_cast<int>(it.GetIndex()[1])));
  }
  return image;
}

// A ramp of quanta: 100 at the left, 2000 at the right, every pixel distinct.
InputType::Pointer
Ramp()
{
  return MakeImage(200, 100, [](int x, int y) { return 100.0f + 1900.0f * float(x * 100 + y) / (200 * 100 - 1); });
}

template<typename TFilter>
typename TFilter::OutputImageType::Pointer
Display(const InputType * input, const std::function<void(TFilter *)> & configure = {})
{
  auto filter = TFilter::New();
  filter->SetInput(input);
  if (configure)
  {
    configure(filter);
  }
  filter->Update();
  typename TFilter::OutputImageType::Pointer out = filter->GetOutput();
  out->DisconnectPipeline();
  return out;
}

template<typename TImage>
typename TImage::PixelType
At(const TImage * image, int x, int y)
{
  return image->GetPixel({ { x, y } });
}

TEST(XADisplayImageFilter, DarkerTransmissionIsDarker)
{
  const auto input = Ramp();
  const auto out = Display<vdrr::XADisplay8ImageFilter>(input);
  for (int x = 1; x < 200; ++x)
  {
    ASSERT_GE(At(out.GetPointer(), x, 50), At(out.GetPointer(), x - 1, 50)) << x;
  }
  EXPECT_LT(At(out.GetPointer(), 20, 50), At(out.GetPointer(), 180, 50));
}

TEST(XADisplayImageFilter, PercentilesSetBlackAndWhite)
{
  const auto input = Ramp();
  auto count = [](const auto * image, auto value)
  {
    int n = 0;
    for (itk::ImageRegionConstIterator<std::remove_pointer_t<decltype(image)>> it(image,
                                                                                  image->GetLargestPossibleRegion());
         !it.IsAtEnd();
         ++it)
    {
      n += it.Get() == value;
    }
    return n;
  };
  const auto eight = Display<vdrr::XADisplay8ImageFilter>(input);
  const auto sixteen = Display<vdrr::XADisplay16ImageFilter>(input);
  // 20000 distinct values: 0.5 % (100 pixels) at or below black, as many at or above white, plus
  // those within half a grey level of either (rounding): a pixel or two at 16 bits; at 8 bits,
  // counted from the input with the applied levels (the log compresses the bright end, so more
  // pixels share the top grey level).
  EXPECT_GE(count(sixteen.GetPointer(), 0), 100);
  EXPECT_LE(count(sixteen.GetPointer(), 0), 102);
  EXPECT_GE(count(sixteen.GetPointer(), 65535), 100);
  EXPECT_LE(count(sixteen.GetPointer(), 65535), 102);
  auto levels = vdrr::XADisplay8ImageFilter::New();
  levels->SetInput(input);
  levels->Update();
  const double lb = std::log(levels->GetAppliedBlackLevel());
  const double lw = std::log(levels->GetAppliedWhiteLevel());
  const double halfLevel = 0.5 * (lw - lb) / 255;
  int nearBlack = 0;
  int nearWhite = 0;
  for (itk::ImageRegionConstIterator<InputType> it(input, input->GetLargestPossibleRegion()); !it.IsAtEnd(); ++it)
  {
    nearBlack += std::log(it.Get()) < lb + halfLevel;
    nearWhite += std::log(it.Get()) >= lw - halfLevel;
  }
  EXPECT_NEAR(count(eight.GetPointer(), 0), nearBlack, 2);
  EXPECT_NEAR(count(eight.GetPointer(), 255), nearWhite, 2);
  EXPECT_GT(nearWhite, 100);
  // Applied levels are the percentiles of the ramp's values (linear interpolation of ranks).
  auto filter = vdrr::XADisplay8ImageFilter::New();
  filter->SetInput(input);
  filter->Update();
  const double black = 100.0 + 1900.0 * (0.005 * 19999) / 19999;
  EXPECT_NEAR(filter->GetAppliedBlackLevel(), black, 1e-3 * black);
}

TEST(XADisplayImageFilter, FixedWindowAndGamma)
{
  const auto input = MakeImage(3, 1, [](int x, int) { return x == 0 ? 50.0f : (x == 1 ? 400.0f : 5000.0f); });
  auto fixed = [](vdrr::XADisplay8ImageFilter * f)
  {
    f->UseFixedWindowOn();
    f->SetBlackLevel(100);
    f->SetWhiteLevel(1600);
  };
  const auto out = Display<vdrr::XADisplay8ImageFilter>(input, fixed);
  EXPECT_EQ(At(out.GetPointer(), 0, 0), 0);   // below black
  EXPECT_EQ(At(out.GetPointer(), 2, 0), 255); // above white
  EXPECT_EQ(At(out.GetPointer(), 1, 0), 128); // 400 is half-way between 100 and 1600 in log: 127.5
  const auto bright = Display<vdrr::XADisplay8ImageFilter>(input,
                                                           [&](vdrr::XADisplay8ImageFilter * f)
                                                           {
                                                             fixed(f);
                                                             f->SetGamma(0.5);
                                                           });
  EXPECT_EQ(At(bright.GetPointer(), 1, 0), std::lround(std::sqrt(0.5) * 255));
}

TEST(XADisplayImageFilter, EdgeEnhancementOvershootsAtAnEdge)
{
  // A dark band (vessel) on a bright field: the unsharp mask brightens the field next to the band
  // and darkens the band's edge, leaving the far field alone.
  const auto input = MakeImage(120, 20, [](int x, int) { return (x >= 50 && x < 70) ? 300.0f : 1000.0f; });
  auto fixed = [](vdrr::XADisplay16ImageFilter * f)
  {
    f->UseFixedWindowOn();
    f->SetBlackLevel(100);
    f->SetWhiteLevel(3000);
  };
  const auto plain = Display<vdrr::XADisplay16ImageFilter>(input, fixed);
  const auto sharp = Display<vdrr::XADisplay16ImageFilter>(input,
                                                           [&](vdrr::XADisplay16ImageFilter * f)
                                                           {
                                                             fixed(f);
                                                             f->SetEdgeEnhancement(1.0);
                                                             f->SetEdgeEnhancementSigmaMm(1.0);
                                                           });
  EXPECT_GT(At(sharp.GetPointer(), 48, 10), At(plain.GetPointer(), 48, 10));
  EXPECT_LT(At(sharp.GetPointer(), 51, 10), At(plain.GetPointer(), 51, 10));
  EXPECT_NEAR(At(sharp.GetPointer(), 5, 10), At(plain.GetPointer(), 5, 10), 2);
}

TEST(XADisplayImageFilter, DeterministicAndValidated)
{
  const auto input = Ramp();
  auto a = Display<vdrr::XADisplay8ImageFilter>(input, [](auto * f) { f->SetEdgeEnhancement(0.5); });
  auto b = Display<vdrr::XADisplay8ImageFilter>(input,
                                                [](auto * f)
                                                {
                                                  f->SetEdgeEnhancement(0.5);
                                                  f->SetNumberOfWorkUnits(1);
                                                });
  itk::ImageRegionConstIterator<vdrr::XADisplay8ImageFilter::OutputImageType> ia(a, a->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<vdrr::XADisplay8ImageFilter::OutputImageType> ib(b, b->GetLargestPossibleRegion());
  for (; !ia.IsAtEnd(); ++ia, ++ib)
  {
    ASSERT_EQ(ia.Get(), ib.Get());
  }
  auto filter = vdrr::XADisplay8ImageFilter::New();
  filter->SetInput(input);
  filter->SetGamma(-1);
  EXPECT_THROW(filter->Update(), vdrr::InputError);
}

TEST(XADisplayImageFilter, AFixedWindowOfOneLevelShowsAFlatFrameAsItsPercentilesDo)
{
  // A frame without a quantum (blank: no contrast, no exposure) has one level, so its percentile
  // window is [1, 1] and it shows mid grey. A run holds such a window for its other frames: the
  // fixed window takes it and shows them the same way, instead of refusing it.
  const auto blank = MakeImage(8, 4, [](int, int) { return 0.0f; });
  auto percentiles = vdrr::XADisplay8ImageFilter::New();
  percentiles->SetInput(blank);
  percentiles->Update();
  ASSERT_EQ(percentiles->GetAppliedBlackLevel(), percentiles->GetAppliedWhiteLevel());
  const auto held = [&](vdrr::XADisplay8ImageFilter * f)
  {
    f->UseFixedWindowOn();
    f->SetBlackLevel(percentiles->GetAppliedBlackLevel());
    f->SetWhiteLevel(percentiles->GetAppliedWhiteLevel());
  };
  const auto shown = Display<vdrr::XADisplay8ImageFilter>(blank, held);
  const auto lit = Display<vdrr::XADisplay8ImageFilter>(MakeImage(8, 4, [](int x, int) { return 5.0f * x; }), held);
  for (int x = 0; x < 8; ++x)
  {
    EXPECT_EQ(At(shown.GetPointer(), x, 1), At(percentiles->GetOutput(), x, 1));
    EXPECT_EQ(At(lit.GetPointer(), x, 1), At(percentiles->GetOutput(), x, 1));
  }
  // A white level below the black one is still refused, in one line naming the field and the value.
  auto reversed = vdrr::XADisplay8ImageFilter::New();
  reversed->SetInput(blank);
  reversed->UseFixedWindowOn();
  reversed->SetBlackLevel(100);
  reversed->SetWhiteLevel(50);
  try
  {
    reversed->Update();
    FAIL() << "no exception";
  }
  catch (const vdrr::InputError & e)
  {
    EXPECT_STREQ(e.what(), "<input>: display.whiteLevel: expected a white level >= 100, got 50");
  }
}

} // namespace
