#include "vdrrSpectrum.h"

#include "vdrrInputError.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace
{

TEST(Spectrum, TungstenWeightsArePositiveAndSumToOne)
{
  for (double kVp : { 60.0, 80.0, 100.0, 125.0 })
  {
    const vdrr::Spectrum s = vdrr::Spectrum::Tungsten(kVp, 3.5, 0.2);
    ASSERT_GT(s.Size(), 10u);
    EXPECT_NEAR(std::accumulate(s.Weights().begin(), s.Weights().end(), 0.0), 1.0, 1e-12);
    for (std::size_t i = 0; i < s.Size(); ++i)
    {
      EXPECT_GT(s.Weights()[i], 0.0);
      EXPECT_GE(s.EnergiesKeV()[i], 15.0);
      EXPECT_LE(s.EnergiesKeV()[i], kVp);
      if (i > 0)
      {
        EXPECT_GE(s.EnergiesKeV()[i], s.EnergiesKeV()[i - 1]);
      }
    }
    EXPECT_EQ(s.BinWidthKeV(), 1.0);
  }
}

TEST(Spectrum, KLinesOnlyAboveTheTungstenKEdge)
{
  auto hasLine = [](const vdrr::Spectrum & s)
  { return std::find(s.EnergiesKeV().begin(), s.EnergiesKeV().end(), 59.318) != s.EnergiesKeV().end(); };
  EXPECT_FALSE(hasLine(vdrr::Spectrum::Tungsten(69, 2.5, 0)));
  EXPECT_TRUE(hasLine(vdrr::Spectrum::Tungsten(80, 2.5, 0)));
}

TEST(Spectrum, HalfValueLayerOfEightyKVpIsPlausible)
{
  // Tubes at 80 kVp with 2.5 mm Al total filtration have first HVLs of about 2.7–3.1 mm Al (IEC
  // 61267 RQR 6: 80 kV, 3.01 mm Al; regulatory minimum 2.3 mm Al).
  const vdrr::Spectrum s = vdrr::Spectrum::Tungsten(80, 2.5, 0);
  EXPECT_GT(s.FirstHvlMmAl(), 2.7);
  EXPECT_LT(s.FirstHvlMmAl(), 3.1);
  // Higher kVp, harder beam.
  EXPECT_LT(vdrr::Spectrum::Tungsten(60, 2.5, 0).FirstHvlMmAl(), s.FirstHvlMmAl());
  EXPECT_GT(vdrr::Spectrum::Tungsten(100, 2.5, 0).FirstHvlMmAl(), s.FirstHvlMmAl());
  // More filtration, harder beam.
  const vdrr::Spectrum cardiac = vdrr::Spectrum::Tungsten(80, 3.5, 0.2);
  EXPECT_GT(cardiac.FirstHvlMmAl(), s.FirstHvlMmAl());
  EXPECT_GT(cardiac.MeanEnergy(), s.MeanEnergy());
  // The effective energy lies within the spectrum and below kVp.
  EXPECT_GT(s.EffectiveEnergy(), 25.0);
  EXPECT_LT(s.EffectiveEnergy(), s.MeanEnergy() + 10.0);
}

TEST(Spectrum, MonochromaticHvlAndEffectiveEnergy)
{
  const vdrr::Spectrum s = vdrr::Spectrum::Monochromatic(60);
  ASSERT_EQ(s.Size(), 1u);
  EXPECT_EQ(s.Weights()[0], 1.0);
  EXPECT_EQ(s.MeanEnergy(), 60.0);
  // HVL = ln2/μ_Al(60 keV) = 0.693147/(0.2778·2.699/10) mm = 9.2446 mm.
  EXPECT_NEAR(s.FirstHvlMmAl(), std::log(2.0) / (0.2778 * 2.699 / 10), 1e-9);
  EXPECT_NEAR(s.EffectiveEnergy(), 60.0, 1e-9);
}

TEST(Spectrum, FilteringHardensTheBeam)
{
  const vdrr::Spectrum s = vdrr::Spectrum::Tungsten(80, 3.5, 0.2);
  const vdrr::Spectrum behindWater = s.Filtered(vdrr::Material::Water, 200);
  EXPECT_GT(behindWater.MeanEnergy(), s.MeanEnergy() + 2.0);
  EXPECT_NEAR(std::accumulate(behindWater.Weights().begin(), behindWater.Weights().end(), 0.0), 1.0, 1e-12);
}

TEST(Spectrum, BadInputIsAnError)
{
  EXPECT_THROW(vdrr::Spectrum::Tungsten(15, 2.5, 0), vdrr::InputError);
  EXPECT_THROW(vdrr::Spectrum::Tungsten(160, 2.5, 0), vdrr::InputError);
  EXPECT_THROW(vdrr::Spectrum::Tungsten(80, -1, 0), vdrr::InputError);
  EXPECT_THROW(vdrr::Spectrum::Tungsten(80, 2.5, 0, 0), vdrr::InputError);
  EXPECT_THROW(vdrr::Spectrum::Monochromatic(200), vdrr::InputError);
  EXPECT_THROW(vdrr::Spectrum({ 40, 30 }, { 1, 1 }, 1), vdrr::InputError);
  EXPECT_THROW(vdrr::Spectrum({ 40 }, { 0 }, 1), vdrr::InputError);
}

} // namespace
