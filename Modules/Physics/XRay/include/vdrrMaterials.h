#ifndef vdrrMaterials_h
#define vdrrMaterials_h

#include <cstddef>
#include <string>

namespace vdrr
{

/** The materials of a cardiac angiogram and of the tube's filters. Their mass attenuation
 * coefficients are NIST's (see MassAttenuation); the compositions are those of NIST's tables:
 * Water (liquid), Blood (whole blood, ICRU-44), SoftTissue (soft tissue, ICRU-44), CorticalBone
 * (cortical bone, ICRU-44), Iodine (Z = 53), Aluminium (Z = 13), Copper (Z = 29), Air (dry, near
 * sea level), and the devices' metals: Iron (Z = 26: stainless-steel catheter braids and guidewire
 * cores, whose chromium and nickel move μ/ρ by a few per cent either way) and Tungsten (Z = 74:
 * radiopaque guidewire tips and markers; platinum, Z = 78, attenuates within about 10% of it over
 * the spectrum, its K edge at 78.4 keV instead of 69.5). */
enum class Material
{
  Water,
  Blood,
  SoftTissue,
  CorticalBone,
  Iodine,
  Aluminium,
  Copper,
  Air,
  Iron,
  Tungsten
};

/** Every material, in the enum's order (for loops and tests). */
constexpr Material AllMaterials[] = { Material::Water,        Material::Blood,  Material::SoftTissue,
                                      Material::CorticalBone, Material::Iodine, Material::Aluminium,
                                      Material::Copper,       Material::Air,    Material::Iron,
                                      Material::Tungsten };

/** Lowest and highest tabulated photon energy (keV). */
constexpr double MinimumTabulatedEnergyKeV = 10.0;
constexpr double MaximumTabulatedEnergyKeV = 150.0;
/** Iodine's K absorption edge (keV), as in NIST's table. */
constexpr double IodineKEdgeKeV = 33.1694;

/** Canonical lower-case name: "water", "blood", "soft_tissue", "cortical_bone", "iodine",
 * "aluminium", "copper", "air", "iron", "tungsten". */
const char * ToString(Material material);

/** Parses a name as ToString writes it (case-insensitive; "-" or " " for "_", "aluminum" and
 * "bone" accepted). Throws vdrr::InputError naming the unknown value and the accepted ones. */
Material MaterialFromString(const std::string & name);

/** Mass attenuation coefficient μ/ρ in cm²/g (total, with coherent scattering) at a photon energy
 * in keV, from J. H. Hubbell and S. M. Seltzer, "Tables of X-Ray Mass Attenuation Coefficients and
 * Mass Energy-Absorption Coefficients", NIST Standard Reference Database 126 (version 1.4, 2004),
 * https://www.nist.gov/pml/x-ray-mass-attenuation-coefficients, Tables 3 and 4. Every NIST grid point
 * in [10, 150] keV is kept, absorption edges as two entries; between points the interpolation is
 * log–log (what NIST recommends: μ/ρ is close to a power law of E between points). At an edge an
 * energy equal to or above the edge takes the above-edge branch. Throws vdrr::InputError for an
 * energy outside [10, 150] keV or NaN. */
double MassAttenuation(Material material, double energyKeV);

/** Density in g/cm³ from NIST's Table 2 (water 1.0, blood 1.06, soft tissue 1.06, cortical bone
 * 1.92, iodine 4.93, aluminium 2.699, copper 8.96, air 1.20479e-3, iron 7.874, tungsten 19.3). */
double NominalDensity(Material material);

/** Linear attenuation coefficient μ = (μ/ρ)·ρ in mm⁻¹ for a density in g/cm³ (the factor 1/10
 * turns cm⁻¹ into mm⁻¹, the unit of a scene's `mu`). Throws vdrr::InputError for a negative or
 * non-finite density. */
double LinearAttenuation(Material material, double energyKeV, double densityGPerCm3);

/** Whole blood with iodinated contrast, μ in mm⁻¹:
 *   μ = [c·(μ/ρ)_I(E) + ρ_blood·(μ/ρ)_blood(E)] / 10,   c in g/ml (= mgI/ml / 1000), ρ_blood = 1.06.
 * Mixture rule: Bragg additivity with partial densities, iodine added on top of blood of unchanged
 * density. This is what a real mixture gives to about 1 %: the contrast medium that replaces blood
 * is iodine plus a carrier (water and the organic part of the molecule, attenuating per gram like
 * blood within a few per cent) whose partial density is itself about 1.06 g/ml (iohexol at 350
 * mgI/ml: density 1.41 g/ml, of which 0.35 g/ml is iodine), so blood of any dilution keeps about
 * 1.06 g/ml of non-iodine matter.
 * At 350 mgI/ml and 60 keV, μ ≈ 0.287 mm⁻¹. Throws vdrr::InputError for a negative concentration. */
double IodinatedBloodMu(double iodineMgPerMl, double energyKeV);

/** One material's NIST table within [10, 150] keV: energies ascending (an edge appears twice,
 * below-edge value first). Pointers to static storage. */
struct AttenuationTable
{
  const double * energiesKeV;
  const double * massAttenuation; // cm²/g
  std::size_t size;
};

AttenuationTable NistTable(Material material);

/** Mass energy-absorption coefficient μ_en/ρ of dry air in cm²/g (same NIST source, Table 4),
 * for air kerma, which defines the half-value layer. Same range and errors as MassAttenuation. */
double AirMassEnergyAbsorption(double energyKeV);

/** Log–log interpolation of a table (energies ascending, duplicates mark an edge; values > 0) at
 * energy e, which must lie within [energies[0], energies[n − 1]]: the segment is the one whose
 * upper end is the first energy above e, so at an edge energy the above-edge branch is used. */
double LogLogInterpolate(const double * energies, const double * values, std::size_t n, double e);

} // namespace vdrr

#endif
