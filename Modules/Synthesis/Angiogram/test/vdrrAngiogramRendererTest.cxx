#include "vdrrAngiogramRenderer.h"
#include "vdrrAngiogramTestViews.h"
#include "vdrrContrastBolus.h"
#include "vdrrInputError.h"
#include "vdrrMaterials.h"
#include "vdrrSceneJson.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

vdrr::CompiledScene
Coronaries(double concentration)
{
  const auto file = vdrr::ReadSceneFile(std::string(VDRR_DATA_DIR) + "/Scenes/lca.scene.json");
  return vdrr::CompiledScene(vdrr::FillWithContrast(file.scene, concentration), {});
}

} // namespace

TEST(AngiogramRenderer, MonochromaticTransmissionIsBeerLambertOfIodineAndSlab)
{
  vdrr::AngiogramParameters parameters;
  parameters.anatomy = false;
  parameters.energyKeV = 60;
  parameters.waterSlabMm = 200;
  const auto geometry = vdrr::test::CoronaryViews(64, 2.4);
  const vdrr::AngiogramRenderer renderer(parameters, geometry);
  const auto frame = renderer.Render(Coronaries(350), false);
  const double muI = vdrr::MassAttenuation(vdrr::Material::Iodine, 60);
  const double muS = vdrr::MassAttenuation(vdrr::Material::SoftTissue, 60);
  const std::size_t n = frame.iodine->GetLargestPossibleRegion().GetNumberOfPixels();
  std::size_t vessels = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double t = frame.iodine->GetBufferPointer()[i];
    vessels += t > 0 ? 1 : 0;
    const double expected = std::exp(-muI * t - muS * 20.0);
    ASSERT_NEAR(frame.transmission->GetBufferPointer()[i], expected, 1e-6 * expected);
  }
  EXPECT_GT(vessels, 100u);
}

TEST(AngiogramRenderer, ExposureControlNoiseAndDisplay)
{
  vdrr::AngiogramParameters parameters;
  parameters.thorax.seed = 3;
  parameters.detectorQuanta = 500;
  const auto geometry = vdrr::test::CoronaryViews(128, 1.2);
  const vdrr::AngiogramRenderer renderer(parameters, geometry);
  const auto compiled = Coronaries(300);
  const auto frame = renderer.Render(compiled, true);
  ASSERT_EQ(renderer.Anatomy().size(), 2u);

  // The exposure control: the median pixel receives the requested quanta.
  const std::size_t n = 128 * 128;
  const double i0 = renderer.PhotonsPerPixel(frame, 0);
  std::vector<float> t(frame.transmission->GetBufferPointer(), frame.transmission->GetBufferPointer() + n);
  std::nth_element(t.begin(), t.begin() + n / 2, t.end());
  EXPECT_NEAR(i0 * t[n / 2], 500.0, 1e-6 * 500.0);

  const auto shown = renderer.Display(frame, 0, 7);
  EXPECT_NEAR(shown.photonsPerPixel, i0, 1e-9 * i0);
  const auto a = shown.image;
  const auto b = renderer.Display(frame, 0, 7).image;
  const auto c = renderer.Display(frame, 0, 8).image;
  // A fixed exposure and window reproduce the automatic ones.
  vdrr::AngiogramRenderer::DisplaySettings fixed;
  fixed.photonsPerPixel = shown.photonsPerPixel;
  fixed.window = shown.window;
  const auto d = renderer.Display(frame, 0, 7, fixed).image;
  EXPECT_TRUE(std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, d->GetBufferPointer()));
  EXPECT_TRUE(std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, b->GetBufferPointer()));
  EXPECT_FALSE(std::equal(a->GetBufferPointer(), a->GetBufferPointer() + n, c->GetBufferPointer()));

  // Vessels are dark: the displayed mean on the vessel mask is well below the mean off it.
  double on = 0, off = 0;
  std::size_t nOn = 0, nOff = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (frame.labels->GetBufferPointer()[i] >= 0)
    {
      on += a->GetBufferPointer()[i];
      ++nOn;
    }
    else
    {
      off += a->GetBufferPointer()[i];
      ++nOff;
    }
  }
  ASSERT_GT(nOn, 100u);
  EXPECT_LT(on / nOn, off / nOff - 20);
}

TEST(AngiogramRenderer, SixteenBitDisplayRefinesTheEightBitOne)
{
  vdrr::AngiogramParameters parameters;
  parameters.anatomy = false;
  parameters.waterSlabMm = 200;
  const auto geometry = vdrr::test::CoronaryViews(64, 2.4);
  const vdrr::AngiogramRenderer eight(parameters, geometry);
  parameters.displayBits = 16;
  const vdrr::AngiogramRenderer sixteen(parameters, geometry);
  const auto compiled = Coronaries(300);
  const auto frame = eight.Render(compiled, false);
  const auto a = eight.Display(frame, 0, 5);
  const auto b = sixteen.Display(frame, 0, 5);
  ASSERT_TRUE(a.image && !a.image16);
  ASSERT_TRUE(b.image16 && !b.image);
  EXPECT_EQ(a.window, b.window);
  // The same grey level v rounds to round(255 v) and round(65535 v): never more than one 8-bit step apart.
  const std::size_t n = 64 * 64;
  std::size_t levels = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double v16 = b.image16->GetBufferPointer()[i] / 257.0;
    EXPECT_LE(std::abs(v16 - a.image->GetBufferPointer()[i]), 1.0);
    levels += b.image16->GetBufferPointer()[i] % 257 != 0 ? 1 : 0;
  }
  EXPECT_GT(levels, n / 2) << "the 16-bit frame uses levels between the 8-bit ones";
}

TEST(AngiogramRenderer, RefusesImpossibleParameters)
{
  const auto geometry = vdrr::test::CoronaryViews(32, 4);
  vdrr::AngiogramParameters parameters;
  parameters.anatomy = false;
  parameters.detectorQuanta = -1;
  EXPECT_THROW(vdrr::AngiogramRenderer(parameters, geometry), vdrr::InputError);
  parameters.detectorQuanta = 100;
  parameters.whitePercentile = 0.1;
  EXPECT_THROW(vdrr::AngiogramRenderer(parameters, geometry), vdrr::InputError);
  parameters.whitePercentile = 99.5;
  parameters.displayBits = 12;
  EXPECT_THROW(vdrr::AngiogramRenderer(parameters, geometry), vdrr::InputError);
}
