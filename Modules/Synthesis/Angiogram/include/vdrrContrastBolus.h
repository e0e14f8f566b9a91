#ifndef vdrrContrastBolus_h
#define vdrrContrastBolus_h

#include "vdrrScene.h"
#include "vdrrVesselTree.h"

namespace vdrr
{

/** μ per mm of iodine at 1 mg/ml (1e-3 g/cm³ × 0.1): a contrast-filled object's line integral is then
 * its iodine mass thickness in g/cm². */
constexpr double IodineMassThicknessPerMm = 1e-4;

/** A contrast injection as the blood carries it (all times in s, distances in mm along the tree).
 *
 * At the root the concentration rises smoothly (a logistic of width `riseTime`) at `arrivalTime`,
 * stays at `peakConcentration` for `injectionDuration`, then washes out exponentially with time
 * constant `washoutTime`. Downstream, at distance s from the root, the same curve arrives s/velocity
 * later and its front is wider by `dispersion`·s (mixing with unopacified blood). This is the
 * plug-flow-with-dispersion picture of coronary opacification: enough to show the tree filling
 * from the ostium, filled, and washing out, as a clinical run does; it is not a haemodynamic model.
 */
struct BolusParameters
{
  double peakConcentration = 300; ///< mg iodine per ml of blood in a filled vessel
  double arrivalTime = 0.2;       ///< s, when the front's midpoint reaches the root
  double injectionDuration = 2.0; ///< s at full concentration at the root
  double velocity = 150;          ///< mm/s, front speed along the tree
  double riseTime = 0.15;         ///< s, logistic width of the front at the root
  double dispersion = 0.002;      ///< s per mm: widening of the front downstream
  double washoutTime = 0.6;       ///< s, time constant of the washout

  /** Throws vdrr::InputError naming the settings key (`sequence.bolus.velocity_mm_per_s`, ...) when
   * a value is outside the range AngiogramSettingsKeys() gives it. */
  void Validate() const;
};

/** Concentration in mg iodine / ml at `distance` mm from the root at `time` s. */
double BolusConcentration(const BolusParameters & bolus, double distance, double time);

/** Turn a vessel scene into its iodine at `time`: every cylinder gets μ = 0.1·c_peak (c in g/ml),
 * so that its line integral is the iodine mass thickness in g/cm² at peak concentration, and a μ
 * scale profile c(s, t)/c_peak sampled every `step` mm along it (knots along distance). The tree
 * comes from `tree` (VesselTree of the same scene compiled). */
Scene ApplyBolus(const Scene & scene,
                 const VesselTree & tree,
                 const BolusParameters & bolus,
                 double time,
                 double step = 0.5);

/** The same without a bolus: every vessel filled at `concentration` mg/ml (μ = 0.1·c in g/ml). */
Scene FillWithContrast(const Scene & scene, double concentration);

} // namespace vdrr

#endif
