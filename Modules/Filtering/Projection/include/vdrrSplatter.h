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
   * loop the compiler vectorises; the pixels then follow droplet by droplet. */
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

  /** Add the footprint of one projected droplet (the pixel part of Splat): t, its pixel position
   * (ci, cj), the block's projected radius, |w|² and w·n (w = x − S), and the quadratic form
   * (a, b, c) of b² on the detector, all computed by SplatBlock. */
  void SplatPixels(const ViewData & d,
                   double t,
                   double ci,
                   double cj,
                   double radius,
                   double w2,
                   double wn,
                   double a,
                   double b,
                   double c,
                   double mu,
                   float * image,
                   unsigned rowBegin,
                   unsigned rowEnd) const;
  std::vector<ViewData> m_Views;
  double m_Rho;
  double m_Rho2;
  double m_Weight;
  std::size_t m_PixelsPerView = 0;
};

} // namespace vdrr

#endif
