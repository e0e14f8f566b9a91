#include "vdrrMaterials.h"

#include "vdrrValueRange.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace vdrr
{

namespace
{

// J. H. Hubbell and S. M. Seltzer, Tables of X-Ray Mass Attenuation Coefficients and Mass
// Energy-Absorption Coefficients (version 1.4), NIST Standard Reference Database 126 (2004),
// https://www.nist.gov/pml/x-ray-mass-attenuation-coefficients. Columns: photon energy (NIST gives
// MeV; here keV) and μ/ρ in cm²/g, every grid point from 10 to 150 keV. Elements: Table 3
// (ElemTab/z13, z26, z29, z53, z74); compounds and mixtures: Table 4 (ComTab/water, blood, tissue, bone, air).

// NIST's standard grid of 10–150 keV; the compounds here have no edge in this range (copper's K
// edge, 8.979 keV, and aluminium's, 1.560 keV, lie below it).
constexpr double StandardGridKeV[] = { 10, 15, 20, 30, 40, 50, 60, 80, 100, 150 };

// Water, liquid.
constexpr double WaterMu[] = { 5.329, 1.673, 0.8096, 0.3756, 0.2683, 0.2269, 0.2059, 0.1837, 0.1707, 0.1505 };
// Blood, whole (ICRU-44).
constexpr double BloodMu[] = { 5.519, 1.744, 0.8428, 0.3852, 0.2715, 0.2278, 0.2057, 0.1827, 0.1695, 0.1492 };
// Tissue, soft (ICRU-44).
constexpr double SoftTissueMu[] = { 5.379, 1.699, 0.8230, 0.3790, 0.2688, 0.2264, 0.2048, 0.1823, 0.1693, 0.1492 };
// Bone, cortical (ICRU-44).
constexpr double CorticalBoneMu[] = { 28.51, 9.032, 4.001, 1.331, 0.6655, 0.4242, 0.3148, 0.2229, 0.1855, 0.1480 };
// Aluminium, Z = 13.
constexpr double AluminiumMu[] = { 26.23, 7.955, 3.441, 1.128, 0.5685, 0.3681, 0.2778, 0.2018, 0.1704, 0.1378 };
// Copper, Z = 29 (above its K edge throughout).
constexpr double CopperMu[] = { 215.9, 74.05, 33.79, 10.92, 4.862, 2.613, 1.593, 0.7630, 0.4584, 0.2217 };
// Air, dry (near sea level).
constexpr double AirMu[] = { 5.120, 1.614, 0.7779, 0.3538, 0.2485, 0.2080, 0.1875, 0.1662, 0.1541, 0.1356 };
// Air, dry: mass energy-absorption coefficient μ_en/ρ (for air kerma).
constexpr double AirMuEn[] = { 4.742, 1.334, 0.5389, 0.1537, 0.06833, 0.04098, 0.03041, 0.02407, 0.02325, 0.02496 };

// Iodine, Z = 53, with its K edge at 33.1694 keV as two entries (below, then above the edge).
constexpr double IodineGridKeV[] = { 10, 15, 20, 30, IodineKEdgeKeV, IodineKEdgeKeV, 40, 50, 60, 80, 100, 150 };
constexpr double IodineMu[] = { 162.6, 55.12, 25.43, 8.561, 6.553, 35.82, 22.10, 12.32, 7.579, 3.510, 1.942, 0.6978 };

// Iron, Z = 26 (above its K edge, 7.112 keV, throughout).
constexpr double IronMu[] = { 170.6, 57.08, 25.68, 8.176, 3.629, 1.958, 1.205, 0.5952, 0.3717, 0.1964 };

// Tungsten, Z = 74: its three L edges (10.2068, 11.5440, 12.0998 keV) and its K edge (69.525 keV),
// each as two entries, and NIST's points between them.
constexpr double TungstenGridKeV[] = {
  10, 10.2068, 10.2068, 10.8548, 11.5440, 11.5440, 11.8186, 12.0998, 12.0998, 15,
  20, 30,      40,      50,      60,      69.525,  69.525,  80,      100,     150
};
constexpr double TungstenMu[] = { 96.91, 92.01, 233.4, 198.3, 168.9, 231.2, 226.8, 206.5, 238.2, 138.9,
                                  65.73, 22.73, 10.67, 5.949, 3.713, 2.552, 11.23, 7.810, 4.438, 1.581 };

template<std::size_t N>
AttenuationTable
MakeTable(const double (&energies)[N], const double (&values)[N])
{
  return AttenuationTable { energies, values, N };
}

void
CheckEnergy(double energyKeV)
{
  // The NIST table's range.
  RequireInRange("energy_keV",
                 energyKeV,
                 ValueRange::Closed(MinimumTabulatedEnergyKeV, MaximumTabulatedEnergyKeV),
                 "a photon energy",
                 "keV");
}

std::string
Normalised(const std::string & name)
{
  std::string result;
  for (char c : name)
  {
    const auto u = static_cast<unsigned char>(c);
    result.push_back((c == '-' || c == ' ') ? '_' : static_cast<char>(std::tolower(u)));
  }
  return result;
}

} // namespace

const char *
ToString(Material material)
{
  switch (material)
  {
    case Material::Water:
      return "water";
    case Material::Blood:
      return "blood";
    case Material::SoftTissue:
      return "soft_tissue";
    case Material::CorticalBone:
      return "cortical_bone";
    case Material::Iodine:
      return "iodine";
    case Material::Aluminium:
      return "aluminium";
    case Material::Copper:
      return "copper";
    case Material::Air:
      return "air";
    case Material::Iron:
      return "iron";
    case Material::Tungsten:
      return "tungsten";
  }
  return "unknown";
}

Material
MaterialFromString(const std::string & name)
{
  const std::string key = Normalised(name);
  for (Material m : AllMaterials)
  {
    if (key == ToString(m))
    {
      return m;
    }
  }
  if (key == "aluminum")
  {
    return Material::Aluminium;
  }
  if (key == "bone")
  {
    return Material::CorticalBone;
  }
  if (key == "softtissue" || key == "tissue")
  {
    return Material::SoftTissue;
  }
  std::ostringstream problem;
  problem << "unknown material '" << name << "'; expected one of";
  for (Material m : AllMaterials)
  {
    problem << ' ' << ToString(m);
  }
  throw InputError("", "material", problem.str());
}

AttenuationTable
NistTable(Material material)
{
  switch (material)
  {
    case Material::Water:
      return MakeTable(StandardGridKeV, WaterMu);
    case Material::Blood:
      return MakeTable(StandardGridKeV, BloodMu);
    case Material::SoftTissue:
      return MakeTable(StandardGridKeV, SoftTissueMu);
    case Material::CorticalBone:
      return MakeTable(StandardGridKeV, CorticalBoneMu);
    case Material::Iodine:
      return MakeTable(IodineGridKeV, IodineMu);
    case Material::Aluminium:
      return MakeTable(StandardGridKeV, AluminiumMu);
    case Material::Copper:
      return MakeTable(StandardGridKeV, CopperMu);
    case Material::Air:
      return MakeTable(StandardGridKeV, AirMu);
    case Material::Iron:
      return MakeTable(StandardGridKeV, IronMu);
    case Material::Tungsten:
      return MakeTable(TungstenGridKeV, TungstenMu);
  }
  throw std::logic_error("NistTable: unknown material");
}

double
LogLogInterpolate(const double * energies, const double * values, std::size_t n, double e)
{
  // upper_bound: the first grid energy strictly above e; at an edge (two equal energies) an e equal
  // to the edge therefore lands on the segment that starts at the above-edge entry.
  std::size_t upper = static_cast<std::size_t>(std::upper_bound(energies, energies + n, e) - energies);
  upper = std::clamp<std::size_t>(upper, 1, n - 1);
  const std::size_t lower = upper - 1;
  if (e == energies[lower])
  {
    return values[lower];
  }
  if (e == energies[upper])
  {
    return values[upper];
  }
  const double x0 = std::log(energies[lower]);
  const double x1 = std::log(energies[upper]);
  const double y0 = std::log(values[lower]);
  const double y1 = std::log(values[upper]);
  return std::exp(y0 + (std::log(e) - x0) * (y1 - y0) / (x1 - x0));
}

double
MassAttenuation(Material material, double energyKeV)
{
  CheckEnergy(energyKeV);
  const AttenuationTable table = NistTable(material);
  return LogLogInterpolate(table.energiesKeV, table.massAttenuation, table.size, energyKeV);
}

double
AirMassEnergyAbsorption(double energyKeV)
{
  CheckEnergy(energyKeV);
  return LogLogInterpolate(StandardGridKeV, AirMuEn, std::size(StandardGridKeV), energyKeV);
}

double
NominalDensity(Material material)
{
  // NIST SRD 126, Table 2 (compounds) and Table 1 (elements).
  switch (material)
  {
    case Material::Water:
      return 1.0;
    case Material::Blood:
      return 1.06;
    case Material::SoftTissue:
      return 1.06;
    case Material::CorticalBone:
      return 1.92;
    case Material::Iodine:
      return 4.93;
    case Material::Aluminium:
      return 2.699;
    case Material::Copper:
      return 8.96;
    case Material::Air:
      return 1.20479e-3;
    case Material::Iron:
      return 7.874;
    case Material::Tungsten:
      return 19.3;
  }
  throw std::logic_error("NominalDensity: unknown material");
}

double
LinearAttenuation(Material material, double energyKeV, double densityGPerCm3)
{
  RequireInRange("density", densityGPerCm3, ValueRange::AtLeast(0), "a density", "g/cm^3");
  // cm²/g · g/cm³ = cm⁻¹; /10 → mm⁻¹.
  return MassAttenuation(material, energyKeV) * densityGPerCm3 / 10.0;
}

double
IodinatedBloodMu(double iodineMgPerMl, double energyKeV)
{
  RequireInRange("iodine_mg_per_ml", iodineMgPerMl, ValueRange::AtLeast(0), "an iodine concentration", "mgI/ml");
  const double iodineGPerMl = iodineMgPerMl / 1000.0;
  const double muPerCm = iodineGPerMl * MassAttenuation(Material::Iodine, energyKeV) +
                         NominalDensity(Material::Blood) * MassAttenuation(Material::Blood, energyKeV);
  return muPerCm / 10.0;
}

} // namespace vdrr
