#ifndef vdrrSplatter_h
#define vdrrSplatter_h

#include "vdrrProjectionGeometry.h"

#include <cmath>
#include <functional>
#include <vector>

namespace vdrr
{

/** \class Splatter
 * \brief Adds one droplet's path length to the pixels of a view (Documentation/Method.md §7).
 *
 * The droplet at x (radius ρ, absorption μ) adds μ·w·2√(ρ² − b²) to every pixel whose ray from the
 * source passes at distance b < ρ from x, with w = δ³/((4/3)πρ³). The candidate pixels are those
 * within the droplet's projected radius, taken conservatively (magnified, and stretched for the
 * obliquity of the ray to the detector); b itself is computed in 3-D for each of them.
 */
class Splatter
{
public:
  /** \param parallelFor  runs body(i) for i in [0, n), possibly in parallel: used to build the
   * per-view tables (one task per band of rows); empty means serially. */
  using ParallelFor = std::function<void(std::size_t n, const std::function<void(std::size_t)> & body)>;
  Splatter(const ProjectionGeometry & geometry, double rho, double weight, const ParallelFor & parallelFor = {});

  std::size_t PixelsPerView() const { return m_PixelsPerView; }

  /** Add the droplet at x to `image` (one view, row-major), only in rows [rowBegin, rowEnd). */
  void Splat(std::size_t view, const Eigen::Vector3d & x, double mu, float * image, unsigned rowBegin, unsigned rowEnd)
    const;

  /** Splat n droplets (positions xs, ys, zs; absorption mus) in order, as n calls of Splat would,
   * with the same result to the last bit. The projection of the whole block is computed first, in a
   * loop the compiler vectorises; the pixels then follow, four droplets at a time where their
   * footprints are small (Documentation/Method.md §7). */
  void SplatBlock(std::size_t view,
                  const double * xs,
                  const double * ys,
                  const double * zs,
                  const float * mus,
                  std::size_t n,
                  float * image,
                  unsigned rowBegin,
                  unsigned rowEnd) const;

  /** Droplets per SplatBlock call that the projector should use (its scratch arrays' size). */
  static constexpr std::size_t BlockSize = 64;

private:
  struct ViewData
  {
    Eigen::Vector3d source, origin, u, v, normal;
    double su, sv;
    double inverseSu, inverseSv;
    std::vector<float> inverseRayLength2; ///< 1/|P − S|² for every pixel centre P
    double planeDistance;                 ///< (origin − source)·normal
    double inversePlaneDistance;
    double originU, originV; ///< (origin − source)·u and ·v
    int columns, rows;
    double footprintFactor; ///< bound on 1/(cos α·cos²(φ + α)) over the detector, for α ≤ asin(SmallAngle)
  };
  /** Droplets seen under a half-angle below asin(SmallAngle) use the per-view footprint bound. */
  static constexpr double SmallAngle = 0.02;

  /** What SplatBlock computes for each droplet of a block before any pixel: t (the magnification
   * at x), the pixel position (ci, cj) of its projection, the conservative projected radius, |w|²
   * and w·n (w = x − S), and the quadratic form (qa, qb, qc) of b² on the detector. */
  struct ProjectedBlock
  {
    double t[BlockSize], ci[BlockSize], cj[BlockSize], radius[BlockSize], w2[BlockSize], wn[BlockSize], qa[BlockSize],
      qb[BlockSize], qc[BlockSize];
  };

  /** Add the footprint of droplet k of the block, any size, one pixel at a time. */
  void SplatPixels(const ViewData & d,
                   const ProjectedBlock & p,
                   std::size_t k,
                   double mu,
                   float * image,
                   unsigned rowBegin,
                   unsigned rowEnd) const;
  /** Add the footprints of the block's droplets, four droplets at a time, where they fit in a
   * window of 4 × 4 pixels; SplatPixels does the others. Needs 4 columns and 4 rows in
   * [rowBegin, rowEnd). */
  void SplatWindowed(const ViewData & d,
                     const ProjectedBlock & p,
                     std::size_t count,
                     const float * mus,
                     std::size_t muStride,
                     float * image,
                     unsigned rowBegin,
                     unsigned rowEnd) const;
  /** Four droplets' windows (SplatWindowed): boxes, windows, where each window starts in the
   * image, μ and scale, and which droplets SplatPixels does (−1). Vector types where GCC or Clang
   * has them. */
  struct GroupWindows;
  /** SplatWindowed for droplets k … k + 3, with windows of Rows × Columns pixels. */
  template<int Rows, int Columns>
  void SplatGroupWindows(const ViewData & d,
                         const GroupWindows & g,
                         const ProjectedBlock & p,
                         std::size_t k,
                         float * image) const;
  std::vector<ViewData> m_Views;
  double m_Rho;
  double m_Rho2;
  double m_Weight;
  std::size_t m_PixelsPerView = 0;
};

} // namespace vdrr

#endif
