#ifndef vdrrSpectrum_h
#define vdrrSpectrum_h

#include "vdrrMaterials.h"

#include <cstddef>
#include <vector>

namespace vdrr
{

/** \class Spectrum
 * \brief An X-ray tube spectrum: photon energies (keV, ascending) with photon-fluence weights that
 * sum to 1, and the width of the continuum's energy bins (0 for a monochromatic beam).
 *
 * Tungsten() is a model, not a measurement. Its limits, honestly:
 * - Bremsstrahlung by Kramers' law for a thick target, photons per energy interval
 *   Φ(E) ∝ (kVp − E)/E, integrated exactly over each bin (a bin's photons sit at their mean
 *   energy), times the anode's self-filtration exp(−μ_W(E)·d) with one effective tungsten path
 *   d = 8 μm (NIST μ_W, K edge included): photons produced at a mean depth of about 1.7 μm leaving
 *   a 12° anode. d is chosen so that 80 kVp with 2.5 mm Al has a first HVL of 2.9 mm Al, close to
 *   IEC 61267's RQR 6 (80 kV, 3.01 mm Al); then 60, 100, 120 kVp give 2.25, 3.6, 4.3 mm Al, the
 *   usual figures for a 2.5 mm Al tube. One path for all energies and kVp is a simplification
 *   (the production depth grows with kVp; the heel effect makes the spectrum vary across the
 *   field): compare with SpekCalc/SpekPy or TASMIP when a spectrum must be right to a few per cent.
 * - Tungsten K lines, added when kVp > 69.525 keV (the W K edge): Kα1 59.32 keV, Kα2 57.98 keV,
 *   Kβ 67.2 keV (Kβ1,3 and Kβ2 together), relative intensities 1 : 0.58 : 0.40. Their photons
 *   total a fraction f_K of the unfiltered bremsstrahlung photons (≥ 15 keV) with
 *   f_K = 0.05 · [(U − 1)/(U₁₀₀ − 1)]^1.63 · B(100)/B(kVp), U = kVp/69.525: Green and Cosslett's
 *   yield (U − 1)^1.63 over the Kramers total B(V) = V·ln(V/15) − (V − 15), anchored at 5 % at
 *   100 kVp (textbook figures for a filtered beam are about 10 % at 100 kVp). Good to a factor
 *   of about 2; the lines matter little for iodine contrast.
 * - The filtration (inherent plus added, as mm Al and mm Cu) attenuates the beam by
 *   exp(−μ_Al·t_Al − μ_Cu·t_Cu). Energies below 15 keV are dropped: no filtered tube beam has them.
 * - Energies and fluences are on-axis and at one tube output; no tube current or exposure time:
 *   the number of quanta is the detector's business (DetectorParameters::photonsPerPixel).
 */
class Spectrum
{
public:
  /** Weights are normalised to sum 1. Throws vdrr::InputError for empty or mismatched vectors,
   * energies outside [10, 150] keV or not ascending, negative weights or a zero sum. */
  Spectrum(std::vector<double> energiesKeV, std::vector<double> weights, double binWidthKeV);

  /** A single energy, weight 1 (bin width 0). */
  static Spectrum Monochromatic(double energyKeV);

  /** Tungsten-anode spectrum (see the class comment) at a tube voltage in (20, 150] kV, total
   * filtration in mm Al and mm Cu (each >= 0), bins of binKeV in (0, 10] from 15 keV to kVp.
   * Typical cardiac setting: Tungsten(80, 3.5, 0.2). */
  static Spectrum Tungsten(double kVp, double mmAl, double mmCu, double binKeV = 1.0);

  /** The beam after a slab of material (thickness in mm at its nominal density): weights times
   * exp(−μ t), renormalised. */
  Spectrum Filtered(Material material, double thicknessMm) const;

  const std::vector<double> & EnergiesKeV() const { return m_Energies; }
  const std::vector<double> & Weights() const { return m_Weights; }
  double BinWidthKeV() const { return m_BinWidth; }
  std::size_t Size() const { return m_Energies.size(); }

  /** Photon-fluence mean energy Σ w·E (keV). */
  double MeanEnergy() const;

  /** First half-value layer in mm of aluminium: the thickness that halves the air kerma
   * K ∝ Σ w·E·(μ_en/ρ)_air(E) (NIST μ_en/ρ of dry air). */
  double FirstHvlMmAl() const;

  /** The energy (keV) of the monoenergetic beam with the same first Al half-value layer:
   * μ_Al(E_eff) = ln 2 / HVL. */
  double EffectiveEnergy() const;

private:
  std::vector<double> m_Energies;
  std::vector<double> m_Weights;
  double m_BinWidth = 0;
};

} // namespace vdrr

#endif
