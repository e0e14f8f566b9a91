#ifndef vdrrSplatter_h
#define vdrrSplatter_h

#include "vdrrProjectionGeometry.h"

#include <cmath>
#include <cstdint>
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
  Splatter(const ProjectionGeometry & geometry, double rho, double weight);

  std::size_t PixelsPerView() const { return m_PixelsPerView; }

  /** Add the droplet at x to `image` (one view, row-major), only in rows [rowBegin, rowEnd). */
  void Splat(std::size_t view, const Eigen::Vector3d & x, double mu, float * image, unsigned rowBegin, unsigned rowEnd)
    const;

  /** Splat n droplets (positions xs, ys, zs; absorption mus) in order, as n calls of Splat would,
   * with the same result to the last bit. The projection of the whole block is computed first,
   * eight droplets at once; each droplet whose footprint fits in 2 × 2 or 4 × 4 pixels then takes a
   * window of those pixels: one vector for 4 × 4, and runs of 2 × 2 windows eight or four droplets
   * at once (Documentation/Method.md §7). */
  void SplatBlock(std::size_t view,
                  const double * xs,
                  const double * ys,
                  const double * zs,
                  const float * mus,
                  std::size_t n,
                  float * image,
                  unsigned rowBegin,
                  unsigned rowEnd) const;

  /** A droplet of the lattice of step δ, at (i, j, k)·δ, with absorption mu: the point-sampling
   * projector's droplets as it keeps them. */
  struct LatticeDroplet
  {
    std::int32_t i, j, k;
    float mu;
  };

  /** SplatBlock of n droplets of the lattice of step delta, to the last bit as SplatBlock of their
   * positions (i·δ, j·δ, k·δ) would: read eight at a time from the array itself, so that the
   * views of a multi-view render do not each copy the droplets into coordinates first. */
  void SplatLattice(std::size_t view,
                    const LatticeDroplet * droplets,
                    std::size_t n,
                    double delta,
                    float * image,
                    unsigned rowBegin,
                    unsigned rowEnd) const;

  /** Droplets the block projection takes at once (its scratch arrays' size); a multiple of the
   * eight droplets it projects at a time. */
  static constexpr std::size_t BlockSize = 64;

private:
  struct ViewData
  {
    Eigen::Vector3d source, origin, u, v, normal;
    double su, sv;
    double inverseSu, inverseSv;
    double planeDistance; ///< (origin − source)·normal
    double inversePlaneDistance;
    double originU, originV; ///< (origin − source)·u and ·v
    int columns, rows;
    double footprintFactor; ///< bound on 1/(cos α·cos²(φ + α)) over the detector, for α ≤ asin(SmallAngle)
  };
  /** Droplets seen under a half-angle below asin(SmallAngle) use the per-view footprint bound. */
  static constexpr double SmallAngle = 0.02;

  /** What SplatBlock computes for each droplet of a block before any pixel: the footprint box
   * [i0, i1] × [j0, j1] in the task's rows (from the conservative projected radius), the pixel
   * (baseI, baseJ) below the projection and the projection's offset (fu, fv) from it, what b²
   * needs (vdrrSplatter.cxx, SquaredDistance), the scale 2μw of its path length, and how the
   * droplet is splatted (kind). */
  struct ProjectedBlock
  {
    std::int32_t i0[BlockSize], i1[BlockSize], j0[BlockSize], j1[BlockSize], baseI[BlockSize], baseJ[BlockSize];
    float fu[BlockSize], fv[BlockSize], qa[BlockSize], qb[BlockSize], qc2[BlockSize], hu2[BlockSize], hv2[BlockSize],
      h2[BlockSize], scale[BlockSize];
    std::int32_t kind[BlockSize]; ///< how it is splatted (vdrrSplatter.cxx: Kind)
  };

  /** SplatBlock and SplatLattice: the droplets from either kind of array (vdrrSplatter.cxx). */
  template<class Droplets>
  void SplatDroplets(std::size_t view,
                     const Droplets & droplets,
                     std::size_t n,
                     float * image,
                     unsigned rowBegin,
                     unsigned rowEnd) const;
  /** Add the footprint of droplet k of the block (at `position`; `near` the source, or not), any
   * size, one pixel at a time. */
  void SplatPixels(const ViewData & d,
                   const ProjectedBlock & p,
                   std::size_t k,
                   const double * position,
                   bool near,
                   float * image,
                   unsigned rowBegin,
                   unsigned rowEnd) const;
  /** Add the 2 × 2 windows of droplets k … k + Group − 1 of the block (all of that kind, or to be
   * skipped), in their order. */
  template<std::size_t Group>
  void SplatGroup(const ViewData & d, const ProjectedBlock & p, std::size_t k, float * image, int endRow) const;
  std::vector<ViewData> m_Views;
  double m_Rho;
  double m_Rho2;
  double m_Weight;
  std::size_t m_PixelsPerView = 0;
};

} // namespace vdrr

#endif
