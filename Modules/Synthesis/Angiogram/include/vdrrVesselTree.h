#ifndef vdrrVesselTree_h
#define vdrrVesselTree_h

#include "vdrrGeneralizedCylinder.h"

#include <vector>

namespace vdrr
{

/** Where one cylinder sits in its tree. */
struct VesselBranch
{
  int cylinder = -1;
  int parent = -1;             ///< the cylinder it branches from, -1 for a root (an ostium)
  double junctionDistance = 0; ///< mm along the parent where this cylinder starts
  double distanceFromRoot = 0; ///< mm along the tree from the root's start to this cylinder's start
  double length = 0;           ///< mm, along the curve
};

/** \class VesselTree
 * \brief The branching structure of a compiled scene, recovered from its geometry.
 *
 * Scene files and the formats trees arrive in do not all say which vessel feeds which, but a child
 * always starts inside its parent's lumen (Documentation/Formats.md: branches are overlapping unions). So a
 * cylinder's parent is the earlier cylinder of the same object whose lumen contains the child's
 * first centreline point, nearest to its centreline; a cylinder with none is a root. Distances
 * along the tree (for a contrast bolus that travels with the blood) are then sums of arc lengths.
 */
class VesselTree
{
public:
  /** `step`: spacing in mm of the centreline samples searched for the junction. */
  explicit VesselTree(const CompiledScene & scene, double step = 0.25);

  const std::vector<VesselBranch> & Branches() const { return m_Branches; }

  /** Distance in mm along the tree from the root to the point at distance z along cylinder c. */
  double DistanceFromRoot(int cylinder, double z) const { return m_Branches.at(cylinder).distanceFromRoot + z; }

  /** The largest distance from a root to the end of any cylinder. */
  double MaximumDistance() const;

private:
  std::vector<VesselBranch> m_Branches;
};

} // namespace vdrr

#endif
