#ifndef vdrrSectionIndex_h
#define vdrrSectionIndex_h

#include "vdrrSection.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace vdrr
{

/** \class SectionIndex
 * \brief A uniform grid over section bounds, so that a point's membership test touches only the
 * sections near it (Documentation/Method.md §6 [beyond]). Each cell lists, in ascending order, the indices of the
 * sections whose bounds overlap it.
 */
class SectionIndex
{
public:
  /** \param cellSize  edge of a grid cell in mm; 0 picks the median extent of a section box. */
  explicit SectionIndex(const std::vector<Section> & sections, double cellSize = 0);

  /** Candidate sections for a point (sorted ascending); empty outside the grid. */
  std::pair<const int *, const int *> Candidates(const Eigen::Vector3d & x) const
  {
    const Eigen::Vector3d g = (x - m_Origin) * m_InverseCell;
    // Range-check in floating point first: converting ±inf or NaN to an integer is undefined.
    if (!(g.x() >= 0 && g.y() >= 0 && g.z() >= 0 && g.x() < m_Extent[0] && g.y() < m_Extent[1] && g.z() < m_Extent[2]))
    {
      return { nullptr, nullptr };
    }
    const auto i = std::min(static_cast<std::int64_t>(g.x()), m_Dims[0] - 1);
    const auto j = std::min(static_cast<std::int64_t>(g.y()), m_Dims[1] - 1);
    const auto k = std::min(static_cast<std::int64_t>(g.z()), m_Dims[2] - 1);
    const std::size_t cell = static_cast<std::size_t>((k * m_Dims[1] + j) * m_Dims[0] + i);
    return { m_Entries.data() + m_CellStart[cell], m_Entries.data() + m_CellStart[cell + 1] };
  }

  double CellSize() const { return m_CellSize; }
  std::size_t NumberOfCells() const { return m_CellStart.empty() ? 0 : m_CellStart.size() - 1; }
  std::size_t NumberOfEntries() const { return m_Entries.size(); }

private:
  Eigen::Vector3d m_Origin = Eigen::Vector3d::Zero();
  double m_CellSize = 1;
  double m_InverseCell = 1;
  std::int64_t m_Dims[3] = { 0, 0, 0 };
  double m_Extent[3] = { 0, 0, 0 }; ///< m_Dims as doubles, for the range check
  std::vector<std::uint32_t> m_CellStart;
  std::vector<int> m_Entries;
};

} // namespace vdrr

#endif
