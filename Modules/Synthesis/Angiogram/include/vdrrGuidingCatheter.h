#ifndef vdrrGuidingCatheter_h
#define vdrrGuidingCatheter_h

#include "vdrrGeneralizedCylinder.h"
#include "vdrrScene.h"

#include <string>
#include <vector>

namespace vdrr
{

/** \struct CatheterParameters
 * \brief A guiding catheter engaged in the ostium of the tree, as in every diagnostic coronary
 * angiogram: the contrast is injected through it, so its lumen is as dark as the vessels, and its
 * braided wall is seen even where it is flushed.
 *
 * It is two scene objects on the material seam, with no special case in any projector: its lumen,
 * of material "iodine" at the injected concentration, and its wall, of material "iron" at the
 * braid's share of the wall (a stainless-steel braid inside a polymer that attenuates like the
 * tissue it displaces, so only the steel is counted). Sizes: `french` sets the outer diameter
 * (1 F = 1/3 mm; a 6 F guide is 2.0 mm), the lumen is `lumenFraction` of it (a 6 F guide's 0.070"
 * lumen is 0.89 of its diameter). */
struct CatheterParameters
{
  bool enabled = true;
  double french = 6;               ///< outer diameter in French, [4, 10]
  double lumenFraction = 0.89;     ///< inner diameter / outer diameter
  double braidFraction = 0.3;      ///< volume fraction of the wall that is stainless steel
  double engagementMm = 2;         ///< how far the tip reaches into the ostium along the vessel
  double ascendingLengthMm = 110;  ///< from the aortic root to the top of the arch
  double descendingLengthMm = 260; ///< from the arch down the descending aorta
  /** Contrast refluxing into the aortic root while injecting (vdrrAorticReflux.h), as a fraction of
   * the injected concentration at the cloud's core; 0 (the default): none. */
  double reflux = 0;

  /** Throws vdrr::InputError naming the settings key (`devices.catheter_french`) for a value out of
   * its range. */
  void Validate() const;
};

/** The names of the catheter's two objects and cylinders, for labels and centrelines. */
constexpr const char * CatheterLumenName = "catheter_lumen";
constexpr const char * CatheterWallName = "catheter";

/** The aortic root beside a coronary ostium (patient coordinates, LPS, mm): its centre, about
 * 15 mm from the ostium opposite the vessel, the ascending aorta's direction (upward, to the
 * patient's right and forward) and the unit vector across the root, from its centre toward the
 * ostium's side. `direction` is the vessel's tangent at the ostium. The catheter's path and the
 * reflux cloud are both laid out on it. */
struct AorticRootFrame
{
  Eigen::Vector3d centre;
  Eigen::Vector3d ascending;
  Eigen::Vector3d across;
};
AorticRootFrame AorticRoot(const Eigen::Vector3d & ostium, const Eigen::Vector3d & direction);

/** The catheter's centreline in patient coordinates (LPS, mm), tip first: engaged `engagementMm`
 * into the ostium at `ostium` (the root's first centreline point) along `direction` (the root's
 * tangent there, into the vessel); back out through the coronary sinus to the aortic root, which
 * lies about 15 mm from the ostium opposite the vessel; then, as a Judkins-shaped guide lies, up
 * the ascending aorta (superior, to the patient's right and anterior), over the arch toward the
 * back and the left, and down the descending aorta beside the spine. Points about 10 mm apart,
 * bends of radius well above the catheter's. */
std::vector<Eigen::Vector3d> CatheterCentreline(const Eigen::Vector3d & ostium,
                                                const Eigen::Vector3d & direction,
                                                const CatheterParameters & catheter);

/** The catheter's objects, engaged in the ostium of cylinder `rootCylinder` of `vessels` (counted
 * over all objects in order; the tree's root, VesselTree), lumen first: appended after the vessels,
 * they have the lowest priority, so inside the ostium the vessel's own contrast counts.
 * `iodineMgPerMl` fills the lumen (μ = 1e-4·c, iodine mass thickness per mm). Throws
 * std::invalid_argument when there is no such cylinder. */
std::vector<SceneObject> GuidingCatheter(const Scene & vessels,
                                         int rootCylinder,
                                         const CatheterParameters & catheter,
                                         double iodineMgPerMl);

} // namespace vdrr

#endif
