#ifndef vdrrRayIntegrator_h
#define vdrrRayIntegrator_h

#include "vdrrGeneralizedCylinder.h"
#include "vdrrRayInterval.h"
#include "vdrrSmallSort.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace vdrr
{

/** Where a ray crosses one section: [tIn, tOut] along it. */
struct RayHit
{
  double tIn, tOut;
  int section;
};

/** The first point of a ray in the rendered scene (ProjectionTarget::firstHitDepth/Cylinder). */
struct FirstHitLabel
{
  double depth = 0;
  int cylinder = -1;
};

/** \class RayIntegrator
 * \brief The exact projector's per-ray rule (Documentation/Method.md §6, §8): from the sections one ray crosses,
 * its line integral Σ μ·L and its first-hit label, after CSG and first-wins priority.
 *
 * The intervals of one cylinder are merged into a sorted list, an object's CSG expression is
 * evaluated as 1-D interval algebra on those lists (vdrrRayInterval.h), and objects combine by the
 * first-wins priority of §6: a point takes the μ of the first object whose expression contains it
 * and, within that object, of its first rendered cylinder that contains it. A cylinder whose
 * sections share one muScale has it folded into its μ; one whose scale varies (a bolus front) is
 * claimed section by section. A scene of plain unions with one μ (a coronary tree) takes a fast
 * path: μ times the length of the union.
 *
 * Each claim belongs to one cylinder, and so to its object's material (CompiledScene::Materials()):
 * SumByMaterial() also adds every claim to its material's sum, so the per-material line integrals
 * come from the same rule as the total, with no second pass.
 *
 * Where the hits come from is not its business: a candidate search (vdrrSectionCandidateSearch.h)
 * writes them into Scratch::hits in any order. It keeps no state between rays; each task owns a
 * Scratch, so rays are traced in parallel and each gives the same number whatever the order. */
class RayIntegrator
{
public:
  /** A cylinder's merged intervals, pool[begin, end), and its hits, hits[hitBegin, hitEnd) in
   * section order. */
  struct Group
  {
    int cylinder;
    std::uint32_t begin, end;
    std::uint32_t hitBegin, hitEnd;
  };

  /** Per-task buffers, reused from ray to ray. */
  struct Scratch
  {
    std::vector<RayHit> hits;
    RayIntervalList pool;
    std::vector<Group> groups;
    std::vector<int> groupOf; ///< cylinder → index into groups, −1 when the ray misses it
    RayIntervalList covered, next, object, available;
    std::vector<RayIntervalList> temporaries;

    Scratch(std::size_t cylinders, unsigned expressionDepth);
    std::size_t Bytes() const;
  };

  /** The scene must outlive the integrator. */
  explicit RayIntegrator(const CompiledScene & scene);

  Scratch MakeScratch() const { return Scratch(m_Mu.size(), m_ExpressionDepth); }

  /** Σ μ·L over the first n intervals of s.hits (any order). */
  double Sum(Scratch & s, std::size_t n) const
  {
    if (n == 0)
    {
      return 0;
    }
    if (m_UniformMu)
    {
      return m_Mu.front() * UnionLength(s.hits.data(), s.hits.data() + n);
    }
    return Combine(s, n, nullptr);
  }

  /** Sum(s, n), with each material's share of it added to materialSums[m] (one entry per
   * CompiledScene::Materials() entry; claims of cylinders without a material are added to none).
   * The returned total is Sum()'s, to the last bit. */
  double SumByMaterial(Scratch & s, std::size_t n, double * materialSums) const;

  /** The first point of the first n intervals of s.hits (any order) in the rendered scene, and the
   * cylinder that gives it its μ by first-wins. Geometry only: μ and muScale play no part. The
   * cylinder is the one that claims the points just after the first point, so that a tie at the
   * entry point (two cylinders entering together) goes to the first in priority order. */
  void FirstHit(Scratch & s, std::size_t n, FirstHitLabel & label) const;

private:
  /** Length of the union of [first, last), which it may reorder. */
  static double UnionLength(RayHit * first, RayHit * last)
  {
    // The common case needs no sort: a ray crossing one vessel meets consecutive sections whose
    // intervals chain up (in either direction along the ray) into one piece.
    {
      double lo = first->tIn;
      double hi = first->tOut;
      const RayHit * h = first + 1;
      for (; h < last && h->tIn <= hi && h->tOut >= lo; ++h)
      {
        lo = std::min(lo, h->tIn);
        hi = std::max(hi, h->tOut);
      }
      if (h == last)
      {
        return hi - lo;
      }
    }
    SmallSort(first, last, [](const RayHit & a, const RayHit & b) { return a.tIn < b.tIn; });
    double length = 0;
    double lo = first->tIn;
    double hi = first->tOut;
    for (const RayHit * h = first + 1; h < last; ++h)
    {
      if (h->tIn <= hi)
      {
        hi = std::max(hi, h->tOut);
      }
      else
      {
        length += hi - lo;
        lo = h->tIn;
        hi = h->tOut;
      }
    }
    return length + (hi - lo);
  }

  void BuildGroups(Scratch & s, std::size_t hits) const;
  static void ResetGroups(Scratch & s);
  double ClaimSections(const Group & group, Scratch & s) const;
  double ClaimAvailable(const Group & group, Scratch & s) const;
  /** Σ μ·L after CSG and priority; with materialSums, each cylinder's claim is added to its
   * material's entry too. */
  double Combine(Scratch & s, std::size_t hits, double * materialSums) const;
  /** A cylinder's claim to its material's sum, where there are sums and it has a material. */
  void AddToMaterial(double * materialSums, int cylinder, double claim) const
  {
    if (materialSums != nullptr && m_Material[cylinder] >= 0)
    {
      materialSums[m_Material[cylinder]] += claim;
    }
  }
  void Evaluate(const CompiledExpression & e, unsigned depth, RayIntervalList & out, Scratch & s) const;

  const CompiledScene & m_Scene;
  std::vector<double> m_Mu;    ///< per cylinder: μ, times its muScale unless that varies
  std::vector<char> m_Varying; ///< per cylinder: its sections differ in muScale
  std::vector<char> m_Rendered;
  const std::vector<int> & m_Material; ///< per cylinder: index into the scene's materials, −1 for none
  bool m_AllPureUnion = true;
  bool m_UniformMu = false;
  bool m_UniformMaterial = true; ///< every cylinder has the same material (or every one none)
  unsigned m_ExpressionDepth = 0;
};

} // namespace vdrr

#endif
