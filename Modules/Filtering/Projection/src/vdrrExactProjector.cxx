#include "vdrrExactProjector.h"

#include "vdrrRaySection.h"
#include "vdrrSectionBvh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <type_traits>

namespace vdrr
{

namespace
{
/** A piece [lo, hi] of a ray; lists of them are sorted and disjoint. */
struct Interval
{
  double lo, hi;
};

using IntervalList = std::vector<Interval>;

struct Hit
{
  double tIn, tOut;
  int section;
};

/** A cylinder's merged intervals, pool[begin, end), and its hits, hits[hitBegin, hitEnd) in section
 * order. */
struct Group
{
  int cylinder;
  std::uint32_t begin, end;
  std::uint32_t hitBegin, hitEnd;
};

/** The first point of a ray in the rendered scene (ProjectionTarget::firstHitDepth/Cylinder). */
struct FirstHitLabel
{
  double depth = 0;
  int cylinder = -1;
};

/** Per-task buffers, reused from ray to ray. */
struct Scratch
{
  std::vector<Hit> hits;
  IntervalList pool;
  std::vector<Group> groups;
  std::vector<int> groupOf; ///< cylinder → index into groups, −1 when the ray misses it
  IntervalList covered, next, object, available;
  std::vector<IntervalList> temporaries;

  Scratch(std::size_t cylinders, unsigned expressionDepth)
    : groupOf(cylinders, -1)
    , temporaries(2 * (expressionDepth + 1))
  {
    hits.resize(64);
    pool.reserve(64);
    groups.reserve(16);
  }

  std::size_t Bytes() const
  {
    std::size_t bytes =
      hits.capacity() * sizeof(Hit) + groups.capacity() * sizeof(Group) + groupOf.capacity() * sizeof(int);
    for (const IntervalList * l : { &pool, &covered, &next, &object, &available })
    {
      bytes += l->capacity() * sizeof(Interval);
    }
    for (const IntervalList & l : temporaries)
    {
      bytes += l.capacity() * sizeof(Interval);
    }
    return bytes;
  }
};

int
CountTrailingZeros(std::uint64_t x)
{
#if defined(__GNUC__)
  return __builtin_ctzll(x);
#else
  int n = 0;
  while (!(x & 1))
  {
    x >>= 1;
    ++n;
  }
  return n;
#endif
}

/** Insertion sort: the lists of one ray are short and often nearly sorted already. */
template<typename T, typename TLess>
void
SmallSort(T * first, T * last, TLess less)
{
  if (last - first > 32)
  {
    std::sort(first, last, less);
    return;
  }
  for (T * i = first + 1; i < last; ++i)
  {
    T value = *i;
    T * j = i;
    while (j > first && less(value, *(j - 1)))
    {
      *j = *(j - 1);
      --j;
    }
    *j = value;
  }
}

/** Merge a list sorted by lo in place into disjoint intervals; returns the new end. Touching
 * intervals (consecutive sections of one cylinder share their plane) become one. */
Interval *
MergeSorted(Interval * first, Interval * last)
{
  if (first == last)
  {
    return last;
  }
  Interval * out = first;
  for (Interval * i = first + 1; i < last; ++i)
  {
    if (i->lo <= out->hi)
    {
      out->hi = std::max(out->hi, i->hi);
    }
    else
    {
      *++out = *i;
    }
  }
  return out + 1;
}

double
Length(const Interval * a, std::size_t n)
{
  double length = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    length += a[i].hi - a[i].lo;
  }
  return length;
}

/** Length of A ∩ B for sorted disjoint lists. */
double
OverlapLength(const Interval * a, std::size_t na, const Interval * b, std::size_t nb)
{
  double length = 0;
  std::size_t i = 0, j = 0;
  while (i < na && j < nb)
  {
    const double lo = std::max(a[i].lo, b[j].lo);
    const double hi = std::min(a[i].hi, b[j].hi);
    if (lo < hi)
    {
      length += hi - lo;
    }
    if (a[i].hi < b[j].hi)
      ++i;
    else
      ++j;
  }
  return length;
}

void
Append(IntervalList & out, double lo, double hi)
{
  if (!(lo < hi))
  {
    return;
  }
  if (!out.empty() && lo <= out.back().hi)
  {
    out.back().hi = std::max(out.back().hi, hi);
  }
  else
  {
    out.push_back({ lo, hi });
  }
}

void
Unite(const Interval * a, std::size_t na, const Interval * b, std::size_t nb, IntervalList & out)
{
  out.clear();
  std::size_t i = 0, j = 0;
  while (i < na || j < nb)
  {
    const Interval & next = (j == nb || (i < na && a[i].lo <= b[j].lo)) ? a[i++] : b[j++];
    Append(out, next.lo, next.hi);
  }
}

void
Intersect(const Interval * a, std::size_t na, const Interval * b, std::size_t nb, IntervalList & out)
{
  out.clear();
  std::size_t i = 0, j = 0;
  while (i < na && j < nb)
  {
    Append(out, std::max(a[i].lo, b[j].lo), std::min(a[i].hi, b[j].hi));
    if (a[i].hi < b[j].hi)
      ++i;
    else
      ++j;
  }
}

/** A \ B. */
void
Subtract(const Interval * a, std::size_t na, const Interval * b, std::size_t nb, IntervalList & out)
{
  out.clear();
  std::size_t j = 0;
  for (std::size_t i = 0; i < na; ++i)
  {
    double lo = a[i].lo;
    const double hi = a[i].hi;
    while (j < nb && b[j].hi <= lo)
    {
      ++j;
    }
    std::size_t k = j;
    while (k < nb && b[k].lo < hi)
    {
      Append(out, lo, b[k].lo);
      lo = std::max(lo, b[k].hi);
      ++k;
    }
    Append(out, lo, hi);
  }
}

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

/** The line integral along one ray (METHOD.md §8) from the sections a candidate search proposes. */
class RayIntegrator
{
public:
  RayIntegrator(const CompiledScene & scene, const std::vector<RaySectionData> & data)
    : m_Scene(scene)
    , m_Data(data)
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
  }

  Scratch MakeScratch() const { return Scratch(m_Mu.size(), m_ExpressionDepth); }

  /** `candidates(visit)` calls visit(section) for every section the ray may meet (any superset of
   * those it does meet; each once). */
  template<typename TCandidates>
  std::size_t Gather(const std::vector<RaySectionOrigin> & origins,
                     const Eigen::Vector3d & direction,
                     double tMax,
                     TCandidates && candidates,
                     Scratch & s) const
  {
    // Appending unconditionally and advancing by the outcome keeps the loop free of unpredictable
    // branches (about half the candidates are hits).
    std::size_t n = 0;
    candidates(
      [&](int section)
      {
        if (n == s.hits.size())
        {
          s.hits.resize(2 * n + 16);
        }
        Hit & h = s.hits[n];
        h.section = section;
        n += IntersectRaySection(m_Data[section], origins[section], direction, 0, tMax, h.tIn, h.tOut) ? 1 : 0;
      });
    return n;
  }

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
    return Combine(s, n);
  }

  /** The first point of the first n intervals of s.hits (any order) in the rendered scene, and the
   * cylinder that gives it its μ by first-wins. Geometry only: μ and muScale play no part. The
   * cylinder is the one that claims the points just after the first point, so that a tie at the
   * entry point (two cylinders entering together) goes to the first in priority order. */
  void FirstHit(Scratch & s, std::size_t n, FirstHitLabel & label) const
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
        const Hit & h = s.hits[i];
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
      for (const Interval & i : s.object)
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

private:
  static double UnionLength(Hit * first, Hit * last)
  {
    // The common case needs no sort: a ray crossing one vessel meets consecutive sections whose
    // intervals chain up (in either direction along the ray) into one piece.
    {
      double lo = first->tIn;
      double hi = first->tOut;
      const Hit * h = first + 1;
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
    SmallSort(first, last, [](const Hit & a, const Hit & b) { return a.tIn < b.tIn; });
    double length = 0;
    double lo = first->tIn;
    double hi = first->tOut;
    for (const Hit * h = first + 1; h < last; ++h)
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

  /** Per cylinder: its sections' intervals, merged (sections are in cylinder order, METHOD.md §6);
   * the hits are left sorted by section. */
  void BuildGroups(Scratch & s, std::size_t hits) const
  {
    SmallSort(s.hits.data(), s.hits.data() + hits, [](const Hit & a, const Hit & b) { return a.section < b.section; });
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
      Interval * first = s.pool.data() + begin;
      Interval * last = s.pool.data() + s.pool.size();
      SmallSort(first, last, [](const Interval & a, const Interval & b) { return a.lo < b.lo; });
      last = MergeSorted(first, last);
      s.pool.resize(static_cast<std::size_t>(last - s.pool.data()));
      s.groupOf[cylinder] = static_cast<int>(s.groups.size());
      s.groups.push_back(
        { cylinder, begin, static_cast<std::uint32_t>(s.pool.size()), hitBegin, static_cast<std::uint32_t>(i) });
    }
  }

  static void ResetGroups(Scratch & s)
  {
    for (const Group & group : s.groups)
    {
      s.groupOf[group.cylinder] = -1;
    }
  }

  /** A cylinder whose sections differ in muScale, in a plain union: Σ_k μ·muScale_k × (interval_k
   * minus what is covered), taking its sections in order so that where two of them overlap (a tight
   * bend) the first claims the points, as SceneMembership has it; `covered` grows by each. */
  double ClaimSections(const Group & group, Scratch & s) const
  {
    const std::vector<Section> & sections = m_Scene.Sections();
    const double mu = m_Mu[group.cylinder];
    double p = 0;
    for (std::uint32_t i = group.hitBegin; i < group.hitEnd; ++i)
    {
      const Interval interval { s.hits[i].tIn, s.hits[i].tOut };
      if (!(interval.lo < interval.hi))
      {
        continue;
      }
      const double free = (interval.hi - interval.lo) - OverlapLength(&interval, 1, s.covered.data(), s.covered.size());
      p += mu * sections[s.hits[i].section].muScale * free;
      Unite(s.covered.data(), s.covered.size(), &interval, 1, s.next);
      s.covered.swap(s.next);
    }
    return p;
  }

  /** The same within a CSG object: Σ_k μ·muScale_k × |available ∩ interval_k|, removing each
   * section's interval from `available` in turn. */
  double ClaimAvailable(const Group & group, Scratch & s) const
  {
    const std::vector<Section> & sections = m_Scene.Sections();
    const double mu = m_Mu[group.cylinder];
    double p = 0;
    for (std::uint32_t i = group.hitBegin; i < group.hitEnd && !s.available.empty(); ++i)
    {
      const Interval interval { s.hits[i].tIn, s.hits[i].tOut };
      if (!(interval.lo < interval.hi))
      {
        continue;
      }
      p +=
        mu * sections[s.hits[i].section].muScale * OverlapLength(s.available.data(), s.available.size(), &interval, 1);
      Subtract(s.available.data(), s.available.size(), &interval, 1, s.next);
      s.available.swap(s.next);
    }
    return p;
  }

  double Combine(Scratch & s, std::size_t hits) const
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
            p += ClaimSections(group, s);
            continue;
          }
          const Interval * c = s.pool.data() + group.begin;
          const std::size_t n = group.end - group.begin;
          p += m_Mu[group.cylinder] * (Length(c, n) - OverlapLength(c, n, s.covered.data(), s.covered.size()));
          if (!(last && g + 1 == end))
          {
            Unite(s.covered.data(), s.covered.size(), c, n, s.next);
            s.covered.swap(s.next);
          }
        }
      }
      else
      {
        Evaluate(m_Scene.Objects()[object].expression, 0, s.object, s);
        Subtract(s.object.data(), s.object.size(), s.covered.data(), s.covered.size(), s.available);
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
            p += ClaimAvailable(group, s);
            continue;
          }
          const Interval * c = s.pool.data() + group.begin;
          const std::size_t n = group.end - group.begin;
          p += m_Mu[group.cylinder] * OverlapLength(s.available.data(), s.available.size(), c, n);
          Subtract(s.available.data(), s.available.size(), c, n, s.next);
          s.available.swap(s.next);
        }
        g = end;
        if (!last)
        {
          Unite(s.covered.data(), s.covered.size(), s.object.data(), s.object.size(), s.next);
          s.covered.swap(s.next);
        }
      }
    }
    ResetGroups(s);
    return p;
  }

  /** The expression's set along the ray: Roth's 1-D CSG on sorted interval lists. */
  void Evaluate(const CompiledExpression & e, unsigned depth, IntervalList & out, Scratch & s) const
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
    IntervalList & operand = s.temporaries[2 * depth];
    IntervalList & result = s.temporaries[2 * depth + 1];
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
          Unite(out.data(), out.size(), operand.data(), operand.size(), result);
          break;
        case CsgExpression::Op::Intersection:
          Intersect(out.data(), out.size(), operand.data(), operand.size(), result);
          break;
        case CsgExpression::Op::Difference:
          Subtract(out.data(), out.size(), operand.data(), operand.size(), result);
          break;
        case CsgExpression::Op::Cylinder:
          break;
      }
      out.swap(result);
    }
  }

  const CompiledScene & m_Scene;
  const std::vector<RaySectionData> & m_Data;
  std::vector<double> m_Mu;    ///< per cylinder: μ, times its muScale unless that varies
  std::vector<char> m_Varying; ///< per cylinder: its sections differ in muScale
  std::vector<char> m_Rendered;
  bool m_AllPureUnion = true;
  bool m_UniformMu = false;
  unsigned m_ExpressionDepth = 0;
};

/** A stride coprime with n near n/φ: visiting rows i·stride mod n spreads every contiguous block of
 * tasks over the whole detector, so that the threader's contiguous split balances the work. */
std::size_t
ScatterStride(std::size_t n)
{
  if (n < 3)
  {
    return 1;
  }
  std::size_t stride = static_cast<std::size_t>(static_cast<double>(n) * 0.6180339887498949);
  while (std::gcd(stride, n) != 1)
  {
    ++stride;
  }
  return stride;
}

/** \class DetectorTiles
 * \brief For one view, the sections each square tile of detector pixels may see.
 *
 * Every point of a ray projects from the source onto the ray's own detector point, so a ray can
 * meet a section only if its detector point lies in the projection of the section's box. Central
 * projection maps the box (when it lies wholly in front of the source) to a convex region inside the
 * bounding rectangle of its eight projected corners; that rectangle, in continuous pixel indices and
 * widened by a margin for round-off, is the section's footprint. A tile lists, in section order,
 * the sections whose footprints overlap it, each with its footprint, which a ray tests before the
 * section itself. A box that reaches behind the source plane has no bounded footprint: such sections
 * are candidates for every ray. Boxes wholly behind the source or beyond the detector are dropped.
 */
class DetectorTiles
{
public:
  struct Entry
  {
    float u0, u1, v0, v1; ///< footprint, continuous pixel indices
    int section;
  };

  DetectorTiles(const ProjectionView & view, const std::vector<Eigen::AlignedBox3d> & boxes, unsigned tileSize)
    : m_TileSize(tileSize)
  {
    const unsigned columns = view.Detector().size[0];
    const unsigned rows = view.Detector().size[1];
    m_TilesX = (columns + tileSize - 1) / tileSize;
    m_TilesY = (rows + tileSize - 1) / tileSize;
    const Eigen::Vector3d source = view.Source();
    const Eigen::Vector3d origin = view.DetectorOrigin();
    Eigen::Vector3d normal = view.DetectorNormal();
    if (normal.dot(origin - source) < 0)
    {
      normal = -normal; // from the source towards the detector
    }
    const double distance = normal.dot(origin - source);
    const Eigen::Vector3d u = view.UAxis() / view.Detector().spacing[0];
    const Eigen::Vector3d v = view.VAxis() / view.Detector().spacing[1];
    const double u0 = u.dot(source - origin);
    const double v0 = v.dot(source - origin);

    std::vector<Entry> footprints;
    footprints.reserve(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i)
    {
      const Eigen::AlignedBox3d & box = boxes[i];
      double nearest = std::numeric_limits<double>::infinity();
      double farthest = -nearest;
      double lo[2] = { nearest, nearest };
      double hi[2] = { -nearest, -nearest };
      for (int corner = 0; corner < 8; ++corner)
      {
        const Eigen::Vector3d e = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)) - source;
        const double depth = normal.dot(e);
        nearest = std::min(nearest, depth);
        farthest = std::max(farthest, depth);
        const double scale = distance / depth;
        const double pu = u0 + scale * u.dot(e);
        const double pv = v0 + scale * v.dot(e);
        lo[0] = std::min(lo[0], pu);
        hi[0] = std::max(hi[0], pu);
        lo[1] = std::min(lo[1], pv);
        hi[1] = std::max(hi[1], pv);
      }
      if (farthest <= 0 || nearest > distance)
      {
        continue; // behind the source, or beyond the detector: no ray reaches it
      }
      if (!(nearest > 1e-6 * distance) || !std::isfinite(lo[0] + hi[0] + lo[1] + hi[1]))
      {
        m_Everywhere.push_back(static_cast<int>(i));
        continue;
      }
      // Round-off of the projection is ~1e-15 relative; far below this margin.
      const double margin =
        1e-6 * (1 + std::max({ std::abs(lo[0]), std::abs(hi[0]), std::abs(lo[1]), std::abs(hi[1]) }));
      lo[0] -= margin;
      lo[1] -= margin;
      hi[0] += margin;
      hi[1] += margin;
      // Sub-pixel rays lie in [−0.5, size − 0.5) along each axis.
      if (hi[0] < -0.5 || lo[0] > columns - 0.5 || hi[1] < -0.5 || lo[1] > rows - 0.5)
      {
        continue;
      }
      footprints.push_back({ Down(lo[0]), Up(hi[0]), Down(lo[1]), Up(hi[1]), static_cast<int>(i) });
    }

    // Two passes: count per tile, then fill in section order.
    m_Start.assign(static_cast<std::size_t>(m_TilesX) * m_TilesY + 1, 0);
    const auto range = [&](const Entry & f, unsigned & x0, unsigned & x1, unsigned & y0, unsigned & y1)
    {
      x0 = TileOf(f.u0, m_TilesX);
      x1 = TileOf(f.u1, m_TilesX);
      y0 = TileOf(f.v0, m_TilesY);
      y1 = TileOf(f.v1, m_TilesY);
    };
    for (const Entry & f : footprints)
    {
      unsigned x0, x1, y0, y1;
      range(f, x0, x1, y0, y1);
      for (unsigned y = y0; y <= y1; ++y)
        for (unsigned x = x0; x <= x1; ++x)
          ++m_Start[static_cast<std::size_t>(y) * m_TilesX + x + 1];
    }
    for (std::size_t t = 1; t < m_Start.size(); ++t)
    {
      m_Start[t] += m_Start[t - 1];
    }
    m_Entries.resize(m_Start.back());
    std::vector<std::size_t> next(m_Start.begin(), m_Start.end() - 1);
    for (const Entry & f : footprints)
    {
      unsigned x0, x1, y0, y1;
      range(f, x0, x1, y0, y1);
      for (unsigned y = y0; y <= y1; ++y)
        for (unsigned x = x0; x <= x1; ++x)
          m_Entries[next[static_cast<std::size_t>(y) * m_TilesX + x]++] = f;
    }
  }

  /** The entries of the tile holding pixel (column, row). */
  std::pair<const Entry *, const Entry *> Tile(unsigned column, unsigned row) const
  {
    const std::size_t t = static_cast<std::size_t>(row / m_TileSize) * m_TilesX + column / m_TileSize;
    return { m_Entries.data() + m_Start[t], m_Entries.data() + m_Start[t + 1] };
  }

  const std::vector<int> & Everywhere() const { return m_Everywhere; }

  std::size_t Bytes() const
  {
    return m_Entries.capacity() * sizeof(Entry) + m_Start.capacity() * sizeof(std::size_t) +
           m_Everywhere.capacity() * sizeof(int);
  }

private:
  /** Tile of a continuous pixel index, clamped: tile t holds indices [t·T − 0.5, (t + 1)·T − 0.5). */
  unsigned TileOf(float x, unsigned tiles) const
  {
    const double t = std::floor((static_cast<double>(x) + 0.5) / m_TileSize);
    return static_cast<unsigned>(std::clamp(t, 0.0, static_cast<double>(tiles - 1)));
  }

  static float Down(double x)
  {
    float f = static_cast<float>(x);
    return static_cast<double>(f) > x ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
  }

  static float Up(double x)
  {
    float f = static_cast<float>(x);
    return static_cast<double>(f) < x ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
  }

  unsigned m_TileSize;
  unsigned m_TilesX = 0, m_TilesY = 0;
  std::vector<std::size_t> m_Start;
  std::vector<Entry> m_Entries;
  std::vector<int> m_Everywhere;
};
} // namespace

void
ExactProjector::Project(const CompiledScene & scene,
                        const ProjectionGeometry & geometry,
                        const ProjectionTarget & target)
{
  if (m_Supersampling < 1)
  {
    throw std::invalid_argument("supersampling must be at least 1 ray per pixel along each axis, got " +
                                std::to_string(m_Supersampling));
  }
  if (m_MaximumLeafSize < 1)
  {
    throw std::invalid_argument("the maximum BVH leaf size must be at least 1");
  }
  if (m_TileSize < 1)
  {
    throw std::invalid_argument("the detector tile size must be at least 1 pixel");
  }
  if (!geometry.HasCommonDetector())
  {
    throw std::invalid_argument("all views of one projection stack must share one detector size and spacing");
  }
  m_Statistics = ProjectorStatistics {};
  const std::vector<Section> & sections = scene.Sections();
  m_Statistics.sections = sections.size();
  const std::size_t views = geometry.NumberOfViews();
  if (views == 0)
  {
    return;
  }
  const bool labels = target.firstHitDepth || target.firstHitCylinder;
  if (labels)
  {
    // Every pixel starts as a miss; those whose ray meets the scene are overwritten.
    const std::size_t all = views * geometry.View(0).Detector().size[0] * geometry.View(0).Detector().size[1];
    if (target.firstHitDepth)
      std::fill(target.firstHitDepth, target.firstHitDepth + all, 0.0f);
    if (target.firstHitCylinder)
      std::fill(target.firstHitCylinder, target.firstHitCylinder + all, std::int32_t { -1 });
  }

  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(sections.size());
  std::vector<RaySectionData> data;
  data.reserve(sections.size());
  for (const Section & s : sections)
  {
    boxes.push_back(s.Bounds());
    data.emplace_back(s);
  }
  const bool useBvh = m_CandidateSearch == CandidateSearch::Bvh;
  const SectionBvh bvh = useBvh ? SectionBvh(boxes, m_MaximumLeafSize) : SectionBvh();
  const RayIntegrator integrator(scene, data);
  std::vector<RaySectionOrigin> origins(sections.size());

  const unsigned columns = geometry.View(0).Detector().size[0];
  const unsigned rows = geometry.View(0).Detector().size[1];
  const std::size_t pixelsPerView = static_cast<std::size_t>(columns) * rows;
  const unsigned k = m_Supersampling;
  const double inverseK = 1.0 / k;
  const double averaging = 1.0 / (static_cast<double>(k) * k);
  const unsigned tileSize = m_TileSize;
  const std::size_t bands = (rows + tileSize - 1) / tileSize;
  const std::size_t stride = ScatterStride(bands);
  const unsigned workUnits = target.threader ? std::max(1u, target.threader->GetNumberOfWorkUnits()) : 1u;
  const std::size_t bandsPerChunk = std::max<std::size_t>(4 * workUnits, (bands + 15) / 16);
  std::vector<std::uint64_t> bandHitCounts(bands, 0);
  std::vector<std::size_t> bandScratchBytes(bands, 0);
  std::uint64_t hits = 0;
  std::size_t scratchBytes = 0;
  std::size_t tileBytes = 0;

  for (std::size_t v = 0; v < views; ++v)
  {
    const ProjectionView & view = geometry.View(v);
    const Eigen::Vector3d source = view.Source();
    for (std::size_t i = 0; i < sections.size(); ++i)
    {
      origins[i] = MakeRaySectionOrigin(data[i], source);
    }
    const DetectorTiles tiles = useBvh ? DetectorTiles(view, {}, m_TileSize) : DetectorTiles(view, boxes, m_TileSize);
    tileBytes = std::max(tileBytes, tiles.Bytes());
    const Eigen::Vector3d u = view.UAxis() * view.Detector().spacing[0];
    const Eigen::Vector3d w = view.VAxis() * view.Detector().spacing[1];
    const Eigen::Vector3d detectorOrigin = view.DetectorOrigin();
    float * image = target.lineIntegrals + v * pixelsPerView;
    float * depthImage = target.firstHitDepth ? target.firstHitDepth + v * pixelsPerView : nullptr;
    std::int32_t * cylinderImage = target.firstHitCylinder ? target.firstHitCylinder + v * pixelsPerView : nullptr;

    // One task per band of tileSize rows: the tiles of a band are set up once for all its rays.
    const auto traceBand = [&](std::size_t band)
    {
      Scratch scratch = integrator.MakeScratch();
      RaySectionBlock block;
      std::vector<double> tIn, tOut;
      std::vector<std::uint64_t> hitMask;
      std::uint64_t bandHits = 0;
      const unsigned rowBegin = static_cast<unsigned>(band) * tileSize;
      const unsigned rowEnd = std::min(rows, rowBegin + tileSize);
      for (unsigned columnBegin = 0; columnBegin < columns; columnBegin += tileSize)
      {
        const unsigned columnEnd = std::min(columns, columnBegin + tileSize);
        // Not a structured binding: C++17 does not let the ray lambda below capture one.
        const std::pair<const DetectorTiles::Entry *, const DetectorTiles::Entry *> tile =
          tiles.Tile(columnBegin, rowBegin);
        const DetectorTiles::Entry * const first = tile.first;
        const DetectorTiles::Entry * const last = tile.second;
        const std::size_t everywhere = tiles.Everywhere().size();
        const std::size_t candidates = static_cast<std::size_t>(last - first) + everywhere;
        if (!useBvh)
        {
          if (candidates == 0)
          {
            continue; // nothing projects here: the pixels keep their zeros
          }
          block.Resize(candidates);
          std::size_t n = 0;
          for (const DetectorTiles::Entry * e = first; e != last; ++e, ++n)
          {
            block.Set(n, data[e->section], origins[e->section], e->section);
          }
          for (int section : tiles.Everywhere())
          {
            block.Set(n++, data[section], origins[section], section);
          }
          tIn.resize(block.Lanes());
          tOut.resize(block.Lanes());
          hitMask.resize(block.MaskWords());
          if (scratch.hits.size() < candidates)
          {
            scratch.hits.resize(candidates);
          }
        }
        // One ray through the continuous pixel index (ii, jj), rowStart = its row's offset from the
        // source. Work::value: 1 the line integral, 2 the first-hit label, 3 both.
        const auto traceRay =
          [&](const Eigen::Vector3d & rowStart, double ii, double jj, auto work, FirstHitLabel * label) -> double
        {
          constexpr int mode = decltype(work)::value;
          Eigen::Vector3d d = rowStart + ii * u;
          const double length = d.norm();
          if (!(length > 0))
          {
            return 0;
          }
          d *= 1 / length;
          std::size_t n = 0;
          if (useBvh)
          {
            const BvhRay ray(source, d, 0, length);
            n = integrator.Gather(
              origins, d, length, [&](auto && visit) { bvh.Traverse(ray, visit); }, scratch);
          }
          else
          {
            // Only a ray whose detector point lies in some footprint can meet a section.
            bool any = everywhere > 0;
            for (const DetectorTiles::Entry * e = first; e != last && !any; ++e)
            {
              any = ii >= e->u0 && ii <= e->u1 && jj >= e->v0 && jj <= e->v1;
            }
            if (!any)
            {
              return 0;
            }
            block.Intersect(d, 0, length, tIn.data(), tOut.data(), hitMask.data());
            // Gather the hits (a few of the lanes) through the bit mask.
            for (std::size_t word = 0; word < hitMask.size(); ++word)
            {
              for (std::uint64_t mask = hitMask[word]; mask != 0; mask &= mask - 1)
              {
                const std::size_t c = 64 * word + static_cast<std::size_t>(CountTrailingZeros(mask));
                scratch.hits[n++] = { tIn[c], tOut[c], block.Section(c) };
              }
            }
          }
          double p = 0;
          if constexpr ((mode & 1) != 0)
          {
            p = integrator.Sum(scratch, n);
          }
          if constexpr ((mode & 2) != 0)
          {
            integrator.FirstHit(scratch, n, *label);
          }
          return p;
        };
        for (unsigned row = rowBegin; row < rowEnd; ++row)
        {
          for (unsigned i = columnBegin; i < columnEnd; ++i)
          {
            // With k = 1 the one ray is the pixel-centre ray (ii = i, jj = row exactly) and gives the
            // label too; otherwise the label comes from an extra ray through the pixel centre.
            FirstHitLabel label;
            double sum = 0;
            for (unsigned b = 0; b < k; ++b)
            {
              const double jj = static_cast<double>(row) + (b + 0.5) * inverseK - 0.5;
              const Eigen::Vector3d rowStart = (detectorOrigin - source) + jj * w;
              for (unsigned a = 0; a < k; ++a)
              {
                const double ii = static_cast<double>(i) + (a + 0.5) * inverseK - 0.5;
                const double p = labels && k == 1
                                   ? traceRay(rowStart, ii, jj, std::integral_constant<int, 3> {}, &label)
                                   : traceRay(rowStart, ii, jj, std::integral_constant<int, 1> {}, nullptr);
                if (p > 0)
                {
                  ++bandHits;
                }
                sum += p;
              }
            }
            const std::size_t pixel = static_cast<std::size_t>(row) * columns + i;
            image[pixel] = static_cast<float>(sum * averaging);
            if (labels)
            {
              if (k != 1)
              {
                const double jj = static_cast<double>(row);
                const Eigen::Vector3d rowStart = (detectorOrigin - source) + jj * w;
                traceRay(rowStart, static_cast<double>(i), jj, std::integral_constant<int, 2> {}, &label);
              }
              if (depthImage)
                depthImage[pixel] = static_cast<float>(label.depth);
              if (cylinderImage)
                cylinderImage[pixel] = label.cylinder;
            }
          }
        }
      }
      bandHitCounts[band] = bandHits;
      bandScratchBytes[band] = scratch.Bytes() + block.Bytes() + (tIn.capacity() + tOut.capacity()) * sizeof(double);
    };

    for (std::size_t first = 0; first < bands; first += bandsPerChunk)
    {
      const std::size_t count = std::min<std::size_t>(bandsPerChunk, bands - first);
      const auto body = [&](std::size_t t) { traceBand(((first + t) * stride) % bands); };
      if (target.threader)
      {
        target.threader->ParallelizeArray(
          0, count, [&body](itk::SizeValueType t) { body(t); }, nullptr);
      }
      else
      {
        for (std::size_t t = 0; t < count; ++t)
          body(t);
      }
      if (target.progress)
      {
        target.progress((static_cast<double>(v) + static_cast<double>(first + count) / bands) /
                        static_cast<double>(views));
      }
    }
    for (std::size_t b = 0; b < bands; ++b)
    {
      hits += bandHitCounts[b];
      scratchBytes = std::max(scratchBytes, bandScratchBytes[b]);
    }
  }
  m_Statistics.samplesTested = static_cast<std::uint64_t>(pixelsPerView) * views * k * k;
  m_Statistics.samplesAccepted = hits;
  m_Statistics.peakWorkingBytes = bvh.MemoryBytes() + tileBytes + boxes.capacity() * sizeof(Eigen::AlignedBox3d) +
                                  data.capacity() * sizeof(RaySectionData) +
                                  origins.capacity() * sizeof(RaySectionOrigin) + workUnits * scratchBytes +
                                  bands * (sizeof(std::uint64_t) + sizeof(std::size_t));
}

void
ExactProjector::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Supersampling: " << m_Supersampling << " (" << m_Supersampling * m_Supersampling
     << " rays per pixel)\n";
  os << indent << "CandidateSearch: " << (m_CandidateSearch == CandidateSearch::Bvh ? "Bvh" : "DetectorTiles") << '\n';
  os << indent << "TileSize: " << m_TileSize << " pixels\n";
  os << indent << "MaximumLeafSize: " << m_MaximumLeafSize << '\n';
}

} // namespace vdrr
