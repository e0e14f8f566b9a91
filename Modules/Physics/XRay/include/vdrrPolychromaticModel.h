#ifndef vdrrPolychromaticModel_h
#define vdrrPolychromaticModel_h

#include "vdrrMaterials.h"
#include "vdrrSpectrum.h"

#include <cstddef>
#include <string>
#include <vector>

namespace vdrr
{

/** How the detector weighs a photon of energy E. EnergyIntegrating (flat-panel, image
 * intensifier): signal ∝ E·Φ(E); PhotonCounting: ∝ Φ(E). Both assume every photon is absorbed
 * (no quantum-efficiency curve of the scintillator). */
enum class DetectorResponse
{
  EnergyIntegrating,
  PhotonCounting
};

/** \class PolychromaticModel
 * \brief Combines per-material line integrals over a tube spectrum into a transmission.
 *
 * A ray's material line integrals are mass thicknesses t_m = ∫ρ_m dl in g/cm² (a renderer gets
 * t_m by giving the material's segments μ = ρ·0.1 per mm, i.e. ρ in g/cm³ times the cm-per-mm
 * factor; a line integral in mm⁻¹·mm of such a μ is then g/cm²). The detected transmission is
 *   T = Σ_E w(E)·exp(−Σ_m (μ/ρ)_m(E)·t_m) / Σ_E w(E),
 * w(E) = E·Φ(E) (energy integrating) or Φ(E) (photon counting), Φ the spectrum's fluence weights.
 * For a monochromatic spectrum T = exp(−Σ_m (μ/ρ)_m t_m) to round-off. The μ/ρ matrix is
 * computed once, at construction, from the MaterialLibrary, so any material registered there (not
 * only the NIST built-ins) can be combined.
 */
class PolychromaticModel
{
public:
  /** Materials by MaterialLibrary name. Throws vdrr::InputError for an empty material list, an
   * unknown name, or a spectrum energy outside a material's table. */
  PolychromaticModel(const Spectrum & spectrum,
                     std::vector<std::string> materials,
                     DetectorResponse response = DetectorResponse::EnergyIntegrating);

  /** The NIST built-ins, by their ToString() names. */
  PolychromaticModel(const Spectrum & spectrum,
                     const std::vector<Material> & materials,
                     DetectorResponse response = DetectorResponse::EnergyIntegrating);

  std::size_t NumberOfMaterials() const { return m_Materials.size(); }
  std::size_t NumberOfEnergies() const { return m_Weights.size(); }
  /** The materials' MaterialLibrary names, in the order of the mass thicknesses. */
  const std::vector<std::string> & Materials() const { return m_Materials; }
  const std::vector<double> & EnergiesKeV() const { return m_Energies; }
  /** The detected weights w(E), normalised to sum 1. */
  const std::vector<double> & DetectedWeights() const { return m_Weights; }
  /** (μ/ρ) in cm²/g of material m at energy index e. */
  double MassAttenuation(std::size_t e, std::size_t m) const { return m_MassAttenuation[e * m_Materials.size() + m]; }

  /** T for one ray; massThickness holds one t_m (g/cm²) per material, in Materials() order. */
  double Transmission(const double * massThickness) const;

  /** −ln T: the line integral a monochromatic renderer would have produced. */
  double EffectiveLineIntegral(const double * massThickness) const;

  /** T for count rays at once: massThickness[m] points to count values of material m (one image per
   * material); transmission receives count values. The inner loops run over rays, so they
   * vectorise; accumulation is in double. */
  void Transmission(const float * const * massThickness, std::size_t count, float * transmission) const;

  /** −ln T for count rays at once (same layout). */
  void EffectiveLineIntegral(const float * const * massThickness, std::size_t count, float * lineIntegral) const;

private:
  void Combine(const float * const * massThickness, std::size_t count, float * out, bool logarithm) const;

  std::vector<std::string> m_Materials;
  std::vector<double> m_Energies;
  std::vector<double> m_Weights;
  std::vector<double> m_MassAttenuation; // [energy][material]
};

} // namespace vdrr

#endif
