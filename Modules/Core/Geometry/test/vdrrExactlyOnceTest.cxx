// Exactly once, by brute force (Documentation/Method.md §5–6): on the global lattice δ·(i,j,k), the exclusion
// rule visits every rendered section's snapped box and claims the points that are inside the
// section, satisfy the object's expression, are in no earlier rendered section of the same object
// and in no earlier object's expression. Every point of the scene's union must be claimed exactly
// once, by the first object whose expression holds and within it by the first rendered cylinder
// that contains it; nothing else may be claimed.

#include "vdrrGeneralizedCylinder.h"
#include "vdrrScene.h"
#include "vdrrSectionIndex.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>

namespace
{
using Op = vdrr::CsgExpression::Op;
using vdrr::CompiledScene;
using vdrr::CsgExpression;
using vdrr::Section;

constexpr double Delta = 0.25; // lattice step δ, mm
constexpr double D = 0.5;      // section length d, mm

vdrr::CylinderSpec
Hermite(const std::string & name,
        const Eigen::Vector3d & p0,
        const Eigen::Vector3d & p1,
        const Eigen::Vector3d & t0,
        const Eigen::Vector3d & t1,
        double r0,
        double r1)
{
  vdrr::CylinderSpec c;
  c.name = name;
  c.trajectory.p0 = p0;
  c.trajectory.p1 = p1;
  c.trajectory.t0 = t0;
  c.trajectory.t1 = t1;
  c.radius = vdrr::RadiusProfile({ { 0, r0 }, { 1, r1 } }, vdrr::ProfileParameter::Distance);
  return c;
}

vdrr::CylinderSpec
Straight(const std::string & name, const Eigen::Vector3d & p0, const Eigen::Vector3d & p1, double r)
{
  return Hermite(name, p0, p1, p1 - p0, p1 - p0, r, r);
}

vdrr::SceneObject
Object(const std::string & name,
       double mu,
       std::vector<vdrr::CylinderSpec> cylinders,
       std::optional<CsgExpression> expression = std::nullopt)
{
  vdrr::SceneObject o;
  o.name = name;
  o.mu = mu;
  o.cylinders = std::move(cylinders);
  o.expression = std::move(expression);
  return o;
}

CsgExpression
L(const std::string & n)
{
  return CsgExpression::Leaf(n);
}

/** The lattice points δ·(i,j,k) of a box of integer indices, flattened. */
struct Lattice
{
  std::int64_t lo[3], n[3];

  Lattice(const Eigen::AlignedBox3d & box, double margin)
  {
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = static_cast<std::int64_t>(std::floor((box.min()[a] - margin) / Delta));
      n[a] = static_cast<std::int64_t>(std::ceil((box.max()[a] + margin) / Delta)) - lo[a] + 1;
    }
  }
  std::size_t Size() const { return static_cast<std::size_t>(n[0] * n[1] * n[2]); }
  bool Holds(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return i >= lo[0] && j >= lo[1] && k >= lo[2] && i < lo[0] + n[0] && j < lo[1] + n[1] && k < lo[2] + n[2];
  }
  std::size_t Index(std::int64_t i, std::int64_t j, std::int64_t k) const
  {
    return static_cast<std::size_t>(((k - lo[2]) * n[1] + (j - lo[1])) * n[0] + (i - lo[0]));
  }
  /** The one formula for a lattice point, used by the brute force and by the rule alike. */
  static Eigen::Vector3d Point(std::int64_t i, std::int64_t j, std::int64_t k)
  {
    return Delta * Eigen::Vector3d(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
  }
};

/** Snapped box of a section in lattice indices: lo = ⌊lo/δ⌋, hi = ⌈hi/δ⌉ (Documentation/Method.md §5). */
void
SnappedBox(const Section & s, std::int64_t lo[3], std::int64_t hi[3])
{
  const Eigen::AlignedBox3d b = s.Bounds();
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = static_cast<std::int64_t>(std::floor(b.min()[a] / Delta));
    hi[a] = static_cast<std::int64_t>(std::ceil(b.max()[a] / Delta));
  }
}

/** For every lattice point, the sections containing it, found by testing every section. */
struct BruteForce
{
  const CompiledScene & scene;
  Lattice lattice;
  std::vector<std::uint32_t> start; // CSR over points
  std::vector<int> hits;
  std::vector<int> firstObject; // first object whose expression holds, -1 for none
  long unionCount = 0;

  BruteForce(const CompiledScene & s)
    : scene(s)
    , lattice(s.Bounds(), 2.0) // 2 mm beyond the bounds: the brute force must not trust them
  {
    const auto & sections = scene.Sections();
    start.reserve(lattice.Size() + 1);
    start.push_back(0);
    firstObject.assign(lattice.Size(), -1);
    for (std::int64_t k = lattice.lo[2]; k < lattice.lo[2] + lattice.n[2]; ++k)
      for (std::int64_t j = lattice.lo[1]; j < lattice.lo[1] + lattice.n[1]; ++j)
        for (std::int64_t i = lattice.lo[0]; i < lattice.lo[0] + lattice.n[0]; ++i)
        {
          const Eigen::Vector3d x = Lattice::Point(i, j, k);
          for (const Section & sec : sections)
          {
            if (sec.Contains(x))
            {
              hits.push_back(sec.order);
            }
          }
          start.push_back(static_cast<std::uint32_t>(hits.size()));
        }
    for (std::size_t p = 0; p < lattice.Size(); ++p)
    {
      for (std::size_t o = 0; o < scene.Objects().size(); ++o)
      {
        if (Expression(static_cast<int>(o), p))
        {
          firstObject[p] = static_cast<int>(o);
          ++unionCount;
          break;
        }
      }
    }
  }

  bool InCylinder(int c, std::size_t p) const
  {
    for (std::uint32_t h = start[p]; h < start[p + 1]; ++h)
      if (scene.Sections()[hits[h]].cylinder == c)
        return true;
    return false;
  }
  bool Expression(int o, std::size_t p) const
  {
    return scene.Objects()[o].expression.Evaluate([&](int c) { return InCylinder(c, p); });
  }
  /** The section that must claim point p: within the first object whose expression holds, the
   * first rendered section containing the point; -1 outside the union. */
  int ExpectedClaimer(std::size_t p) const
  {
    if (firstObject[p] < 0)
      return -1;
    for (std::uint32_t h = start[p]; h < start[p + 1]; ++h)
    {
      const Section & s = scene.Sections()[hits[h]];
      if (s.rendered && s.object == firstObject[p])
        return s.order;
    }
    return -2; // in the union but in no rendered section of its object: the flags are wrong
  }
};

/** Claims of the rule, with membership questions answered either from the brute-force lists or,
 * as a renderer would, from a SectionIndex over the scene's sections. */
struct RuleResult
{
  std::vector<std::uint8_t> claims;
  std::vector<int> claimer;
  long claimed = 0;
  long visited = 0;
  bool boxOutsideLattice = false;
};

template<typename TSectionsAt>
RuleResult
ApplyRule(const BruteForce & bf, const TSectionsAt & sectionsAt)
{
  const CompiledScene & scene = bf.scene;
  const auto & sections = scene.Sections();
  RuleResult r;
  r.claims.assign(bf.lattice.Size(), 0);
  r.claimer.assign(bf.lattice.Size(), -1);
  std::vector<int> near;
  for (const Section & s : sections)
  {
    if (!s.rendered)
      continue;
    std::int64_t lo[3], hi[3];
    SnappedBox(s, lo, hi);
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
        {
          ++r.visited;
          const Eigen::Vector3d x = Lattice::Point(i, j, k);
          if (!s.Contains(x))
            continue;
          if (!bf.lattice.Holds(i, j, k))
          {
            r.boxOutsideLattice = true;
            continue;
          }
          sectionsAt(x, bf.lattice.Index(i, j, k), near); // the sections containing x, ascending
          auto inCylinder = [&](int c)
          {
            for (int q : near)
              if (sections[q].cylinder == c)
                return true;
            return false;
          };
          if (!scene.Objects()[s.object].expression.Evaluate(inCylinder))
            continue;
          bool excluded = false;
          for (int q : near)
          {
            if (q >= s.order)
              break;
            excluded = excluded || (sections[q].rendered && sections[q].object == s.object);
          }
          for (int o = 0; o < s.object && !excluded; ++o)
          {
            excluded = scene.Objects()[o].expression.Evaluate(inCylinder);
          }
          if (excluded)
            continue;
          const std::size_t p = bf.lattice.Index(i, j, k);
          ++r.claims[p];
          r.claimer[p] = s.order;
          ++r.claimed;
        }
  }
  return r;
}

struct Outcome
{
  long unionCount, claimedByLists, claimedByIndex, lattice, visited;
};

/** Runs the brute force and the rule both ways and asserts exactly-once; returns the counts. */
Outcome
CheckExactlyOnce(const vdrr::Scene & description)
{
  vdrr::SceneGeometryOptions options;
  options.sectionLength = D;
  const CompiledScene scene(description, options);
  const BruteForce bf(scene);
  EXPECT_GT(bf.unionCount, 1000) << "the scene was meant to have a substantial union";

  // Nothing of the union lies outside the scene's bounds.
  const Eigen::AlignedBox3d bounds = scene.Bounds();
  long outside = 0;
  for (std::int64_t k = bf.lattice.lo[2]; k < bf.lattice.lo[2] + bf.lattice.n[2]; ++k)
    for (std::int64_t j = bf.lattice.lo[1]; j < bf.lattice.lo[1] + bf.lattice.n[1]; ++j)
      for (std::int64_t i = bf.lattice.lo[0]; i < bf.lattice.lo[0] + bf.lattice.n[0]; ++i)
      {
        const std::size_t p = bf.lattice.Index(i, j, k);
        outside += bf.start[p + 1] > bf.start[p] && !bounds.contains(Lattice::Point(i, j, k));
      }
  EXPECT_EQ(outside, 0) << "lattice points inside some section but outside the scene bounds";

  const RuleResult byLists = ApplyRule(bf,
                                       [&](const Eigen::Vector3d &, std::size_t p, std::vector<int> & near) {
                                         near.assign(bf.hits.begin() + bf.start[p], bf.hits.begin() + bf.start[p + 1]);
                                       });
  const vdrr::SectionIndex index(scene.Sections());
  const RuleResult byIndex = ApplyRule(bf,
                                       [&](const Eigen::Vector3d & x, std::size_t, std::vector<int> & near)
                                       {
                                         near.clear();
                                         const auto [first, last] = index.Candidates(x);
                                         for (const int * q = first; q != last; ++q)
                                           if (scene.Sections()[*q].Contains(x))
                                             near.push_back(*q);
                                       });

  for (const RuleResult * r : { &byLists, &byIndex })
  {
    const char * how = r == &byLists ? "brute-force lists" : "section index";
    EXPECT_FALSE(r->boxOutsideLattice) << how;
    EXPECT_EQ(r->claimed, bf.unionCount) << how;
    long wrongCount = 0, wrongClaimer = 0;
    std::string first;
    for (std::size_t p = 0; p < bf.lattice.Size(); ++p)
    {
      const int expected = bf.ExpectedClaimer(p);
      const int want = expected == -1 ? 0 : 1;
      if (r->claims[p] != want)
      {
        ++wrongCount;
        if (first.empty())
        {
          std::ostringstream m;
          m << how << ": lattice point " << p << " claimed " << int(r->claims[p]) << " times, first object "
            << bf.firstObject[p];
          first = m.str();
        }
      }
      else if (want == 1 && r->claimer[p] != expected)
      {
        ++wrongClaimer;
      }
    }
    EXPECT_EQ(wrongCount, 0) << first;
    EXPECT_EQ(wrongClaimer, 0) << how << ": claimed by a section other than the first rendered one";
  }
  for (std::size_t p = 0; p < bf.lattice.Size(); ++p)
  {
    if (bf.ExpectedClaimer(p) == -2)
    {
      ADD_FAILURE() << "a union point lies in no rendered section of its object";
      break;
    }
  }
  return { bf.unionCount, byLists.claimed, byIndex.claimed, static_cast<long>(bf.lattice.Size()), byLists.visited };
}

void
Record(const Outcome & o)
{
  ::testing::Test::RecordProperty("lattice_points", std::to_string(o.lattice));
  ::testing::Test::RecordProperty("union_points", std::to_string(o.unionCount));
  ::testing::Test::RecordProperty("claimed", std::to_string(o.claimedByLists));
  ::testing::Test::RecordProperty("box_points_visited", std::to_string(o.visited));
}

/** A trunk with two branches that start inside it (one an ellipse, one a centreline with radii
 * from its points), one object; a second object that crosses the trunk. */
vdrr::Scene
TreeScene()
{
  vdrr::CylinderSpec trunk = Hermite("trunk", { 0, 0, 0 }, { 20, 2, 0 }, { 20, 5, 0 }, { 20, -5, 0 }, 3.0, 2.0);
  vdrr::CylinderSpec branch1 = Hermite("branch1", { 7, 0.5, 0.3 }, { 13, 9, 4 }, { 3, 8, 3 }, { 4, 8, 2 }, 1.4, 1.0);
  branch1.section.shape = vdrr::CrossSectionSpec::Shape::Ellipse;
  branch1.section.ratio = 0.6;
  branch1.section.angleDeg = 30;
  vdrr::CylinderSpec branch2;
  branch2.name = "branch2";
  branch2.trajectory.type = vdrr::TrajectorySpec::Type::Centreline;
  branch2.trajectory.points = { { 14, 1, 0 }, { 16, -3, -1 }, { 18, -6, -3 }, { 19, -9, -3.5 } };
  branch2.trajectory.pointRadii = { 1.5, 1.3, 1.1, 1.0 };
  branch2.radiusFromPoints = true;
  vdrr::CylinderSpec cross = Straight("cross", { 10, -7, -5 }, { 10.5, 8, 6 }, 1.6);
  cross.mu = 0.08;
  vdrr::Scene scene;
  scene.objects.push_back(Object("tree", 0.02, { trunk, branch1, branch2 }));
  scene.objects.push_back(Object("crossing", 0.05, { cross, Straight("stub", { 4, -4, 0 }, { 4, 4, 0 }, 1.0) }));
  return scene;
}

/** A lens A ∩ B, then an object overlapping A outside B and one overlapping the lens. */
vdrr::Scene
IntersectionScene()
{
  vdrr::Scene scene;
  scene.objects.push_back(Object("lens",
                                 0.02,
                                 { Straight("A", { 0, 0, 0 }, { 16, 0, 0 }, 3.0),
                                   Hermite("B", { 8, -8, 0 }, { 8, 8, 0.5 }, { 10, 16, 0 }, { -10, 16, 0 }, 2.5, 2.5) },
                                 CsgExpression::Make(Op::Intersection, { L("A"), L("B") })));
  scene.objects.push_back(Object("after",
                                 0.05,
                                 { Straight("outsideB", { 2.2, -5, 0.1 }, { 2.2, 5, 0.1 }, 1.5),
                                   Straight("throughLens", { 11, -5, 1 }, { 11, 5, 1 }, 1.0) }));
  return scene;
}

/** (A ∪ B) \ (C ∪ D) with a branch B starting inside A; a later object that fills the hole C
 * leaves and reaches beyond it. */
vdrr::Scene
DifferenceScene()
{
  vdrr::Scene scene;
  scene.objects.push_back(Object(
    "hollow",
    0.02,
    { Straight("A", { 0, 0, 0 }, { 16, 0, 0 }, 3.0),
      Hermite("B", { 8, 0, 0 }, { 12, 8, 3 }, { 0, 8, 0 }, { 6, 6, 3 }, 1.5, 1.2),
      Straight("C", { 6, -5, 0.2 }, { 6, 5, 0.2 }, 1.5),
      Straight("D", { 12, -4, -4 }, { 12, 4, 4 }, 1.0) },
    CsgExpression::Make(Op::Difference, { CsgExpression::Make(Op::Union, { L("A"), L("B") }), L("C"), L("D") })));
  scene.objects.push_back(Object("plug", 0.05, { Straight("P", { 6.1, 0, -6 }, { 6.1, 0, 6 }, 1.0) }));
  return scene;
}

/** Three objects: a difference, an intersection, then a union over both; nested expressions. */
vdrr::Scene
MixedScene()
{
  vdrr::Scene scene;
  scene.objects.push_back(Object("first",
                                 0.02,
                                 { Hermite("A", { 0, 0, 0 }, { 12, 3, 0 }, { 12, 8, 0 }, { 12, -4, 3 }, 2.5, 1.5),
                                   Straight("B", { 5, -4, -1 }, { 5, 6, 1 }, 1.2) },
                                 CsgExpression::Make(Op::Difference, { L("A"), L("B") })));
  scene.objects.push_back(Object("second",
                                 0.05,
                                 { Straight("C", { 3, 0, -5 }, { 3, 0, 5 }, 2.0),
                                   Straight("D", { 0, 0, 1 }, { 8, 2, 1 }, 1.5),
                                   Straight("E", { 3, -3, 0 }, { 3, 3, 0 }, 1.0) },
                                 CsgExpression::Make(Op::Union,
                                                     { CsgExpression::Make(Op::Intersection, { L("C"), L("D") }),
                                                       CsgExpression::Make(Op::Difference, { L("E"), L("D") }) })));
  scene.objects.push_back(Object("third", 0.08, { Straight("F", { -2, 0.5, 0.5 }, { 14, 1.5, 0.5 }, 1.0) }));
  return scene;
}
} // namespace

TEST(ExactlyOnce, UnionTreeAndACrossingObject)
{
  const Outcome o = CheckExactlyOnce(TreeScene());
  EXPECT_EQ(o.claimedByLists, o.unionCount);
  EXPECT_EQ(o.claimedByIndex, o.unionCount);
  Record(o);
}

TEST(ExactlyOnce, IntersectionObject)
{
  const Outcome o = CheckExactlyOnce(IntersectionScene());
  EXPECT_EQ(o.claimedByLists, o.unionCount);
  EXPECT_EQ(o.claimedByIndex, o.unionCount);
  Record(o);
}

TEST(ExactlyOnce, DifferenceObject)
{
  const Outcome o = CheckExactlyOnce(DifferenceScene());
  EXPECT_EQ(o.claimedByLists, o.unionCount);
  EXPECT_EQ(o.claimedByIndex, o.unionCount);
  Record(o);
}

TEST(ExactlyOnce, NestedExpressionsAcrossThreeObjects)
{
  const Outcome o = CheckExactlyOnce(MixedScene());
  EXPECT_EQ(o.claimedByLists, o.unionCount);
  EXPECT_EQ(o.claimedByIndex, o.unionCount);
  Record(o);
}

TEST(ExactlyOnce, ExcludingEveryEarlierRenderedSectionLosesPointsAfterANonUnionObject)
{
  // Documentation/Method.md §6 read literally excludes a point lying in ANY earlier rendered section, of any
  // object. After an intersection or a difference that drops points of a rendered cylinder from
  // its object, a later object overlapping those points would then leave a hole: the rule must
  // exclude by earlier objects' expressions, as the test above does. This shows the difference.
  for (const vdrr::Scene & description : { IntersectionScene(), DifferenceScene() })
  {
    vdrr::SceneGeometryOptions options;
    options.sectionLength = D;
    const CompiledScene scene(description, options);
    const BruteForce bf(scene);
    long literal = 0;
    std::vector<std::uint8_t> seen(bf.lattice.Size(), 0);
    for (const Section & s : scene.Sections())
    {
      if (!s.rendered)
        continue;
      std::int64_t lo[3], hi[3];
      SnappedBox(s, lo, hi);
      for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
        for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
          for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
          {
            const std::size_t p = bf.lattice.Index(i, j, k);
            if (!s.Contains(Lattice::Point(i, j, k)) || seen[p])
              continue;
            seen[p] = 1; // joins X whether or not the expression held
            literal += bf.Expression(s.object, p);
          }
    }
    EXPECT_LT(literal, bf.unionCount);
  }
}
