// The spatial index over sections (Documentation/Method.md §6 [beyond]): it may list too many sections for a
// point, never too few, and lists them in priority order.

#include "vdrrSectionIndex.h"
#include "vdrrGeometryTestHelpers.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace
{
using vdrr::Section;
using vdrr::testing::Rng;
using vdrr::testing::Uniform;
using vdrr::testing::UniformInBox;

std::vector<Section>
RandomSections(Rng & rng, int cylinders)
{
  std::vector<Section> all;
  int rejected = 0;
  for (int c = 0; c < cylinders; ++c)
  {
    for (const Section & s : vdrr::testing::RandomCylinderSections(rng, Uniform(rng, 0.3, 1.5), rejected))
    {
      all.push_back(s);
    }
  }
  return all;
}

/** Points spread over the sections' bounds (enlarged) and points placed inside random sections,
 * so that both the misses and the hits are exercised. */
std::vector<Eigen::Vector3d>
TestPoints(Rng & rng, const std::vector<Section> & sections, int count)
{
  Eigen::AlignedBox3d all;
  all.setEmpty();
  for (const auto & s : sections)
  {
    all.extend(s.Bounds());
  }
  const Eigen::Vector3d grow = 0.1 * all.sizes() + Eigen::Vector3d::Constant(1);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < count; ++k)
  {
    if (k % 2 == 0)
    {
      points.push_back(UniformInBox(rng, all.min() - grow, all.max() + grow));
    }
    else
    {
      const Section & s = sections[std::uniform_int_distribution<std::size_t>(0, sections.size() - 1)(rng)];
      const double w = Uniform(rng, -0.05, 1.05) * s.chord;
      Eigen::Vector3d e1, e2;
      vdrr::testing::PerpendicularBasis(s.axis, e1, e2);
      const double psi = Uniform(rng, 0, 2 * M_PI);
      points.push_back(s.p1 + w * s.axis +
                       Uniform(rng, 0, 1.05) * s.RadiusAt(w) * (std::cos(psi) * e1 + std::sin(psi) * e2));
    }
  }
  return points;
}

void
CheckIndex(const std::vector<Section> & sections,
           const vdrr::SectionIndex & index,
           const std::vector<Eigen::Vector3d> & points,
           long & contained,
           double & meanCandidates)
{
  long candidates = 0;
  for (const Eigen::Vector3d & x : points)
  {
    const auto [first, last] = index.Candidates(x);
    ASSERT_TRUE((first == nullptr) == (last == nullptr));
    // Strictly ascending: sorted, and no section listed twice.
    ASSERT_TRUE(std::adjacent_find(first, last, [](int p, int q) { return p >= q; }) == last)
      << "candidates of " << x.transpose() << " not strictly ascending";
    candidates += last - first;
    for (std::size_t s = 0; s < sections.size(); ++s)
    {
      if (sections[s].Contains(x))
      {
        ++contained;
        ASSERT_TRUE(std::binary_search(first, last, static_cast<int>(s)))
          << "section " << s << " contains " << x.transpose() << " but is not a candidate (cell size "
          << index.CellSize() << ")";
      }
    }
  }
  meanCandidates = static_cast<double>(candidates) / points.size();
}
} // namespace

TEST(SectionIndex, CandidatesIncludeEveryContainingSection)
{
  Rng rng(401);
  for (int trial = 0; trial < 6; ++trial)
  {
    const auto sections = RandomSections(rng, 2 + 4 * trial);
    const auto points = TestPoints(rng, sections, 4000);
    for (double cell : { 0.0, 0.37, 2.0, 15.0, 1e-3 })
    {
      SCOPED_TRACE("trial " + std::to_string(trial) + ", cell " + std::to_string(cell));
      const vdrr::SectionIndex index(sections, cell);
      EXPECT_GT(index.NumberOfCells(), 0u);
      EXPECT_GE(index.NumberOfEntries(), sections.size());
      // Requests for absurdly small cells are coarsened to stay within the memory bound.
      EXPECT_LE(index.NumberOfCells(), 4.2e6);
      long contained = 0;
      double mean = 0;
      CheckIndex(sections, index, points, contained, mean);
      EXPECT_GT(contained, 500);
      EXPECT_LT(mean, static_cast<double>(sections.size())) << "the index lists fewer sections than all";
    }
  }
}

TEST(SectionIndex, PointsOutsideTheGridHaveNoCandidatesAndAreInNoSection)
{
  Rng rng(402);
  const auto sections = RandomSections(rng, 5);
  const vdrr::SectionIndex index(sections);
  Eigen::AlignedBox3d all;
  all.setEmpty();
  for (const auto & s : sections)
  {
    all.extend(s.Bounds());
  }
  for (int k = 0; k < 20000; ++k)
  {
    Eigen::Vector3d x = UniformInBox(rng, all.min(), all.max());
    const int axis = k % 3;
    x[axis] = (k / 3) % 2 == 0 ? all.min()[axis] - Uniform(rng, 1e-6, 50)
                               : all.max()[axis] + index.CellSize() + Uniform(rng, 0, 50);
    const auto [first, last] = index.Candidates(x);
    EXPECT_EQ(first, last);
    for (const auto & s : sections)
    {
      ASSERT_FALSE(s.Contains(x));
    }
  }
  const Eigen::Vector3d nan(std::nan(""), 0, 0);
  const auto [first, last] = index.Candidates(nan);
  EXPECT_EQ(first, last);
}

TEST(SectionIndex, EmptyIndexHasNoCandidates)
{
  const vdrr::SectionIndex index({});
  const auto [first, last] = index.Candidates(Eigen::Vector3d::Zero());
  EXPECT_EQ(first, last);
  EXPECT_EQ(index.NumberOfEntries(), 0u);
}
