#ifndef vdrrCardiacMotion_h
#define vdrrCardiacMotion_h

#include "vdrrHeartModel.h"
#include "vdrrScene.h"

namespace vdrr
{

/** Contraction of the epicardial surface the coronaries ride on, between end diastole (0) and end
 * systole (1). Typical adult figures: the base descends toward the nearly fixed apex by 10–15% of
 * the long axis, the epicardial radius shrinks by 10–15%, and the apex twists against the base by
 * about 10° (left-ventricular torsion). */
struct CardiacMotionParameters
{
  double heartRate = 70;         ///< beats per minute
  double systoleFraction = 0.35; ///< fraction of the cycle from end diastole to end systole
  double longitudinalShortening = 0.12;
  double radialContraction = 0.12;
  double twistDeg = 10; ///< apex relative to base at end systole

  /** Throws vdrr::InputError naming the settings key (`sequence.bolus.velocity_mm_per_s`, ...) when
   * a value is outside the range AngiogramSettingsKeys() gives it. */
  void Validate() const;
};

/** Contraction in [0, 1] at `time` s (end diastole at t = 0): a raised cosine up to end systole, and
 * a slower raised cosine back over diastole; smooth and periodic. */
double CardiacContraction(const CardiacMotionParameters & motion, double time);

/** Where a point at end diastole is at contraction `k` in [0, 1]. */
Eigen::Vector3d DeformPoint(const Eigen::Vector3d & x,
                            double k,
                            const HeartModel & heart,
                            const CardiacMotionParameters & motion);

/** The scene moved with the heart: centreline points and Hermite end points are deformed, Hermite
 * tangents mapped by the deformation's Jacobian; radii and μ are kept. */
Scene DeformScene(const Scene & scene, double k, const HeartModel & heart, const CardiacMotionParameters & motion);

} // namespace vdrr

#endif
