#include "vdrrDetectorBandSchedule.h"

#include <algorithm>
#include <numeric>

namespace vdrr
{

namespace
{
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
} // namespace

DetectorBandSchedule::DetectorBandSchedule(unsigned rows, unsigned bandRows, itk::MultiThreaderBase * threader)
  : m_Threader(threader)
  , m_Bands((rows + bandRows - 1) / bandRows)
  , m_Stride(ScatterStride(m_Bands))
  , m_WorkUnits(threader ? std::max(1u, threader->GetNumberOfWorkUnits()) : 1u)
  , m_BandsPerChunk(std::max<std::size_t>(4 * m_WorkUnits, (m_Bands + 15) / 16))
{
}

void
DetectorBandSchedule::Run(const std::function<void(std::size_t band)> & trace,
                          const std::function<void(double)> & progress) const
{
  for (std::size_t first = 0; first < m_Bands; first += m_BandsPerChunk)
  {
    const std::size_t count = std::min<std::size_t>(m_BandsPerChunk, m_Bands - first);
    const auto body = [&](std::size_t t) { trace(((first + t) * m_Stride) % m_Bands); };
    if (m_Threader)
    {
      m_Threader->ParallelizeArray(
        0, count, [&body](itk::SizeValueType t) { body(t); }, nullptr);
    }
    else
    {
      for (std::size_t t = 0; t < count; ++t)
        body(t);
    }
    if (progress)
    {
      progress(static_cast<double>(first + count) / static_cast<double>(m_Bands));
    }
  }
}

} // namespace vdrr
