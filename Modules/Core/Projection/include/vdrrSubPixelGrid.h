#ifndef vdrrSubPixelGrid_h
#define vdrrSubPixelGrid_h

#include <cstddef>

namespace vdrr
{

/** \class SubPixelGrid
 * \brief The rays of one pixel with supersampling k: through the centres of a regular k × k grid of
 * sub-pixels, each weighing 1/k² in the pixel's average (estimating the average over its area).
 *
 * Every renderer that traces rays per pixel (the exact projector, the thorax phantom) takes its
 * rays from here, so that their images sample the same points of the detector and add up pixel by
 * pixel (the angiogram's vessel and anatomy images). Coordinates are continuous pixel indices of
 * ProjectionView::PixelCentre: pixel (i, j) covers [i − 0.5, i + 0.5) × [j − 0.5, j + 0.5), and
 * k = 1 gives its centre (i, j) exactly. */
class SubPixelGrid
{
public:
  /** k >= 1 rays along each detector axis (callers check k). */
  explicit SubPixelGrid(unsigned raysPerSide)
    : m_RaysPerSide(raysPerSide)
    , m_Inverse(1.0 / raysPerSide)
    , m_Weight(1.0 / (static_cast<double>(raysPerSide) * raysPerSide))
  {
  }

  unsigned RaysPerSide() const { return m_RaysPerSide; }
  std::size_t RaysPerPixel() const { return static_cast<std::size_t>(m_RaysPerSide) * m_RaysPerSide; }
  /** 1/k², each ray's weight in its pixel's average. */
  double Weight() const { return m_Weight; }

  /** The continuous index, along one axis, of the centre of sub-pixel `sub` (0 ≤ sub < k) of pixel
   * `pixel`. */
  double Coordinate(std::size_t pixel, unsigned sub) const
  {
    return static_cast<double>(pixel) + (sub + 0.5) * m_Inverse - 0.5;
  }

  /** Calls ray(ii, jj) for the k² rays of pixel (column, row), row of sub-pixels by row (so the
   * sum of their values is always taken in the same order). */
  template<typename TRay>
  void ForEachRay(std::size_t column, std::size_t row, TRay && ray) const
  {
    for (unsigned b = 0; b < m_RaysPerSide; ++b)
    {
      const double jj = Coordinate(row, b);
      for (unsigned a = 0; a < m_RaysPerSide; ++a)
      {
        ray(Coordinate(column, a), jj);
      }
    }
  }

private:
  unsigned m_RaysPerSide;
  double m_Inverse;
  double m_Weight;
};

} // namespace vdrr

#endif
