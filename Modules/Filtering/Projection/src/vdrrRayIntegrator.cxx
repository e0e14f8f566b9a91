#include "vdrrRayIntegrator.h"

#include <algorithm>
#include <limits>

namespace vdrr
{

namespace
{
unsigned
ExpressionDepth(const CompiledExpression & e)
{
  unsigned depth = 0;
  for (const auto & a : e.args)
  {
    depth = std::max(depth, 1 + ExpressionDepth(a));
  }
  return depth;
}

} // namespace

RayIntegrator::Scratch::Scratch(std::size_t cylinders, unsigned expressionDepth)
  : groupOf(cylinders, -1)
  , temporaries(2 * (expressionDepth + 1))
{
  hits.resize(64);
  pool.reserve(64);
  groups.reserve(16);
}

std::size_t
RayIntegrator::Scratch::Bytes() const
{
  std::size_t bytes =
    hits.capacity() * sizeof(RayHit) + groups.capacity() * sizeof(Group) + groupOf.capacity() * sizeof(int);
  for (const RayIntervalList * l : { &pool, &covered, &next, &object, &available })
  {
    bytes += l->capacity() * sizeof(RayInterval);
  }
  for (const RayIntervalList & l : temporaries)
  {
    bytes += l.capacity() * sizeof(RayInterval);
  }
  return bytes;
}

RayIntegrator::RayIntegrator(const CompiledScene & scene)
  : m_Scene(scene)
  , m_Material(scene.CylinderMaterial())
{
  const auto & cylinders = scene.Cylinders();
  const auto & sections = scene.Sections();
  bool anyVarying = false;
  for (std::size_t c = 0; c < cylinders.size(); ++c)
  {
    const auto [first, last] = scene.CylinderSections(static_cast<int>(c));
    m_Rendered.push_back(first < last ? sections[first].rendered : false);
    // A cylinder with one muScale throughout (the common case, scale 1) folds it into its μ and
    // keeps the merged-interval path; only a bolus front inside it needs per-section weights.
    const double scale = first < last ? sections[first].muScale : 1.0;
    bool varying = false;
    for (int i = first; i < last; ++i)
    {
      varying = varying || sections[i].muScale != scale;
    }
    anyVarying = anyVarying || varying;
    m_Varying.push_back(varying ? 1 : 0);
    m_Mu.push_back(varying ? cylinders[c].Mu() : cylinders[c].Mu() * scale);
  }
  m_AllPureUnion = true;
  for (const auto & o : scene.Objects())
  {
    m_AllPureUnion = m_AllPureUnion && o.pureUnion;
    m_ExpressionDepth = std::max(m_ExpressionDepth, ExpressionDepth(o.expression));
  }
  // One μ everywhere and nothing but unions: priority cannot change anything, the integral is μ
  // times the length of the union of all the intervals.
  // The muScale of every section is folded into m_Mu, so "one μ" includes one scale.
  m_UniformMu = m_AllPureUnion && !m_Mu.empty() && !anyVarying &&
                std::all_of(m_Mu.begin(), m_Mu.end(), [&](double mu) { return mu == m_Mu.front(); });
  m_UniformMaterial = std::all_of(m_Material.begin(), m_Material.end(), [&](int m) { return m == m_Material.front(); });
}

double
RayIntegrator::SumByMaterial(Scratch & s, std::size_t n, double * materialSums) const
{
  if (n == 0)
  {
    return 0;
  }
  if (m_UniformMu)
  {
    const double p = Sum(s, n);
    if (m_UniformMaterial)
    {
      AddToMaterial(materialSums, 0, p);
    }
    else
    {
      // One μ, several materials: the total stays the union's length (Sum's), the shares need the
      // priority rule.
      Combine(s, n, materialSums);
    }
    return p;
  }
  return Combine(s, n, materialSums);
}

void
RayIntegrator::FirstHit(Scratch & s, std::size_t n, FirstHitLabel & label) const
{
  label = FirstHitLabel {};
  if (n == 0)
  {
    return;
  }
  if (m_AllPureUnion)
  {
    // Everything is rendered and priority is section order: the first point is the smallest
    // entry, and of the sections entering there the lowest in order gives it its μ.
    double t = std::numeric_limits<double>::infinity();
    int order = std::numeric_limits<int>::max();
    for (std::size_t i = 0; i < n; ++i)
    {
      const RayHit & h = s.hits[i];
      if (h.tIn < h.tOut && (h.tIn < t || (h.tIn == t && h.section < order)))
      {
        t = h.tIn;
        order = h.section;
      }
    }
    if (order != std::numeric_limits<int>::max())
    {
      label.depth = t;
      label.cylinder = m_Scene.Sections()[order].cylinder;
    }
    return;
  }
  BuildGroups(s, n);
  // The scene is the union of the objects' sets: the first point is the smallest start of any of
  // them, and it belongs to the first object whose set starts there.
  const std::vector<int> & cylinderObject = m_Scene.CylinderObject();
  double t = std::numeric_limits<double>::infinity();
  std::size_t firstGroup = 0, endGroup = 0;
  for (std::size_t g = 0; g < s.groups.size();)
  {
    const int object = cylinderObject[s.groups[g].cylinder];
    std::size_t end = g;
    while (end < s.groups.size() && cylinderObject[s.groups[end].cylinder] == object)
    {
      ++end;
    }
    Evaluate(m_Scene.Objects()[object].expression, 0, s.object, s);
    for (const RayInterval & i : s.object)
    {
      if (i.lo < i.hi)
      {
        if (i.lo < t)
        {
          t = i.lo;
          firstGroup = g;
          endGroup = end;
        }
        break;
      }
    }
    g = end;
  }
  if (firstGroup < endGroup)
  {
    // Within that object, the first rendered cylinder that contains the points just after t.
    int cylinder = -1;
    for (std::size_t g = firstGroup; g < endGroup && cylinder < 0; ++g)
    {
      const Group & group = s.groups[g];
      if (!m_Rendered[group.cylinder])
      {
        continue;
      }
      for (std::uint32_t i = group.begin; i < group.end; ++i)
      {
        if (s.pool[i].lo <= t && t < s.pool[i].hi)
        {
          cylinder = group.cylinder;
          break;
        }
      }
    }
    label.depth = t;
    label.cylinder = cylinder;
  }
  ResetGroups(s);
}

/** Per cylinder: its sections' intervals, merged (sections are in cylinder order, Documentation/Method.md §6);
 * the hits are left sorted by section. */
void
RayIntegrator::BuildGroups(Scratch & s, std::size_t hits) const
{
  SmallSort(
    s.hits.data(), s.hits.data() + hits, [](const RayHit & a, const RayHit & b) { return a.section < b.section; });
  const std::vector<Section> & sections = m_Scene.Sections();
  s.pool.clear();
  s.groups.clear();
  for (std::size_t i = 0; i < hits;)
  {
    const int cylinder = sections[s.hits[i].section].cylinder;
    const auto begin = static_cast<std::uint32_t>(s.pool.size());
    const auto hitBegin = static_cast<std::uint32_t>(i);
    for (; i < hits && sections[s.hits[i].section].cylinder == cylinder; ++i)
    {
      s.pool.push_back({ s.hits[i].tIn, s.hits[i].tOut });
    }
    RayInterval * first = s.pool.data() + begin;
    RayInterval * last = s.pool.data() + s.pool.size();
    SmallSort(first, last, [](const RayInterval & a, const RayInterval & b) { return a.lo < b.lo; });
    last = MergeSortedIntervals(first, last);
    s.pool.resize(static_cast<std::size_t>(last - s.pool.data()));
    s.groupOf[cylinder] = static_cast<int>(s.groups.size());
    s.groups.push_back(
      { cylinder, begin, static_cast<std::uint32_t>(s.pool.size()), hitBegin, static_cast<std::uint32_t>(i) });
  }
}

void
RayIntegrator::ResetGroups(Scratch & s)
{
  for (const Group & group : s.groups)
  {
    s.groupOf[group.cylinder] = -1;
  }
}

/** A cylinder whose sections differ in muScale, in a plain union: Σ_k μ·muScale_k × (interval_k
 * minus what is covered), taking its sections in order so that where two of them overlap (a tight
 * bend) the first claims the points, as SceneMembership has it; `covered` grows by each. */
double
RayIntegrator::ClaimSections(const Group & group, Scratch & s) const
{
  const std::vector<Section> & sections = m_Scene.Sections();
  const double mu = m_Mu[group.cylinder];
  double p = 0;
  for (std::uint32_t i = group.hitBegin; i < group.hitEnd; ++i)
  {
    const RayInterval interval { s.hits[i].tIn, s.hits[i].tOut };
    if (!(interval.lo < interval.hi))
    {
      continue;
    }
    const double free = (interval.hi - interval.lo) - OverlapLength(&interval, 1, s.covered.data(), s.covered.size());
    p += mu * sections[s.hits[i].section].muScale * free;
    UniteIntervals(s.covered.data(), s.covered.size(), &interval, 1, s.next);
    s.covered.swap(s.next);
  }
  return p;
}

/** The same within a CSG object: Σ_k μ·muScale_k × |available ∩ interval_k|, removing each
 * section's interval from `available` in turn. */
double
RayIntegrator::ClaimAvailable(const Group & group, Scratch & s) const
{
  const std::vector<Section> & sections = m_Scene.Sections();
  const double mu = m_Mu[group.cylinder];
  double p = 0;
  for (std::uint32_t i = group.hitBegin; i < group.hitEnd && !s.available.empty(); ++i)
  {
    const RayInterval interval { s.hits[i].tIn, s.hits[i].tOut };
    if (!(interval.lo < interval.hi))
    {
      continue;
    }
    p += mu * sections[s.hits[i].section].muScale * OverlapLength(s.available.data(), s.available.size(), &interval, 1);
    SubtractIntervals(s.available.data(), s.available.size(), &interval, 1, s.next);
    s.available.swap(s.next);
  }
  return p;
}

double
RayIntegrator::Combine(Scratch & s, std::size_t hits, double * materialSums) const
{
  BuildGroups(s, hits);

  // First-wins priority: `covered` is everything claimed by earlier cylinders and objects.
  const std::vector<int> & cylinderObject = m_Scene.CylinderObject();
  double p = 0;
  s.covered.clear();
  for (std::size_t g = 0; g < s.groups.size();)
  {
    const int object = cylinderObject[s.groups[g].cylinder];
    std::size_t end = g;
    while (end < s.groups.size() && cylinderObject[s.groups[end].cylinder] == object)
    {
      ++end;
    }
    const bool last = end == s.groups.size();
    if (m_Scene.Objects()[object].pureUnion)
    {
      for (; g < end; ++g)
      {
        const Group & group = s.groups[g];
        if (m_Varying[group.cylinder])
        {
          const double claim = ClaimSections(group, s);
          p += claim;
          AddToMaterial(materialSums, group.cylinder, claim);
          continue;
        }
        const RayInterval * c = s.pool.data() + group.begin;
        const std::size_t n = group.end - group.begin;
        const double claim =
          m_Mu[group.cylinder] * (IntervalsLength(c, n) - OverlapLength(c, n, s.covered.data(), s.covered.size()));
        p += claim;
        AddToMaterial(materialSums, group.cylinder, claim);
        if (!(last && g + 1 == end))
        {
          UniteIntervals(s.covered.data(), s.covered.size(), c, n, s.next);
          s.covered.swap(s.next);
        }
      }
    }
    else
    {
      Evaluate(m_Scene.Objects()[object].expression, 0, s.object, s);
      SubtractIntervals(s.object.data(), s.object.size(), s.covered.data(), s.covered.size(), s.available);
      // Within the object, the first rendered cylinder containing a point gives its μ.
      for (; g < end && !s.available.empty(); ++g)
      {
        const Group & group = s.groups[g];
        if (!m_Rendered[group.cylinder])
        {
          continue;
        }
        if (m_Varying[group.cylinder])
        {
          const double claim = ClaimAvailable(group, s);
          p += claim;
          AddToMaterial(materialSums, group.cylinder, claim);
          continue;
        }
        const RayInterval * c = s.pool.data() + group.begin;
        const std::size_t n = group.end - group.begin;
        const double claim = m_Mu[group.cylinder] * OverlapLength(s.available.data(), s.available.size(), c, n);
        p += claim;
        AddToMaterial(materialSums, group.cylinder, claim);
        SubtractIntervals(s.available.data(), s.available.size(), c, n, s.next);
        s.available.swap(s.next);
      }
      g = end;
      if (!last)
      {
        UniteIntervals(s.covered.data(), s.covered.size(), s.object.data(), s.object.size(), s.next);
        s.covered.swap(s.next);
      }
    }
  }
  ResetGroups(s);
  return p;
}

/** The expression's set along the ray: Roth's 1-D CSG on sorted interval lists. */
void
RayIntegrator::Evaluate(const CompiledExpression & e, unsigned depth, RayIntervalList & out, Scratch & s) const
{
  if (e.op == CsgExpression::Op::Cylinder)
  {
    out.clear();
    const int g = s.groupOf[e.cylinder];
    if (g >= 0)
    {
      out.assign(s.pool.begin() + s.groups[g].begin, s.pool.begin() + s.groups[g].end);
    }
    return;
  }
  RayIntervalList & operand = s.temporaries[2 * depth];
  RayIntervalList & result = s.temporaries[2 * depth + 1];
  Evaluate(e.args.front(), depth + 1, out, s);
  for (std::size_t i = 1; i < e.args.size(); ++i)
  {
    if (out.empty() && e.op != CsgExpression::Op::Union)
    {
      return;
    }
    Evaluate(e.args[i], depth + 1, operand, s);
    switch (e.op)
    {
      case CsgExpression::Op::Union:
        UniteIntervals(out.data(), out.size(), operand.data(), operand.size(), result);
        break;
      case CsgExpression::Op::Intersection:
        IntersectIntervals(out.data(), out.size(), operand.data(), operand.size(), result);
        break;
      case CsgExpression::Op::Difference:
        SubtractIntervals(out.data(), out.size(), operand.data(), operand.size(), result);
        break;
      case CsgExpression::Op::Cylinder:
        break;
    }
    out.swap(result);
  }
}

} // namespace vdrr
