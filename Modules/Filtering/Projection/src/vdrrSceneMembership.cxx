#include "vdrrSceneMembership.h"

#include <algorithm>

namespace vdrr
{

SceneMembership::SceneMembership(const CompiledScene & scene, const SectionIndex & index, bool exclusion)
  : m_Scene(scene)
  , m_Sections(scene.Sections())
  , m_Index(index)
  , m_Exclusion(exclusion)
{
  // The common case (every object so far a plain union) needs no expression evaluation.
  bool allUnion = true;
  for (const auto & o : scene.Objects())
  {
    allUnion = allUnion && o.pureUnion;
    m_UnionUpTo.push_back(allUnion);
  }
  for (const auto & c : scene.Cylinders())
  {
    m_CylinderMu.push_back(c.Mu());
  }
}

bool
SceneMembership::AcceptGeneral(const Section & s, const Eigen::Vector3d & x, const int * first, const int * last) const
{
  // Cylinders (of objects up to this one) that contain x; a handful at most.
  int inside[64];
  int count = 0;
  inside[count++] = s.cylinder;
  for (const int * c = first; c != last; ++c)
  {
    const Section & other = m_Sections[*c];
    if (other.object > s.object)
    {
      break;
    }
    if (*c == s.order || !other.Contains(x))
    {
      continue;
    }
    if (other.object == s.object && other.rendered && *c < s.order)
    {
      return false;
    }
    if (count < 64 && std::find(inside, inside + count, other.cylinder) == inside + count)
    {
      inside[count++] = other.cylinder;
    }
  }
  const auto contains = [&](int cylinder) { return std::find(inside, inside + count, cylinder) != inside + count; };
  const auto & objects = m_Scene.Objects();
  const auto & cylinderObject = m_Scene.CylinderObject();
  for (int n = 1; n < count; ++n)
  {
    const int o = cylinderObject[inside[n]];
    if (o < s.object && objects[o].expression.Evaluate(contains))
    {
      return false;
    }
  }
  return objects[s.object].expression.Evaluate(contains);
}

bool
SceneMembership::EvaluateObject(int object, const Eigen::Vector3d & x, int knownCylinder) const
{
  // Not a structured binding: C++17 does not let a lambda capture one.
  const std::pair<const int *, const int *> candidates = m_Index.Candidates(x);
  const auto contains = [&](int cylinder)
  {
    if (cylinder == knownCylinder)
    {
      return true;
    }
    for (const int * c = candidates.first; c != candidates.second; ++c)
    {
      if (m_Sections[*c].cylinder == cylinder && m_Sections[*c].Contains(x))
      {
        return true;
      }
    }
    return false;
  };
  return m_Scene.Objects()[object].expression.Evaluate(contains);
}

} // namespace vdrr
