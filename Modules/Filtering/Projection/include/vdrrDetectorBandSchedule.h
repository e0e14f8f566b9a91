#ifndef vdrrDetectorBandSchedule_h
#define vdrrDetectorBandSchedule_h

#include "itkMultiThreaderBase.h"

#include <cstddef>
#include <functional>

namespace vdrr
{

/** \class DetectorBandSchedule
 * \brief How a ray-casting projector spreads one view over threads: bands of detector rows, in
 * chunks, with progress between chunks.
 *
 * A task is one band of `bandRows` rows (a row of detector tiles, set up once for all its rays).
 * Bands are visited in a scattered order (i·stride mod bands, stride coprime with the number of
 * bands and near bands/φ), so that every chunk, and each work unit's contiguous share of it, spreads
 * over the whole detector and the work balances; a chunk is at least four tasks per work unit and
 * a sixteenth of the view. The schedule decides only who computes which band when: every pixel is
 * computed on its own, so the image is the same whatever the number of threads. */
class DetectorBandSchedule
{
public:
  /** `threader` may be null (everything on the calling thread). */
  DetectorBandSchedule(unsigned rows, unsigned bandRows, itk::MultiThreaderBase * threader);

  std::size_t NumberOfBands() const { return m_Bands; }
  unsigned NumberOfWorkUnits() const { return m_WorkUnits; }

  /** Calls trace(band) once for every band, in parallel within a chunk; after each chunk calls
   * progress (when set) with the fraction of the bands done, from the calling thread. */
  void Run(const std::function<void(std::size_t band)> & trace, const std::function<void(double)> & progress) const;

private:
  itk::MultiThreaderBase * m_Threader;
  std::size_t m_Bands;
  std::size_t m_Stride;
  unsigned m_WorkUnits;
  std::size_t m_BandsPerChunk;
};

} // namespace vdrr

#endif
