#include "vdrrSplatter.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "vdrrTargetClones.h"

// The pixel loops are inlined into each instruction-set clone of SplatBlock; left to itself, the
// compiler calls them as functions of the baseline instruction set.
#if defined(__GNUC__)
#define VDRR_INLINE [[gnu::always_inline]] inline
#else
#define VDRR_INLINE inline
#endif

namespace vdrr
{

namespace
{
// std::floor and std::ceil are library calls on baseline x86-64 (no SSE4.1 rounding instruction);
// these are the same for the values in question (|x| < 2^31) and inline to a conversion.
inline int
FloorToInt(double x)
{
  const int i = static_cast<int>(x);
  return i - (x < i);
}

inline int
CeilToInt(double x)
{
  const int i = static_cast<int>(x);
  return i + (x > i);
}

#if defined(__GNUC__)
// Four droplets at once (Splatter::SplatWindowed), as GCC and Clang vector types: one instruction
// per operation with AVX, two on baseline x86-64. Comparisons give masks of −1 (true) and 0.
#define VDRR_WINDOWED_SPLAT 1
// These helpers are always inlined, so no vector is ever passed by the baseline ABI.
#pragma GCC diagnostic ignored "-Wpsabi"
using Double4 = double __attribute__((vector_size(4 * sizeof(double))));
using Float4 = float __attribute__((vector_size(4 * sizeof(float))));
using Int4 = std::int32_t __attribute__((vector_size(4 * sizeof(std::int32_t))));
constexpr std::size_t Lanes = 4;

template<class Vector, class T>
VDRR_INLINE Vector
LoadLanes(const T * p)
{
  Vector v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

VDRR_INLINE Double4
Broadcast(double x)
{
  return Double4 {} + x;
}

/** max(lo, min(x, hi)) lane by lane; a NaN lane gives lo. */
VDRR_INLINE Double4
Clamp(Double4 x, double lo, double hi)
{
  x = x > lo ? x : Broadcast(lo);
  return x < hi ? x : Broadcast(hi);
}

/** FloorToInt and CeilToInt lane by lane (a true mask is −1). */
VDRR_INLINE Int4
FloorToInt(Double4 x)
{
  const Int4 i = __builtin_convertvector(x, Int4);
  return i + __builtin_convertvector(x < __builtin_convertvector(i, Double4), Int4);
}

VDRR_INLINE Int4
CeilToInt(Double4 x)
{
  const Int4 i = __builtin_convertvector(x, Int4);
  return i - __builtin_convertvector(x > __builtin_convertvector(i, Double4), Int4);
}

VDRR_INLINE Int4
Max(Int4 a, Int4 b)
{
  return a > b ? a : b;
}

VDRR_INLINE Int4
Min(Int4 a, Int4 b)
{
  return a < b ? a : b;
}
#endif
} // namespace

#if VDRR_WINDOWED_SPLAT
struct Splatter::GroupWindows
{
  Int4 i0, i1, j0, j1;   // the footprint boxes, as SplatPixels computes them
  Int4 windowI, windowJ; // each window's first column and row
  Int4 general;          // −1: SplatPixels does this droplet
  Int4 offset;           // windowJ · columns + windowI (a view has fewer than 2³¹ pixels)
  Float4 scale;          // 2μw
  const float * mu;      // the four droplets' μ, every muStride
  std::size_t muStride;
  std::size_t droplets; // of the four that are in the block
  bool allWindowed;     // four droplets, none for SplatPixels
  unsigned rowBegin, rowEnd;
};
#endif

Splatter::Splatter(const ProjectionGeometry & geometry, double rho, double weight, const ParallelFor & parallelFor)
  : m_Rho(rho)
  , m_Rho2(rho * rho)
  , m_Weight(weight)
{
  for (const ProjectionView & view : geometry.Views())
  {
    ViewData d;
    d.source = view.Source();
    d.origin = view.DetectorOrigin();
    d.u = view.UAxis();
    d.v = view.VAxis();
    d.normal = view.DetectorNormal();
    d.su = view.Detector().spacing[0];
    d.sv = view.Detector().spacing[1];
    d.inverseSu = 1 / d.su;
    d.inverseSv = 1 / d.sv;
    d.planeDistance = (d.origin - d.source).dot(d.normal);
    d.inversePlaneDistance = 1 / d.planeDistance;
    d.originU = (d.origin - d.source).dot(d.u);
    d.originV = (d.origin - d.source).dot(d.v);
    d.columns = static_cast<int>(view.Detector().size[0]);
    d.rows = static_cast<int>(view.Detector().size[1]);
    // The largest obliquity φ of a ray to the detector is at a corner of the pixel grid (the
    // obliquity grows with the distance from the foot of the normal, and the grid is convex).
    double cosPhi = 1;
    for (double i : { 0.0, d.columns - 1.0 })
    {
      for (double j : { 0.0, d.rows - 1.0 })
      {
        const Eigen::Vector3d ray = view.PixelCentre(i, j) - d.source;
        cosPhi = std::min(cosPhi, std::abs(ray.dot(d.normal)) / ray.norm());
      }
    }
    const double phi = std::acos(std::clamp(cosPhi, 0.0, 1.0));
    const double alpha = std::asin(SmallAngle);
    const double cosTilted = std::max(1e-3, std::cos(std::min(phi + alpha, 0.5 * M_PI)));
    d.footprintFactor = 1 / (std::cos(alpha) * cosTilted * cosTilted);
    d.inverseRayLength2.resize(static_cast<std::size_t>(d.columns) * static_cast<std::size_t>(d.rows));
    m_PixelsPerView = static_cast<std::size_t>(d.columns) * static_cast<std::size_t>(d.rows);
    m_Views.push_back(std::move(d));
  }
  // 1/|P − S|² for every pixel centre P of every view, one task per (view, band of 64 rows).
  constexpr int bandRows = 64;
  const int bands = m_Views.empty() ? 0 : (m_Views.front().rows + bandRows - 1) / bandRows;
  const auto fill = [this, bands](std::size_t task)
  {
    ViewData & d = m_Views[task / bands];
    const int band = static_cast<int>(task % bands);
    const Eigen::Vector3d toOrigin = d.origin - d.source;
    const Eigen::Vector3d stepU = d.su * d.u;
    for (int j = band * bandRows; j < std::min(d.rows, (band + 1) * bandRows); ++j)
    {
      const Eigen::Vector3d rowStart = toOrigin + (j * d.sv) * d.v;
      float * out = d.inverseRayLength2.data() + static_cast<std::size_t>(j) * d.columns;
      for (int i = 0; i < d.columns; ++i)
      {
        out[i] = static_cast<float>(1 / (rowStart + i * stepU).squaredNorm());
      }
    }
  };
  const std::size_t tasks = m_Views.size() * static_cast<std::size_t>(bands);
  if (parallelFor)
  {
    parallelFor(tasks, fill);
  }
  else
  {
    for (std::size_t task = 0; task < tasks; ++task)
      fill(task);
  }
}

void
Splatter::Splat(std::size_t view,
                const Eigen::Vector3d & x,
                double mu,
                float * image,
                unsigned rowBegin,
                unsigned rowEnd) const
{
  const float m = static_cast<float>(mu);
  SplatBlock(view, &x.x(), &x.y(), &x.z(), &m, 1, image, rowBegin, rowEnd);
}

// Documentation/Method.md §7, b from the detector plane: with h = H − S (H the projection of x) and
// Δ = P − H for a pixel P, (P − S) × (x − S) = Δ × h / t, so b² = (|Δ|²|h|² − (Δ·h)²) / (t²·|P − S|²).
// With Δ = du·u + dv·v the numerator is the quadratic form qa·du² + 2qc·du·dv + qb·dv² (nothing
// cancels: everything is in terms of the small offset Δ), and 1/|P − S|² comes from a per-view
// table, so a pixel costs a handful of multiplications and no division. Both ways of visiting the
// pixels (SplatPixels, SplatWindowed) compute each pixel with these functions, one droplet at a time
// (Real = double) or four (Real = Double4), so they agree to the last bit.
namespace
{
template<class Real>
struct FootprintRow
{
  Real linear, constant; // 2qc·dv and qb·dv², the parts of the form fixed along a row
};

template<class Real>
VDRR_INLINE FootprintRow<Real>
RowTerms(Real qb, Real qc, Real dv)
{
  return { 2 * qc * dv, qb * dv * dv };
}

template<class Real>
VDRR_INLINE Real
SquaredDistance(Real qa, const FootprintRow<Real> & row, Real du, Real inverseRayLength2)
{
  return ((qa * du + row.linear) * du + row.constant) * inverseRayLength2;
}

/** √(ρ² − b²) for b < ρ, else 0: half the path length s(b) = 2√(ρ² − b²) (the caller's scale has
 * the 2). Branch-free (adding an exact 0 outside the droplet changes nothing): whether a pixel of
 * the footprint box falls inside the droplet is too irregular for a branch predictor. Single
 * precision is what the image stores anyway. */
VDRR_INLINE float
PathLength(double b2, double rho2)
{
  return std::sqrt(static_cast<float>(std::max(rho2 - b2, 0.0)));
}

#if VDRR_WINDOWED_SPLAT
/** PathLength lane by lane (std::max(x, 0) is x < 0 ? 0 : x). */
VDRR_INLINE Float4
PathLength(Double4 b2, double rho2)
{
  Double4 inside = rho2 - b2;
  inside = inside < 0 ? Broadcast(0) : inside;
  const Float4 insideF = __builtin_convertvector(inside, Float4);
  Float4 s;
  for (std::size_t l = 0; l < Lanes; ++l)
    s[l] = std::sqrt(insideF[l]);
  return s;
}
#endif
} // namespace

#if VDRR_WINDOWED_SPLAT
template<int Rows, int Columns>
VDRR_INLINE void
Splatter::SplatGroupWindows(const ViewData & d,
                            const GroupWindows & g,
                            const ProjectedBlock & p,
                            std::size_t k,
                            float * image) const
{
  // The Rows × Columns pixels of each of the four windows, lane by lane, as SplatPixels computes
  // them.
  const Double4 ci = LoadLanes<Double4>(p.ci + k);
  const Double4 cj = LoadLanes<Double4>(p.cj + k);
  const Double4 qa = LoadLanes<Double4>(p.qa + k);
  const Double4 qb = LoadLanes<Double4>(p.qb + k);
  const Double4 qc = LoadLanes<Double4>(p.qc + k);
  const float * inverseRayLength2 = d.inverseRayLength2.data();
  const std::ptrdiff_t columns = d.columns;
  float value[Rows * Columns][Lanes];
  Int4 inColumns[Columns];
  for (int c = 0; c < Columns; ++c)
  {
    const Int4 i = g.windowI + c;
    inColumns[c] = (i >= g.i0) & (i <= g.i1);
  }
  for (int r = 0; r < Rows; ++r)
  {
    const Int4 j = g.windowJ + r;
    const FootprintRow<Double4> row = RowTerms(qb, qc, (__builtin_convertvector(j, Double4) - cj) * d.sv);
    const Int4 inRows = (j >= g.j0) & (j <= g.j1);
    for (int c = 0; c < Columns; ++c)
    {
      const Int4 i = g.windowI + c;
      Float4 inverse;
      for (std::size_t l = 0; l < Lanes; ++l)
        inverse[l] = inverseRayLength2[static_cast<std::ptrdiff_t>(g.offset[l]) + r * columns + c];
      const Double4 du = (__builtin_convertvector(i, Double4) - ci) * d.su;
      const Float4 s = PathLength(SquaredDistance(qa, row, du, __builtin_convertvector(inverse, Double4)), m_Rho2);
      const Float4 contribution = (inRows & inColumns[c]) ? g.scale * s : Float4 {};
      std::memcpy(value[r * Columns + c], &contribution, sizeof contribution);
    }
  }
  // The droplets add their windows in their order (SplatPixels for those it must do).
  const auto add = [&](std::size_t l)
  {
    float * window = image + g.offset[l];
    for (int r = 0; r < Rows; ++r)
      for (int c = 0; c < Columns; ++c)
        window[r * columns + c] += value[r * Columns + c][l];
  };
  if (g.allWindowed)
  {
    add(0);
    add(1);
    add(2);
    add(3);
    return;
  }
  for (std::size_t l = 0; l < g.droplets; ++l)
  {
    if (g.general[l])
      SplatPixels(d, p, k + l, g.mu[l * g.muStride], image, g.rowBegin, g.rowEnd);
    else
      add(l);
  }
}

VDRR_INLINE void
Splatter::SplatWindowed(const ViewData & d,
                        const ProjectedBlock & p,
                        std::size_t count,
                        const float * mus,
                        std::size_t muStride,
                        float * image,
                        unsigned rowBegin,
                        unsigned rowEnd) const
{
  // A footprint is usually one to three pixels on a side: a loop over so few pixels, droplet by
  // droplet, costs more in branches (its trip counts) than in arithmetic. Here four droplets are
  // done at once, one in each lane: each gets a window of N × N pixels, N the largest side of the
  // four footprint boxes [i0, i1] × [j0, j1] (at most 4), placed to contain its box and to lie in
  // the image and in the rows this task owns; the window's pixels outside the box, and all of a
  // window whose box is empty, add an exact 0. The droplets then add their windows to the image in
  // their order, so that each pixel sums the same terms in the same order as SplatPixels would
  // give it. Droplets that SplatPixels would skip or treat specially, or whose box is larger, go
  // to it instead. p holds valid numbers up to count rounded up to Lanes (SplatBlock pads it).
  constexpr int Window = 4;
  const double columns = d.columns;
  const double firstRow = rowBegin;
  const double endRow = rowEnd;
  const double nearLimit = m_Rho / SmallAngle;
  alignas(16) float scale[BlockSize];
  for (std::size_t k = 0; k < count; ++k)
    scale[k] = static_cast<float>(mus[k * muStride] * m_Weight * 2);
  for (std::size_t k = count; k % Lanes != 0; ++k)
    scale[k] = 0;
  GroupWindows g;
  g.muStride = muStride;
  g.rowBegin = rowBegin;
  g.rowEnd = rowEnd;
  for (std::size_t k = 0; k < count; k += Lanes)
  {
    const Double4 t = LoadLanes<Double4>(p.t + k);
    const Double4 wn = LoadLanes<Double4>(p.wn + k);
    const Double4 ci = LoadLanes<Double4>(p.ci + k);
    const Double4 cj = LoadLanes<Double4>(p.cj + k);
    const Double4 radius = LoadLanes<Double4>(p.radius + k);
    // The box of SplatPixels. Clamping first keeps the conversions defined (a NaN becomes the
    // bound) and changes no box.
    const Double4 ri = radius * d.inverseSu;
    const Double4 rj = radius * d.inverseSv;
    g.i0 = Max(Int4 {} + 0, CeilToInt(Clamp(ci - ri, -1.0, columns)));
    g.i1 = Min(Int4 {} + (d.columns - 1), FloorToInt(Clamp(ci + ri, -1.0, columns)));
    g.j0 = Max(Int4 {} + static_cast<std::int32_t>(rowBegin), CeilToInt(Clamp(cj - rj, firstRow - 1, endRow)));
    g.j1 = Min(Int4 {} + static_cast<std::int32_t>(rowEnd - 1), FloorToInt(Clamp(cj + rj, firstRow - 1, endRow)));
    // SplatPixels's early returns (t ≤ 1, a near droplet, far off the detector) as a mask.
    const auto valid =
      (t > 1) & ((wn > nearLimit) | (wn < -nearLimit)) & (ci < 1.0e9) & (ci > -1.0e9) & (cj < 1.0e9) & (cj > -1.0e9);
    const Int4 fits = __builtin_convertvector(valid, Int4) & (g.i1 - g.i0 < Window) & (g.j1 - g.j0 < Window);
    const Int4 windowed = fits & (g.i0 <= g.i1) & (g.j0 <= g.j1);
    g.general = ~fits;
    // Square windows (rectangular ones, with sixteen kinds of window, measured no faster) of the
    // largest side of the windowed boxes, at least one pixel, in the image and in [rowBegin, rowEnd).
    const Int4 sides = windowed ? Max(g.i1 - g.i0, g.j1 - g.j0) + 1 : Int4 {};
    const int side = std::max(std::max(sides[0], sides[1]), std::max(sides[2], sides[3]));
    const bool anyGeneral = g.general[0] | g.general[1] | g.general[2] | g.general[3];
    if (side == 0 && !anyGeneral)
    {
      continue; // all four boxes empty (the droplets of a block are near each other: often)
    }
    const int n = std::max(side, 1);
    g.windowI = Min(g.i0, Int4 {} + (d.columns - n));
    g.windowJ = Min(g.j0, Int4 {} + static_cast<std::int32_t>(rowEnd - n));
    g.offset = g.windowJ * d.columns + g.windowI;
    g.scale = LoadLanes<Float4>(scale + k);
    g.mu = mus + k * muStride;
    g.droplets = std::min(Lanes, count - k);
    g.allWindowed = g.droplets == Lanes && !anyGeneral;
    // (Only droplets for SplatPixels gives an empty 1 × 1 window to the others: it adds nothing.)
    switch (n)
    {
      case 1:
        SplatGroupWindows<1, 1>(d, g, p, k, image);
        break;
      case 2:
        SplatGroupWindows<2, 2>(d, g, p, k, image);
        break;
      case 3:
        SplatGroupWindows<3, 3>(d, g, p, k, image);
        break;
      default:
        SplatGroupWindows<4, 4>(d, g, p, k, image);
        break;
    }
  }
}
#endif

VDRR_INLINE void
Splatter::SplatPixels(const ViewData & d,
                      const ProjectedBlock & p,
                      std::size_t k,
                      double mu,
                      float * image,
                      unsigned rowBegin,
                      unsigned rowEnd) const
{
  const double t = p.t[k];
  const double ci = p.ci[k];
  const double cj = p.cj[k];
  double radius = p.radius[k];
  if (!(t > 1))
  {
    return; // behind the source, or beyond the detector (or wn = 0): no ray from source to pixel reaches it
  }
  // The droplet subtends a half-angle α = asin(ρ/|w|); a ray inside that cone meets the plane within
  // |H − S|·tan α / cos²(φ + α) = t·ρ / (cos α·cos²(φ + α)) of H, φ the ray's obliquity. The block
  // used the view's bound on 1/(cos α·cos²(φ + α)) over the whole detector, valid while α is below
  // asin(SmallAngle) (|w| ≥ |w·n|); closer droplets get the exact value here.
  if (!(m_Rho < SmallAngle * std::abs(p.wn[k])))
  {
    const double distance = std::sqrt(p.w2[k]);
    if (distance <= m_Rho)
    {
      return; // the source inside the droplet: a degenerate, unphysical configuration
    }
    const double sinAlpha = m_Rho / distance;
    const double cosAlpha = std::sqrt(1 - sinAlpha * sinAlpha);
    const double cosPhi = std::abs(p.wn[k]) / distance;
    const double sinPhi = std::sqrt(std::max(0.0, 1 - cosPhi * cosPhi));
    const double cosTilted = std::max(1e-3, cosPhi * cosAlpha - sinPhi * sinAlpha);
    radius = t * m_Rho / (cosAlpha * cosTilted * cosTilted);
  }
  if (!(std::abs(cj) < 1.0e9 && std::abs(ci) < 1.0e9))
  {
    return; // projects far off the detector (also keeps the integer conversions defined)
  }
  // Rows first: a task that owns a band of rows rejects most droplets here, cheaply.
  const int j0 = std::max(static_cast<int>(rowBegin), CeilToInt(cj - radius * d.inverseSv));
  const int j1 = std::min(static_cast<int>(rowEnd) - 1, FloorToInt(cj + radius * d.inverseSv));
  if (j0 > j1)
  {
    return;
  }
  const int i0 = std::max(0, CeilToInt(ci - radius * d.inverseSu));
  const int i1 = std::min(d.columns - 1, FloorToInt(ci + radius * d.inverseSu));
  if (i0 > i1)
  {
    return;
  }
  const float scale = static_cast<float>(mu * m_Weight * 2);
  for (int j = j0; j <= j1; ++j)
  {
    const FootprintRow<double> row = RowTerms(p.qb[k], p.qc[k], (j - cj) * d.sv);
    const std::size_t rowStart = static_cast<std::size_t>(j) * static_cast<std::size_t>(d.columns);
    float * pixels = image + rowStart;
    const float * inverseRow = d.inverseRayLength2.data() + rowStart;
    for (int i = i0; i <= i1; ++i)
    {
      pixels[i] +=
        scale * PathLength(SquaredDistance(p.qa[k], row, (i - ci) * d.su, static_cast<double>(inverseRow[i])), m_Rho2);
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
VDRR_TARGET_CLONES
#endif
void
Splatter::SplatBlock(std::size_t view,
                     const double * xs,
                     const double * ys,
                     const double * zs,
                     const float * mus,
                     std::size_t n,
                     float * image,
                     unsigned rowBegin,
                     unsigned rowEnd) const
{
  const ViewData & d = m_Views[view];
  const std::size_t stride = (n == 1) ? 0 : 1; // Splat passes the three coordinates of one vector
  ProjectedBlock p;
  for (std::size_t first = 0; first < n; first += BlockSize)
  {
    const std::size_t count = std::min(BlockSize, n - first);
    // Everything of every droplet of the block that does not depend on its pixels, in one loop
    // without branches that the compiler vectorises: the central projection H = S + t·w onto the
    // detector plane (t the magnification at x), the conservative projected radius, and the
    // quadratic form of b² (SplatPixels).
    for (std::size_t k = 0; k < count; ++k)
    {
      const std::size_t e = (first + k) * stride;
      const double x = xs[e] - d.source.x();
      const double y = ys[e] - d.source.y();
      const double z = zs[e] - d.source.z();
      p.wn[k] = x * d.normal.x() + y * d.normal.y() + z * d.normal.z();
      p.t[k] = d.planeDistance / p.wn[k];
      const double wu = x * d.u.x() + y * d.u.y() + z * d.u.z();
      const double wv = x * d.v.x() + y * d.v.y() + z * d.v.z();
      p.w2[k] = x * x + y * y + z * z;
      p.ci[k] = (wu * p.t[k] - d.originU) * d.inverseSu;
      p.cj[k] = (wv * p.t[k] - d.originV) * d.inverseSv;
      // Conservative projected radius: see SplatPixels for the case this bound does not cover.
      p.radius[k] = p.t[k] * m_Rho * d.footprintFactor;
      const double hu = p.t[k] * wu;
      const double hv = p.t[k] * wv;
      const double h2 = p.t[k] * p.t[k] * p.w2[k];
      const double inverseT = p.wn[k] * d.inversePlaneDistance; // 1/t without a second division
      const double inverseT2 = inverseT * inverseT;
      p.qa[k] = (h2 - hu * hu) * inverseT2;
      p.qb[k] = (h2 - hv * hv) * inverseT2;
      p.qc[k] = -hu * hv * inverseT2;
    }
    const float * mu = mus + first * stride;
#if VDRR_WINDOWED_SPLAT
    // SplatWindowed reads whole groups of Lanes droplets: the lanes past the block's end get t = 0
    // (behind the source, so skipped) and finite values.
    for (std::size_t k = count; k % Lanes != 0; ++k)
    {
      p.t[k] = p.ci[k] = p.cj[k] = p.radius[k] = p.w2[k] = p.wn[k] = p.qa[k] = p.qb[k] = p.qc[k] = 0;
    }
    if (rowEnd >= rowBegin + 4 && d.columns >= 4 && m_PixelsPerView < (std::size_t(1) << 31))
    {
      SplatWindowed(d, p, count, mu, stride, image, rowBegin, rowEnd);
      continue;
    }
#endif
    for (std::size_t k = 0; k < count; ++k)
      SplatPixels(d, p, k, mu[k * stride], image, rowBegin, rowEnd);
  }
}

} // namespace vdrr
