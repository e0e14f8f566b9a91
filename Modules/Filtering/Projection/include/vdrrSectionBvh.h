#ifndef vdrrSectionBvh_h
#define vdrrSectionBvh_h

#include "vdrrSection.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace vdrr
{

/** A ray prepared for box tests: origin, reciprocal direction and parameter range. */
struct BvhRay
{
  double origin[3];
  double inverse[3]; ///< 1/d, with zero components replaced by a tiny signed value (no 0·∞)
  double tMin, tMax;

  BvhRay(const Eigen::Vector3d & o, const Eigen::Vector3d & d, double t0, double t1)
    : tMin(t0)
    , tMax(t1)
  {
    for (int a = 0; a < 3; ++a)
    {
      origin[a] = o[a];
      const double component = d[a] != 0 ? d[a] : 1e-300;
      inverse[a] = 1 / component;
    }
  }
};

/** \class SectionBvh
 * \brief A bounding volume hierarchy over boxes (the sections' Section::Bounds()), for the exact
 * projector's ray queries (Documentation/Method.md §8 [beyond]).
 *
 * Built top-down by the surface area heuristic over 16 bins per axis, with a median split where the
 * bins cannot separate the boxes; stored flat in depth-first order (an inner node's left child is
 * the next node). A leaf lists entries that carry their item's own box, tested before the item is
 * reported, so a query returns exactly the items whose boxes the ray meets. Boxes are stored in
 * float rounded outward, so that a box test never misses (it may accept a box grazed within float
 * round-off). The build is sequential and deterministic: the same boxes give the same tree.
 */
class SectionBvh
{
public:
  struct Node
  {
    float lower[3];
    std::uint32_t index; ///< leaf: first of its Entries(); inner node: the right child; entry: the item
    float upper[3];
    std::uint32_t count; ///< leaf: number of entries (> 0); inner node: 0; entry: 1
  };

  SectionBvh() = default;
  explicit SectionBvh(const std::vector<Eigen::AlignedBox3d> & boxes, unsigned maximumLeafSize = 4);
  explicit SectionBvh(const std::vector<Section> & sections, unsigned maximumLeafSize = 4);

  const std::vector<Node> & Nodes() const { return m_Nodes; }
  /** One per item, grouped by leaf: the item's box and its index into the boxes given. */
  const std::vector<Node> & Entries() const { return m_Entries; }
  unsigned Depth() const { return m_Depth; }
  std::size_t MemoryBytes() const { return (m_Nodes.capacity() + m_Entries.capacity()) * sizeof(Node); }

  /** Whether the ray meets a node's box for some t in [tMin, tMax]. */
  static bool Hits(const Node & n, const BvhRay & r)
  {
    double enter = r.tMin;
    double exit = r.tMax;
    for (int a = 0; a < 3; ++a)
    {
      const double t0 = (static_cast<double>(n.lower[a]) - r.origin[a]) * r.inverse[a];
      const double t1 = (static_cast<double>(n.upper[a]) - r.origin[a]) * r.inverse[a];
      enter = std::max(enter, std::min(t0, t1));
      exit = std::min(exit, std::max(t0, t1));
    }
    return enter <= exit;
  }

  /** Calls visit(item) for every item whose box the ray meets, in a fixed order. */
  template<typename TVisitor>
  void Traverse(const BvhRay & ray, TVisitor && visit) const
  {
    if (m_Nodes.empty())
    {
      return;
    }
    std::uint32_t stack[MaximumDepth + 2];
    int top = 0;
    std::uint32_t node = 0;
    for (;;)
    {
      const Node & n = m_Nodes[node];
      if (Hits(n, ray))
      {
        if (n.count == 0)
        {
          stack[top++] = n.index;
          ++node;
          continue;
        }
        for (const Node *e = m_Entries.data() + n.index, *end = e + n.count; e != end; ++e)
        {
          if (Hits(*e, ray))
          {
            visit(static_cast<int>(e->index));
          }
        }
      }
      if (top == 0)
      {
        return;
      }
      node = stack[--top];
    }
  }

  /** The items whose boxes the ray origin + t·direction, t ∈ [tMin, tMax], meets, sorted. */
  std::vector<int> Intersect(const Eigen::Vector3d & origin,
                             const Eigen::Vector3d & direction,
                             double tMin,
                             double tMax) const;

  /** Depth limit of the build (a deeper node becomes a leaf), which bounds the traversal stack. */
  static constexpr unsigned MaximumDepth = 60;

private:
  struct Build;

  std::vector<Node> m_Nodes;
  std::vector<Node> m_Entries;
  unsigned m_Depth = 0;
};

} // namespace vdrr

#endif
