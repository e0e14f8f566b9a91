#include "vdrrPolychromaticModel.h"

#include "vdrrInputError.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{

using vdrr::Material;

TEST(Polychromatic, MonochromaticSpectrumGivesTheMonochromaticExponential)
{
  const std::vector<Material> materials { Material::Water, Material::Iodine, Material::CorticalBone };
  for (double keV : { 33.1694, 40.0, 60.0, 80.0 })
  {
    for (auto response : { vdrr::DetectorResponse::EnergyIntegrating, vdrr::DetectorResponse::PhotonCounting })
    {
      const vdrr::PolychromaticModel model(vdrr::Spectrum::Monochromatic(keV), materials, response);
      const double t[] = { 15.0, 0.02, 1.3 }; // g/cm²
      double exponent = 0;
      for (std::size_t m = 0; m < materials.size(); ++m)
      {
        exponent += vdrr::MassAttenuation(materials[m], keV) * t[m];
      }
      EXPECT_NEAR(model.Transmission(t), std::exp(-exponent), 1e-12 * std::exp(-exponent));
      EXPECT_NEAR(model.EffectiveLineIntegral(t), exponent, 1e-12 * exponent);
    }
  }
}

TEST(Polychromatic, BeamHardeningInAThickWaterSlab)
{
  const vdrr::Spectrum spectrum = vdrr::Spectrum::Tungsten(80, 3.5, 0.2);
  const vdrr::PolychromaticModel model(spectrum, { Material::Water }, vdrr::DetectorResponse::PhotonCounting);
  // The spectrum-averaged μ̄ = Σ w·μ(E): by Jensen's inequality T = Σ w·exp(−μ t) > exp(−μ̄ t) for
  // every thickness.
  double muAverage = 0;
  for (std::size_t e = 0; e < spectrum.Size(); ++e)
  {
    muAverage += spectrum.Weights()[e] * vdrr::MassAttenuation(Material::Water, spectrum.EnergiesKeV()[e]);
  }
  double previousMuEff = 1e9;
  for (double cm : { 1.0, 5.0, 10.0, 20.0, 30.0, 40.0 })
  {
    const double t[] = { cm * 1.0 }; // water at 1 g/cm³
    EXPECT_GT(model.Transmission(t), std::exp(-muAverage * t[0])) << cm << " cm";
    // The beam hardens: the effective μ falls with thickness.
    const double muEff = model.EffectiveLineIntegral(t) / t[0];
    EXPECT_LT(muEff, previousMuEff) << cm << " cm";
    previousMuEff = muEff;
  }
  // Behind a thick slab the hardened beam even beats μ at the incident mean energy (μ is convex in
  // E, so for thin slabs exp(−μ(E_mean)·t) is the larger one).
  const double muAtMean = vdrr::MassAttenuation(Material::Water, spectrum.MeanEnergy());
  for (double cm : { 30.0, 40.0 })
  {
    const double t[] = { cm };
    EXPECT_GT(model.Transmission(t), std::exp(-muAtMean * t[0])) << cm << " cm";
  }
}

TEST(Polychromatic, EnergyIntegratingWeighsHighEnergiesMore)
{
  const vdrr::Spectrum spectrum = vdrr::Spectrum::Tungsten(80, 3.5, 0.2);
  const vdrr::PolychromaticModel ei(spectrum, { Material::Iodine }, vdrr::DetectorResponse::EnergyIntegrating);
  const vdrr::PolychromaticModel pc(spectrum, { Material::Iodine }, vdrr::DetectorResponse::PhotonCounting);
  double meanEi = 0;
  double meanPc = 0;
  double sum = 0;
  for (std::size_t e = 0; e < ei.NumberOfEnergies(); ++e)
  {
    meanEi += ei.DetectedWeights()[e] * ei.EnergiesKeV()[e];
    meanPc += pc.DetectedWeights()[e] * pc.EnergiesKeV()[e];
    sum += ei.DetectedWeights()[e];
    // w ∝ E·Φ: the ratio of the two weightings is proportional to E.
    EXPECT_NEAR(ei.DetectedWeights()[e] / pc.DetectedWeights()[e] / ei.EnergiesKeV()[e],
                ei.DetectedWeights()[0] / pc.DetectedWeights()[0] / ei.EnergiesKeV()[0],
                1e-9);
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(meanPc, spectrum.MeanEnergy(), 1e-9);
  EXPECT_GT(meanEi, meanPc);
}

TEST(Polychromatic, BulkMatchesTheScalarVersion)
{
  const vdrr::PolychromaticModel model(vdrr::Spectrum::Tungsten(80, 3.5, 0.2),
                                       { Material::SoftTissue, Material::Iodine });
  const std::size_t count = 1000; // more than one block, not a multiple of it
  std::vector<float> tissue(count);
  std::vector<float> iodine(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    tissue[i] = 0.02f * static_cast<float>(i);
    iodine[i] = (i % 7 == 0) ? 0.0f : 0.0001f * static_cast<float>(i % 300);
  }
  const float * planes[] = { tissue.data(), iodine.data() };
  std::vector<float> transmission(count);
  std::vector<float> lineIntegral(count);
  model.Transmission(planes, count, transmission.data());
  model.EffectiveLineIntegral(planes, count, lineIntegral.data());
  for (std::size_t i = 0; i < count; ++i)
  {
    const double t[] = { tissue[i], iodine[i] };
    const double expected = model.Transmission(t);
    EXPECT_NEAR(transmission[i], expected, 1e-6 * expected) << i;
    EXPECT_NEAR(lineIntegral[i], -std::log(expected), 1e-6 * (1.0 - std::log(expected))) << i;
  }
  EXPECT_FLOAT_EQ(transmission[0], 1.0f);
}

TEST(Polychromatic, IodineContrastFallsWithKVp)
{
  // A 1 mm vessel of 350 mgI/ml: 0.035 g/cm² of iodine. Contrast −ln T is highest at low kVp.
  const double iodine[] = { 0.035 };
  double previous = 1e9;
  for (double kVp : { 60.0, 80.0, 100.0, 120.0 })
  {
    const vdrr::PolychromaticModel model(vdrr::Spectrum::Tungsten(kVp, 3.5, 0.2), { Material::Iodine });
    const double contrast = model.EffectiveLineIntegral(iodine);
    EXPECT_LT(contrast, previous) << kVp;
    previous = contrast;
  }
}

TEST(Polychromatic, NeedsAMaterial)
{
  EXPECT_THROW(vdrr::PolychromaticModel(vdrr::Spectrum::Monochromatic(60), std::vector<Material> {}), vdrr::InputError);
  EXPECT_THROW(vdrr::PolychromaticModel(vdrr::Spectrum::Monochromatic(60), std::vector<std::string> {}),
               vdrr::InputError);
}

} // namespace
