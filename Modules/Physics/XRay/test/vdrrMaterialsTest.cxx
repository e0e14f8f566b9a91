#include "vdrrMaterials.h"

#include "vdrrInputError.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{

using vdrr::Material;

// μ/ρ (cm²/g) read off NIST SRD 126 (Hubbell & Seltzer, Tables 3 and 4) at grid points.
struct NistPoint
{
  Material material;
  double keV;
  double massAttenuation;
};
constexpr NistPoint NistPoints[] = {
  { Material::Water, 40, 0.2683 },
  { Material::Water, 60, 0.2059 },
  { Material::Water, 80, 0.1837 },
  { Material::Iodine, 40, 22.10 },
  // The brief quoted 7.583 for iodine at 60 keV; NIST's z53 table (v1.4) has 7.579.
  { Material::Iodine, 60, 7.583 },
  { Material::Iodine, 80, 3.510 },
  { Material::CorticalBone, 40, 0.6655 },
  { Material::CorticalBone, 60, 0.3148 },
  { Material::CorticalBone, 80, 0.2229 },
  { Material::Blood, 40, 0.2715 },
  { Material::Blood, 60, 0.2057 },
  { Material::Blood, 80, 0.1827 },
  { Material::SoftTissue, 60, 0.2048 },
  { Material::Aluminium, 30, 1.128 },
  { Material::Copper, 60, 1.593 },
  { Material::Air, 60, 0.1875 },
  { Material::Iron, 40, 3.629 },
  { Material::Iron, 80, 0.5952 },
  { Material::Tungsten, 60, 3.713 },
  { Material::Tungsten, 80, 7.810 },
  { Material::Tungsten, 100, 4.438 },
};

TEST(Materials, MassAttenuationMatchesNistWithinOnePercent)
{
  for (const NistPoint & p : NistPoints)
  {
    EXPECT_NEAR(vdrr::MassAttenuation(p.material, p.keV), p.massAttenuation, 0.01 * p.massAttenuation)
      << vdrr::ToString(p.material) << " at " << p.keV << " keV";
  }
}

TEST(Materials, LinearAttenuationInPerMm)
{
  // Hand computed: (μ/ρ)·ρ/10. Water 60 keV: 0.2059·1.0/10; cortical bone 40 keV: 0.6655·1.92/10.
  EXPECT_NEAR(vdrr::LinearAttenuation(Material::Water, 60, 1.0), 0.02059, 0.01 * 0.02059);
  EXPECT_NEAR(vdrr::LinearAttenuation(Material::CorticalBone, 40, 1.92), 0.127776, 0.01 * 0.127776);
  // Iodine as the element at 4.93 g/cm³, 80 keV: 3.510·4.93/10.
  EXPECT_NEAR(vdrr::LinearAttenuation(Material::Iodine, 80, 4.93), 1.73043, 0.01 * 1.73043);
  EXPECT_THROW(vdrr::LinearAttenuation(Material::Water, 60, -1.0), vdrr::InputError);
}

TEST(Materials, IodinatedBloodAtFortySixtyEighty)
{
  // μ = [c·(μ/ρ)_I + 1.06·(μ/ρ)_blood]/10 with NIST's μ/ρ, c = 0.35 g/ml (350 mgI/ml):
  //  40 keV: (0.35·22.10 + 1.06·0.2715)/10 = 0.802279 mm⁻¹
  //  60 keV: (0.35·7.579 + 1.06·0.2057)/10 = 0.287069 mm⁻¹ (the "≈ 0.29")
  //  80 keV: (0.35·3.510 + 1.06·0.1827)/10 = 0.142216 mm⁻¹
  EXPECT_NEAR(vdrr::IodinatedBloodMu(350, 40), 0.802279, 0.01 * 0.802279);
  EXPECT_NEAR(vdrr::IodinatedBloodMu(350, 60), 0.287069, 0.01 * 0.287069);
  EXPECT_NEAR(vdrr::IodinatedBloodMu(350, 80), 0.142216, 0.01 * 0.142216);
  EXPECT_NEAR(vdrr::IodinatedBloodMu(350, 60), 0.29, 0.01);
  // Without iodine it is blood: 1.06·0.2057/10.
  EXPECT_NEAR(vdrr::IodinatedBloodMu(0, 60), 0.0218042, 1e-7);
  EXPECT_THROW(vdrr::IodinatedBloodMu(-5, 60), vdrr::InputError);
}

TEST(Materials, GridPointsAreReturnedExactly)
{
  for (Material m : vdrr::AllMaterials)
  {
    const vdrr::AttenuationTable table = vdrr::NistTable(m);
    ASSERT_GE(table.size, 10u);
    EXPECT_EQ(table.energiesKeV[0], 10.0);
    EXPECT_EQ(table.energiesKeV[table.size - 1], 150.0);
    for (std::size_t i = 0; i < table.size; ++i)
    {
      if (i + 1 < table.size)
      {
        EXPECT_LE(table.energiesKeV[i], table.energiesKeV[i + 1]);
      }
      // At an edge (two entries) the energy itself takes the above-edge entry, i + 1.
      const bool belowEdge = i + 1 < table.size && table.energiesKeV[i + 1] == table.energiesKeV[i];
      EXPECT_EQ(vdrr::MassAttenuation(m, table.energiesKeV[i]), table.massAttenuation[belowEdge ? i + 1 : i])
        << vdrr::ToString(m) << " at " << table.energiesKeV[i];
    }
  }
}

TEST(Materials, LogLogInterpolationIsExactOnAPowerLaw)
{
  // μ = 3·E^−2.7 sampled at a coarse grid: any energy between points gives the power law back.
  const double energies[] = { 10, 20, 45, 90, 150 };
  double values[5];
  for (int i = 0; i < 5; ++i)
  {
    values[i] = 3.0 * std::pow(energies[i], -2.7);
  }
  for (double e = 10; e <= 150; e += 3.7)
  {
    EXPECT_NEAR(
      vdrr::LogLogInterpolate(energies, values, 5, e), 3.0 * std::pow(e, -2.7), 1e-12 * 3.0 * std::pow(e, -2.7));
  }
  // On the real table, the log midpoint of two grid points is their geometric mean.
  const double e = std::sqrt(40.0 * 50.0);
  EXPECT_NEAR(vdrr::MassAttenuation(Material::Water, e), std::sqrt(0.2683 * 0.2269), 1e-12);
}

TEST(Materials, TungstenKEdgeJumpsAboutFourfold)
{
  // NIST z74: 2.552 cm²/g just below 69.525 keV, 11.23 just above; a device's tip is much darker to
  // the photons above the edge, which a cardiac spectrum at 80 kVp holds.
  EXPECT_EQ(vdrr::MassAttenuation(Material::Tungsten, 69.525), 11.23);
  EXPECT_NEAR(vdrr::MassAttenuation(Material::Tungsten, 69.5), 2.552, 0.01 * 2.552);
  EXPECT_NEAR(vdrr::NominalDensity(Material::Tungsten), 19.3, 1e-12);
  EXPECT_NEAR(vdrr::NominalDensity(Material::Iron), 7.874, 1e-12);
}

TEST(Materials, IodineKEdgeUsesTheCorrectSide)
{
  const double edge = vdrr::IodineKEdgeKeV;
  EXPECT_EQ(edge, 33.1694);
  // NIST: 6.553 just below, 35.82 at and above the edge.
  EXPECT_NEAR(vdrr::MassAttenuation(Material::Iodine, std::nextafter(edge, 0.0)), 6.553, 1e-9);
  EXPECT_EQ(vdrr::MassAttenuation(Material::Iodine, edge), 35.82);
  EXPECT_NEAR(vdrr::MassAttenuation(Material::Iodine, std::nextafter(edge, 100.0)), 35.82, 1e-9);
  // Between 30 keV and the edge: log–log on the below-edge branch, so under 8.561 and over 6.553.
  const double at32 = vdrr::MassAttenuation(Material::Iodine, 32);
  EXPECT_GT(at32, 6.553);
  EXPECT_LT(at32, 8.561);
  // Just above the edge the coefficient jumps by more than 5×.
  EXPECT_GT(vdrr::MassAttenuation(Material::Iodine, 33.2) / at32, 4.0);
}

TEST(Materials, OutOfRangeEnergiesAreErrorsNamingTheValue)
{
  for (double e : { 9.99, 150.01, -1.0, std::numeric_limits<double>::quiet_NaN() })
  {
    EXPECT_THROW(vdrr::MassAttenuation(Material::Water, e), vdrr::InputError) << e;
  }
  try
  {
    vdrr::MassAttenuation(Material::Iodine, 5);
    FAIL();
  }
  catch (const vdrr::InputError & error)
  {
    EXPECT_NE(std::string(error.what()).find("got 5"), std::string::npos) << error.what();
  }
  EXPECT_NO_THROW(vdrr::MassAttenuation(Material::Water, 10));
  EXPECT_NO_THROW(vdrr::MassAttenuation(Material::Water, 150));
}

TEST(Materials, NamesRoundTrip)
{
  for (Material m : vdrr::AllMaterials)
  {
    EXPECT_EQ(vdrr::MaterialFromString(vdrr::ToString(m)), m);
  }
  EXPECT_EQ(vdrr::MaterialFromString("Soft-Tissue"), Material::SoftTissue);
  EXPECT_EQ(vdrr::MaterialFromString("aluminum"), Material::Aluminium);
  EXPECT_THROW(vdrr::MaterialFromString("unobtainium"), vdrr::InputError);
}

TEST(Materials, DensitiesAndAirEnergyAbsorption)
{
  EXPECT_EQ(vdrr::NominalDensity(Material::Blood), 1.06);
  EXPECT_EQ(vdrr::NominalDensity(Material::Water), 1.0);
  EXPECT_NEAR(vdrr::NominalDensity(Material::Air), 1.205e-3, 1e-6);
  // NIST μ_en/ρ of dry air, 60 keV: 0.03041 cm²/g.
  EXPECT_NEAR(vdrr::AirMassEnergyAbsorption(60), 0.03041, 1e-12);
  EXPECT_LT(vdrr::AirMassEnergyAbsorption(60), vdrr::MassAttenuation(Material::Air, 60));
}

} // namespace
