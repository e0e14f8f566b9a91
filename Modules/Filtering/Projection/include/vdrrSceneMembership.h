#ifndef vdrrSceneMembership_h
#define vdrrSceneMembership_h

#include "vdrrGeneralizedCylinder.h"
#include "vdrrSectionIndex.h"

#include <vector>

namespace vdrr
{

/** \class SceneMembership
 * \brief The exactly-once rule of Documentation/Method.md §6 as point queries, for every projector that samples
 * points.
 *
 * A point x of the scene is rendered by exactly one section: the first rendered section (in global
 * order) that contains x and whose object's CSG expression contains x, provided that no earlier
 * object's expression contains x. Accept() answers for a section known to contain x (what a
 * projector that scans section by section asks); MuAt() finds that section and returns its μ (what
 * a voxeliser asks). Both look only at the sections a SectionIndex lists for x.
 *
 * The scene and the index must outlive this object. Queries are const and thread-safe.
 */
class SceneMembership
{
public:
  /** \param exclusion  false is the point sampler's debugging mode: a section then accepts every
   * interior point that its object's expression contains, whatever was rendered before. */
  SceneMembership(const CompiledScene & scene, const SectionIndex & index, bool exclusion = true);

  /** Whether section `s`, which contains x, renders x. */
  bool Accept(const Section & s, const Eigen::Vector3d & x) const
  {
    if (!m_Exclusion)
    {
      return m_Scene.Objects()[s.object].pureUnion || EvaluateObject(s.object, x, s.cylinder);
    }
    const auto [first, last] = m_Index.Candidates(x);
    if (m_UnionUpTo[s.object])
    {
      // Rendered before = inside any earlier (rendered) section.
      for (const int * c = first; c != last && *c < s.order; ++c)
      {
        const Section & other = m_Sections[*c];
        if (other.rendered && other.Contains(x))
        {
          return false;
        }
      }
      return true;
    }
    return AcceptGeneral(s, x, first, last);
  }

  /** The index (= order) of the section that renders x, or -1 when x is outside the scene. Needs
   * the exclusion rule, without which a point may be rendered by several sections. */
  int RenderingSection(const Eigen::Vector3d & x) const
  {
    const auto [first, last] = m_Index.Candidates(x);
    for (const int * c = first; c != last; ++c)
    {
      const Section & s = m_Sections[*c];
      if (!s.rendered || !s.Contains(x))
      {
        continue;
      }
      // Every earlier candidate has been found not to contain x, so while all objects so far are
      // plain unions the first section that contains x renders it (Accept() would say so).
      if (m_UnionUpTo[s.object] || Accept(s, x))
      {
        return *c;
      }
    }
    return -1;
  }

  /** μ at x (mm⁻¹): that of the cylinder whose section renders x times the section's muScale, 0
   * outside the scene. Without
   * exclusion, the sum over every section that accepts x, as the debugging mode renders it. */
  double MuAt(const Eigen::Vector3d & x) const
  {
    if (m_Exclusion)
    {
      const int s = RenderingSection(x);
      return s < 0 ? 0.0 : m_CylinderMu[m_Sections[s].cylinder] * m_Sections[s].muScale;
    }
    double mu = 0;
    const auto [first, last] = m_Index.Candidates(x);
    for (const int * c = first; c != last; ++c)
    {
      const Section & s = m_Sections[*c];
      if (s.rendered && s.Contains(x) && Accept(s, x))
      {
        mu += m_CylinderMu[s.cylinder] * s.muScale;
      }
    }
    return mu;
  }

  bool GetExclusion() const { return m_Exclusion; }

private:
  /** Full rule: not in an earlier rendered section of this object, not in any earlier object's
   * expression, and inside this object's expression. */
  bool AcceptGeneral(const Section & s, const Eigen::Vector3d & x, const int * first, const int * last) const;

  bool EvaluateObject(int object, const Eigen::Vector3d & x, int knownCylinder) const;

  const CompiledScene & m_Scene;
  const std::vector<Section> & m_Sections;
  const SectionIndex & m_Index;
  bool m_Exclusion;
  std::vector<bool> m_UnionUpTo; ///< objects 0..o are all plain unions
  std::vector<double> m_CylinderMu;
};

} // namespace vdrr

#endif
