#ifndef vdrrGuidewire_h
#define vdrrGuidewire_h

#include "vdrrScene.h"
#include "vdrrVesselTree.h"

#include <vector>

namespace vdrr
{

/** \struct GuidewireParameters
 * \brief A coronary guidewire, as in an intervention: out of the guiding catheter's tip, down the
 * tree's longest path (in an LCA usually the LAD) to 3 mm short of its end.
 *
 * Two scene objects on the material seam: the wire (a stainless core in a polymer coat, material
 * "iron" at `fill` of the steel's density) and its radiopaque tip coil, the last `tipLengthMm`, of
 * material "tungsten" at `fill` of its density (platinum tips attenuate within about 10% of it). A
 * 0.014" wire is 0.36 mm across. It follows the vessels' centrelines, so it moves with them. */
struct GuidewireParameters
{
  bool enabled = false;
  double diameterMm = 0.36; ///< 0.014"
  double fill = 0.5;        ///< share of the wire's cross-section that is metal
  double tipLengthMm = 30;  ///< the radiopaque tip

  /** Throws vdrr::InputError naming the field (`guidewire.diameter_mm`) for a value out of range. */
  void Validate() const;
};

/** The names of the wire's two objects and cylinders. */
constexpr const char * GuidewireName = "guidewire";
constexpr const char * GuidewireTipName = "guidewire_tip";

/** The centreline of the tree's longest path, root first, a point every `step` mm: along each
 * cylinder of the path from its start to where the next one leaves it, the last to `endMarginMm`
 * before its end. `tree` is the VesselTree of `vessels` (or of the scene they were moved from: the
 * cylinders must be the same, in the same order). */
std::vector<Eigen::Vector3d> LongestPathCentreline(const Scene & vessels,
                                                   const VesselTree & tree,
                                                   double step = 2,
                                                   double endMarginMm = 3);

/** The wire's objects, wire then tip; empty when the path is shorter than 2 mm. */
std::vector<SceneObject> Guidewire(const Scene & vessels, const VesselTree & tree, const GuidewireParameters & wire);

} // namespace vdrr

#endif
