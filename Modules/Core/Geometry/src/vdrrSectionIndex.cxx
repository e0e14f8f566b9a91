#include "vdrrSectionIndex.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vdrr
{

namespace
{
/** Upper bound on the number of grid cells, so that the index stays O(sections) in memory. */
constexpr double MaximumCells = 4.0e6;
} // namespace

SectionIndex::SectionIndex(const std::vector<Section> & sections, double cellSize)
{
  if (sections.empty())
  {
    m_CellStart.assign(1, 0);
    return;
  }
  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(sections.size());
  Eigen::AlignedBox3d all;
  all.setEmpty();
  std::vector<double> extents;
  for (const Section & s : sections)
  {
    boxes.push_back(s.Bounds());
    all.extend(boxes.back());
    extents.push_back(boxes.back().sizes().maxCoeff());
  }
  if (!(cellSize > 0))
  {
    // A cell about the size of a typical section box: a point then sees the few sections around it.
    std::nth_element(extents.begin(), extents.begin() + extents.size() / 2, extents.end());
    cellSize = extents[extents.size() / 2];
  }
  const Eigen::Vector3d size = all.sizes();
  const double volumeCells = (size.array() / cellSize + 1).prod();
  if (volumeCells > MaximumCells)
  {
    cellSize *= std::cbrt(volumeCells / MaximumCells);
  }
  m_CellSize = cellSize;
  m_InverseCell = 1 / cellSize;
  m_Origin = all.min();
  for (int a = 0; a < 3; ++a)
  {
    m_Dims[a] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(size[a] * m_InverseCell)) + 1);
    m_Extent[a] = static_cast<double>(m_Dims[a]);
  }
  const std::size_t cells = static_cast<std::size_t>(m_Dims[0] * m_Dims[1] * m_Dims[2]);

  auto cellRange = [&](const Eigen::AlignedBox3d & b, std::int64_t lo[3], std::int64_t hi[3])
  {
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::clamp<std::int64_t>(
        static_cast<std::int64_t>(std::floor((b.min()[a] - m_Origin[a]) * m_InverseCell)), 0, m_Dims[a] - 1);
      hi[a] = std::clamp<std::int64_t>(
        static_cast<std::int64_t>(std::floor((b.max()[a] - m_Origin[a]) * m_InverseCell)), 0, m_Dims[a] - 1);
    }
  };
  auto forEachCell = [&](const Eigen::AlignedBox3d & b, auto && visit)
  {
    std::int64_t lo[3], hi[3];
    cellRange(b, lo, hi);
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
          visit(static_cast<std::size_t>((k * m_Dims[1] + j) * m_Dims[0] + i));
  };

  // Counting sort into cells; sections are visited in order, so each cell's list is ascending.
  std::vector<std::uint32_t> counts(cells + 1, 0);
  for (const auto & b : boxes)
  {
    forEachCell(b, [&](std::size_t c) { ++counts[c + 1]; });
  }
  for (std::size_t c = 0; c < cells; ++c)
  {
    counts[c + 1] += counts[c];
  }
  m_CellStart = counts;
  m_Entries.resize(counts[cells]);
  std::vector<std::uint32_t> fill(counts.begin(), counts.end() - 1);
  for (std::size_t s = 0; s < boxes.size(); ++s)
  {
    forEachCell(boxes[s], [&](std::size_t c) { m_Entries[fill[c]++] = static_cast<int>(s); });
  }
}

} // namespace vdrr
