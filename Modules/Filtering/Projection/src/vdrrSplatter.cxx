#include "vdrrSplatter.h"

#include "vdrrSplatVectors.h"
#include "vdrrTargetClones.h"

namespace vdrr
{

namespace
{
using namespace splat;

/** Droplets SplatBlock projects at once, one in each lane. */
constexpr std::size_t Lanes = 8;

/** The pixels within `ri` columns and `rj` rows of the projection (ci, cj), in the image's columns
 * and in the rows [firstRow, endRow) of a task: [i0, i1] × [j0, j1], empty where i0 > i1 or
 * j0 > j1; the pixel (baseI, baseJ) below the projection, and the projection's offset from it
 * (fu, fv) = (ci − baseI, cj − baseJ). One droplet (Real = double) or eight (Real = Double8) at a
 * time: the same rule either way. Clamping first keeps the conversions defined (a NaN becomes the
 * bound) and changes no box; the clamp of the base changes none of a droplet whose box is not empty
 * and which is on the detector (|ci|, |cj| < 10⁹). */
template<class Real, class Int>
struct FootprintBox
{
  Int i0, i1, j0, j1, baseI, baseJ;
  Real fu, fv;
};

template<class Real, class Int = decltype(FloorToInt(Real {}))>
VDRR_INLINE FootprintBox<Real, Int>
BoxOf(const Real & ci, const Real & cj, const Real & ri, const Real & rj, int columns, int firstRow, int endRow)
{
  const Real left = Real {} - 1.0;
  const Real right = Real {} + columns;
  const Real top = Real {} + (firstRow - 1.0);
  const Real bottom = Real {} + static_cast<double>(endRow);
  FootprintBox<Real, Int> b;
  b.i0 = Max(Int {} + 0, CeilToInt(Clamp(ci - ri, left, right)));
  b.i1 = Min(Int {} + (columns - 1), FloorToInt(Clamp(ci + ri, left, right)));
  b.j0 = Max(Int {} + firstRow, CeilToInt(Clamp(cj - rj, top, bottom)));
  b.j1 = Min(Int {} + (endRow - 1), FloorToInt(Clamp(cj + rj, top, bottom)));
  const Real far = Real {} + 1.0e9; // (left − ri may be −∞, and ci a NaN)
  const Real baseU = Clamp(Clamp(ci, left - ri, right + ri), -far, far);
  const Real baseV = Clamp(Clamp(cj, top - rj, bottom + rj), -far, far);
  b.baseI = FloorToInt(baseU);
  b.baseJ = FloorToInt(baseV);
  b.fu = ci - Floor(baseU);
  b.fv = cj - Floor(baseV);
  return b;
}

/** The central projection of a droplet onto a view's detector plane, one droplet (Real = double)
 * or eight (Real = Double8), by the same operations: w = x − S, w·n, the magnification t at x, w·u,
 * w·v, |w|², h = t·w on the detector's axes (hu, hv), and the pixel coordinates (ci, cj) of H. */
template<class Real>
struct Projection
{
  Real wn, t, w2, hu, hv, ci, cj;

  template<class View>
  VDRR_INLINE Projection(const View & d, const Real & px, const Real & py, const Real & pz)
  {
    const Real x = px - d.source.x();
    const Real y = py - d.source.y();
    const Real z = pz - d.source.z();
    wn = x * d.normal.x() + y * d.normal.y() + z * d.normal.z();
    t = d.planeDistance / wn;
    const Real wu = x * d.u.x() + y * d.u.y() + z * d.u.z();
    const Real wv = x * d.v.x() + y * d.v.y() + z * d.v.z();
    w2 = x * x + y * y + z * z;
    hu = t * wu;
    hv = t * wv;
    ci = (hu - d.originU) * d.inverseSu;
    cj = (hv - d.originV) * d.inverseSv;
  }
};

/** How SplatBlock treats a droplet of a view. */
enum Kind : std::int32_t
{
  Skip = 0,    ///< no pixel of the task's rows: behind the source, off the detector, empty box
  ByPixel = 1, ///< a box too large for a window (or a band too thin): pixel by pixel
  Window2 = 2, ///< a box of at most 2 × 2 pixels: one vector of 4 pixels
  Window4 = 3, ///< a box of at most 4 × 4 pixels: one vector of 16 pixels
  Near = 5     ///< near the source: pixel by pixel, with the exact footprint bound
};
/** The largest window (and the rows and columns a task needs for windows). */
constexpr int Window = 4;

// Documentation/Method.md §7, b from the detector plane. With h = H − S (H the central projection
// of x, t the magnification at x) and Δ = P − H = du·u + dv·v for a pixel P,
// (P − S) × (x − S) = Δ × h / t, so
//
//   b² = (|Δ|²|h|² − (Δ·h)²) / (t²·|P − S|²),   |P − S|² = |h|² + 2Δ·h + |Δ|².
//
// The numerator is the quadratic form qa·du² + 2qc·du·dv + qb·dv² (qa, qb, qc with the 1/t²), the
// denominator is linear and quadratic in (du, dv): everything is in terms of the small offset Δ,
// so nothing cancels, and single precision (what the image stores) is enough. du and dv are taken
// from the pixel (baseI, baseJ) below the projection: du = (i − baseI − fu)·su, with the integer
// i − baseI exact in a float. The pixel-by-pixel way (one pixel: Real = Term = float) and the
// windowed ways (a window of one droplet: Real a vector, Term = float; a run of droplets' windows:
// Term a vector too) compute each pixel with the same numbers in the same order, so they agree to
// the last bit; every operation is a correctly rounded IEEE one, so every instruction set too.
template<class Real, class Term>
VDRR_INLINE Real
SquaredDistance(const Real & du,
                const Real & dv,
                const Term & qa,
                const Term & qb,
                const Term & qc2,
                const Term & hu2,
                const Term & hv2,
                const Term & h2)
{
  const Real numerator = (qa * du + qc2 * dv) * du + qb * dv * dv;
  const Real denominator = ((hu2 * du + hv2 * dv) + h2) + (du * du + dv * dv);
  return numerator / denominator;
}

/** μ·w·s(b) = scale·√(ρ² − b²) for b < ρ, else an exact 0 (scale = 2μw); one pixel, or a window
 * of them lane by lane (std::max(x, 0) is x < 0 ? 0 : x). */
VDRR_INLINE float
PixelValue(float b2, float rho2, float scale)
{
  return scale * std::sqrt(std::max(rho2 - b2, 0.0f));
}

template<class Vector, class Scale>
VDRR_INLINE Vector
PixelValues(const Vector & b2, float rho2, const Scale & scale)
{
  Vector inside = rho2 - b2;
  inside = inside < 0 ? Vector {} : inside;
  Vector root;
  for (std::size_t l = 0; l < sizeof(Vector) / sizeof(float); ++l)
    root[l] = std::sqrt(inside[l]);
  return scale * root;
}

/** A window of N × N pixels as one vector, row-major (lane N·r + c is pixel (c, r) of the
 * window): its vector types, and the column and row of each lane. */
template<int N>
struct WindowOf;

template<>
struct WindowOf<2>
{
  using Floats = Float4;
  using Ints = Int4;
  static constexpr Ints column = { 0, 1, 0, 1 };
  static constexpr Ints row = { 0, 0, 1, 1 };
};

template<>
struct WindowOf<4>
{
  using Floats = Float16;
  using Ints = Int16;
  static constexpr Ints column = { 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3 };
  static constexpr Ints row = { 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3 };
};

/** The lanes of a window inside the box [first, last] × [top, bottom] (window coordinates). */
template<int N>
VDRR_INLINE typename WindowOf<N>::Ints
BoxMask(int first, int last, int top, int bottom)
{
  return InsideMask(WindowOf<N>::column, WindowOf<N>::row, first, last, top, bottom);
}

/** Add row r of the window `values` to the N pixels at `pixels`, one vector. */
VDRR_INLINE void
AddRow(float * pixels, Float4 values, int r)
{
  using Float2 = float __attribute__((vector_size(2 * sizeof(float))));
  const Float2 row =
    r == 0 ? __builtin_shufflevector(values, values, 0, 1) : __builtin_shufflevector(values, values, 2, 3);
  StoreLanes(pixels, LoadLanes<Float2>(pixels) + row);
}

VDRR_INLINE void
AddRow(float * pixels, const Float16 & values, int r)
{
  const Float4 row = r == 0   ? __builtin_shufflevector(values, values, 0, 1, 2, 3)
                     : r == 1 ? __builtin_shufflevector(values, values, 4, 5, 6, 7)
                     : r == 2 ? __builtin_shufflevector(values, values, 8, 9, 10, 11)
                              : __builtin_shufflevector(values, values, 12, 13, 14, 15);
  StoreLanes(pixels, LoadLanes<Float4>(pixels) + row);
}

/** One droplet as its pixels need it (the numbers of SplatPixels's loop). */
struct PixelTerms
{
  int i0, i1, j0, j1, baseI, baseJ;
  float fu, fv, su, sv, qa, qb, qc2, hu2, hv2, h2, rho2, scale;
};

/** PixelTerms of droplet k of a projected block (Splatter::ProjectedBlock, of view d). */
template<class View, class Block>
VDRR_INLINE PixelTerms
TermsOf(const View & d, const Block & p, std::size_t k, double rho2)
{
  PixelTerms w;
  w.i0 = p.i0[k];
  w.i1 = p.i1[k];
  w.j0 = p.j0[k];
  w.j1 = p.j1[k];
  w.baseI = p.baseI[k];
  w.baseJ = p.baseJ[k];
  w.fu = p.fu[k];
  w.fv = p.fv[k];
  w.su = static_cast<float>(d.su);
  w.sv = static_cast<float>(d.sv);
  w.qa = p.qa[k];
  w.qb = p.qb[k];
  w.qc2 = p.qc2[k];
  w.hu2 = p.hu2[k];
  w.hv2 = p.hv2[k];
  w.h2 = p.h2[k];
  w.rho2 = static_cast<float>(rho2);
  w.scale = p.scale[k];
  return w;
}

/** One droplet's window of N × N pixels whose first pixel is (windowI, windowJ): the pixels of
 * its box as SplatPixels computes them, exact zeros elsewhere, added to the image row by row. */
template<int N>
VDRR_INLINE void
SplatWindow(float * image, std::ptrdiff_t columns, int windowI, int windowJ, const PixelTerms & w)
{
  using Floats = typename WindowOf<N>::Floats;
  using Ints = typename WindowOf<N>::Ints;
  const Floats du = (__builtin_convertvector(WindowOf<N>::column + (windowI - w.baseI), Floats) - w.fu) * w.su;
  const Floats dv = (__builtin_convertvector(WindowOf<N>::row + (windowJ - w.baseJ), Floats) - w.fv) * w.sv;
  const Floats value = PixelValues(SquaredDistance(du, dv, w.qa, w.qb, w.qc2, w.hu2, w.hv2, w.h2), w.rho2, w.scale);
  const Ints inBox = BoxMask<N>(w.i0 - windowI, w.i1 - windowI, w.j0 - windowJ, w.j1 - windowJ);
  const Floats masked = reinterpret_cast<Floats>(reinterpret_cast<Ints>(value) & inBox);
  float * window = image + static_cast<std::ptrdiff_t>(windowJ) * columns + windowI;
  for (int r = 0; r < N; ++r)
    AddRow(window + r * columns, masked, r);
}
/** What N consecutive droplets of a block are to SplatBlock: a run to take together (SplatGroup:
 * 2 × 2 windows and droplets to skip, at least one window), a run to skip, or neither. */
enum class Run
{
  Neither,
  Skip,
  Windows2
};

template<std::size_t N>
VDRR_INLINE Run
RunOf(const std::int32_t * kinds)
{
  static_assert(Skip == 0 && ByPixel == 1 && Window2 == 2 && Window4 == 3 && Near == 5, "the kinds' bits");
  std::int32_t any = 0;
  for (std::size_t m = 0; m < N; ++m)
    any |= kinds[m];
  return (any & 1) ? Run::Neither : any == 0 ? Run::Skip : Run::Windows2;
}

/** Where SplatDroplets reads its droplets, eight at a time (Load) or one (Position): arrays of
 * coordinates (SplatBlock; stride 0 for the one droplet of Splat), or lattice droplets
 * (LatticeArray). Load gives droplets first … first + 7, those from `count` on absent (their
 * lanes repeat the array's first droplet). */
struct CoordinateArrays
{
  const double *xs, *ys, *zs;
  const float * mus;
  std::size_t stride;

  VDRR_INLINE void
  Load(std::size_t first, std::size_t count, Double8 & x, Double8 & y, Double8 & z, Float8 & mu, Int8 & present) const
  {
    if (stride == 1 && count >= Lanes)
    {
      x = LoadLanes<Double8>(xs + first);
      y = LoadLanes<Double8>(ys + first);
      z = LoadLanes<Double8>(zs + first);
      mu = LoadLanes<Float8>(mus + first);
      present = Int8 {} - 1;
      return;
    }
    for (std::size_t l = 0; l < Lanes; ++l)
    {
      const bool in = l < count;
      const std::size_t e = in ? (first + l) * stride : 0;
      x[l] = xs[e];
      y[l] = ys[e];
      z[l] = zs[e];
      mu[l] = mus[e];
      present[l] = in ? -1 : 0;
    }
  }

  VDRR_INLINE void Position(std::size_t e, double * position) const
  {
    position[0] = xs[e * stride];
    position[1] = ys[e * stride];
    position[2] = zs[e * stride];
  }
};

/** Lattice droplets (SplatLattice), at i·δ, j·δ, k·δ: the same doubles as the projector's. */
struct LatticeArray
{
  const Splatter::LatticeDroplet * droplets;
  double delta;
  static_assert(sizeof(Splatter::LatticeDroplet) == 4 * sizeof(std::int32_t), "four lanes a droplet");

  VDRR_INLINE void
  Load(std::size_t first, std::size_t count, Double8 & x, Double8 & y, Double8 & z, Float8 & mu, Int8 & present) const
  {
    static_assert(Lanes == 8, "two vectors of sixteen lanes");
    Int8 i, j, k, m;
    if (count >= Lanes)
    {
      // Eight droplets are two vectors of sixteen lanes, (i, j, k, μ) four times each.
      const Int16 a = LoadLanes<Int16>(droplets + first);
      const Int16 b = LoadLanes<Int16>(droplets + first + 4);
      i = __builtin_shufflevector(a, b, 0, 4, 8, 12, 16, 20, 24, 28);
      j = __builtin_shufflevector(a, b, 1, 5, 9, 13, 17, 21, 25, 29);
      k = __builtin_shufflevector(a, b, 2, 6, 10, 14, 18, 22, 26, 30);
      m = __builtin_shufflevector(a, b, 3, 7, 11, 15, 19, 23, 27, 31);
      present = Int8 {} - 1;
    }
    else
    {
      for (std::size_t l = 0; l < Lanes; ++l)
      {
        const bool in = l < count;
        const Splatter::LatticeDroplet & d = droplets[in ? first + l : 0];
        i[l] = d.i;
        j[l] = d.j;
        k[l] = d.k;
        std::int32_t bits; // (μ's bits: the lanes are read as integers, as the full loads are)
        std::memcpy(&bits, &d.mu, sizeof bits);
        m[l] = bits;
        present[l] = in ? -1 : 0;
      }
    }
    x = __builtin_convertvector(i, Double8) * delta;
    y = __builtin_convertvector(j, Double8) * delta;
    z = __builtin_convertvector(k, Double8) * delta;
    mu = reinterpret_cast<Float8>(m);
  }

  VDRR_INLINE void Position(std::size_t e, double * position) const
  {
    position[0] = droplets[e].i * delta;
    position[1] = droplets[e].j * delta;
    position[2] = droplets[e].k * delta;
  }
};
} // namespace

Splatter::Splatter(const ProjectionGeometry & geometry, double rho, double weight)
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
    m_PixelsPerView = static_cast<std::size_t>(d.columns) * static_cast<std::size_t>(d.rows);
    m_Views.push_back(d);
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

VDRR_INLINE void
Splatter::SplatPixels(const ViewData & d,
                      const ProjectedBlock & p,
                      std::size_t k,
                      const double * position,
                      bool near,
                      float * image,
                      unsigned rowBegin,
                      unsigned rowEnd) const
{
  PixelTerms w = TermsOf(d, p, k, m_Rho2);
  // The droplet subtends a half-angle α = asin(ρ/|w|); a ray inside that cone meets the plane within
  // |H − S|·tan α / cos²(φ + α) = t·ρ / (cos α·cos²(φ + α)) of H, φ the ray's obliquity. The block
  // used the view's bound on 1/(cos α·cos²(φ + α)) over the whole detector, valid while α is below
  // asin(SmallAngle) (|w| ≥ |w·n|); closer droplets get the exact value here, from the projection
  // computed again as SplatBlock computes it.
  if (near)
  {
    const Projection<double> h(d, position[0], position[1], position[2]);
    const double distance = std::sqrt(h.w2);
    if (distance <= m_Rho)
    {
      return; // the source inside the droplet: a degenerate, unphysical configuration
    }
    const double sinAlpha = m_Rho / distance;
    const double cosAlpha = std::sqrt(1 - sinAlpha * sinAlpha);
    const double cosPhi = std::abs(h.wn) / distance;
    const double sinPhi = std::sqrt(std::max(0.0, 1 - cosPhi * cosPhi));
    const double cosTilted = std::max(1e-3, cosPhi * cosAlpha - sinPhi * sinAlpha);
    const double radius = h.t * m_Rho / (cosAlpha * cosTilted * cosTilted);
    const FootprintBox<double, int> box = BoxOf(h.ci,
                                                h.cj,
                                                radius * d.inverseSu,
                                                radius * d.inverseSv,
                                                d.columns,
                                                static_cast<int>(rowBegin),
                                                static_cast<int>(rowEnd));
    w.i0 = box.i0;
    w.i1 = box.i1;
    w.j0 = box.j0;
    w.j1 = box.j1;
    w.baseI = box.baseI;
    w.baseJ = box.baseJ;
    w.fu = static_cast<float>(box.fu);
    w.fv = static_cast<float>(box.fv);
  }
  for (int j = w.j0; j <= w.j1; ++j)
  {
    const float dv = (static_cast<float>(j - w.baseJ) - w.fv) * w.sv;
    float * pixels = image + static_cast<std::size_t>(j) * static_cast<std::size_t>(d.columns);
    for (int i = w.i0; i <= w.i1; ++i)
    {
      const float du = (static_cast<float>(i - w.baseI) - w.fu) * w.su;
      pixels[i] += PixelValue(SquaredDistance(du, dv, w.qa, w.qb, w.qc2, w.hu2, w.hv2, w.h2), w.rho2, w.scale);
    }
  }
}

template<std::size_t Group>
VDRR_INLINE void
Splatter::SplatGroup(const ViewData & d, const ProjectedBlock & p, std::size_t k, float * image, int endRow) const
{
  // Group consecutive droplets of 2 × 2 windows (or to skip), one droplet in each lane of a vector,
  // one pixel of the windows at a time: the windows are placed as SplatWindow<2> places them, each
  // pixel is computed as there, and the droplets add their windows in their order.
  using Floats = typename VectorsOf<Group>::Floats;
  using Ints = typename VectorsOf<Group>::Ints;
  const Ints i0 = LoadLanes<Ints>(p.i0 + k), i1 = LoadLanes<Ints>(p.i1 + k);
  const Ints j0 = LoadLanes<Ints>(p.j0 + k), j1 = LoadLanes<Ints>(p.j1 + k);
  // −1 in the lanes of droplets with a window, 0 in those of droplets to skip, which add an exact
  // 0 (their boxes, clamped to the image and the task's rows, place their windows there too).
  const Ints windowed = ((LoadLanes<Ints>(p.kind + k) ^ int(Window2)) - 1) >> 31;
  const Ints windowI = WindowStart(i0, d.columns, 2), windowJ = WindowStart(j0, endRow, 2);
  const float su = static_cast<float>(d.su);
  const float sv = static_cast<float>(d.sv);
  const Ints fromBaseI = windowI - LoadLanes<Ints>(p.baseI + k);
  const Ints fromBaseJ = windowJ - LoadLanes<Ints>(p.baseJ + k);
  const Floats fu = LoadLanes<Floats>(p.fu + k), fv = LoadLanes<Floats>(p.fv + k);
  const Floats qa = LoadLanes<Floats>(p.qa + k), qb = LoadLanes<Floats>(p.qb + k);
  const Floats qc2 = LoadLanes<Floats>(p.qc2 + k), hu2 = LoadLanes<Floats>(p.hu2 + k);
  const Floats hv2 = LoadLanes<Floats>(p.hv2 + k), h2 = LoadLanes<Floats>(p.h2 + k);
  const Floats scale = LoadLanes<Floats>(p.scale + k);
  const float rho2 = static_cast<float>(m_Rho2);
  // The windows' columns and rows inside the boxes (BoxMask, one dimension at a time).
  const Ints first = i0 - windowI, last = i1 - windowI, top = j0 - windowJ, bottom = j1 - windowJ;
  const Ints inColumn[2] = { InsideRange(Ints {}, first, last), InsideRange(Ints {} + 1, first, last) };
  const Ints inRow[2] = { InsideRange(Ints {}, top, bottom) & windowed,
                          InsideRange(Ints {} + 1, top, bottom) & windowed };
  Floats value[2][2];
  for (int r = 0; r < 2; ++r)
  {
    const Floats dv = (__builtin_convertvector(fromBaseJ + r, Floats) - fv) * sv;
    for (int c = 0; c < 2; ++c)
    {
      const Floats du = (__builtin_convertvector(fromBaseI + c, Floats) - fu) * su;
      const Floats v = PixelValues(SquaredDistance(du, dv, qa, qb, qc2, hu2, hv2, h2), rho2, scale);
      value[r][c] = reinterpret_cast<Floats>(reinterpret_cast<Ints>(v) & inColumn[c] & inRow[r]);
    }
  }
  const std::ptrdiff_t columns = d.columns;
  for (std::size_t m = 0; m < Group; ++m)
  {
    float * window = image + static_cast<std::ptrdiff_t>(windowJ[m]) * columns + windowI[m];
    window[0] += value[0][0][m];
    window[1] += value[0][1][m];
    window[columns] += value[1][0][m];
    window[columns + 1] += value[1][1][m];
  }
}

template<class Droplets>
VDRR_INLINE void
Splatter::SplatDroplets(std::size_t view,
                        const Droplets & droplets,
                        std::size_t n,
                        float * image,
                        unsigned rowBegin,
                        unsigned rowEnd) const
{
  const ViewData & d = m_Views[view];
  // A footprint is usually one to three pixels on a side: a loop over so few pixels costs more in
  // branches (its trip counts) than in arithmetic. So a droplet whose box fits takes a window of
  // 2 × 2 or 4 × 4 pixels, placed to contain its box, inside the image and inside the rows this task
  // owns (which needs 4 of them, and 4 columns); the window's pixels outside the box add an exact 0.
  // A window of 4 × 4 is one vector (SplatWindow); runs of 2 × 2 windows go eight or four droplets
  // at a time, one in each lane (SplatGroup). Droplets add their pixels to the image in their
  // order, so that each pixel sums the same terms in the same order whichever way its droplets take.
  const bool windows = rowEnd >= rowBegin + Window && d.columns >= Window;
  const int firstRow = static_cast<int>(rowBegin);
  const int endRow = static_cast<int>(rowEnd);
  const Int8 windowed = Int8 {} - static_cast<int>(windows);
  const std::ptrdiff_t columns = d.columns;
  const float rho = static_cast<float>(m_Rho);
  ProjectedBlock p;
  for (std::size_t first = 0; first < n; first += BlockSize)
  {
    const std::size_t count = std::min(BlockSize, n - first);
    // Everything of every droplet of the block that does not depend on its pixels, eight droplets
    // at a time, without branches: the central projection H = S + t·w onto the detector plane (t
    // the magnification at x), the conservative projected radius and the box it gives, the terms
    // of b² (SquaredDistance), and how the droplet is splatted.
    for (std::size_t g = 0; g < count; g += Lanes)
    {
      Double8 x, y, z;
      Float8 mu;
      Int8 present;
      droplets.Load(first + g, count - g, x, y, z, mu, present);
      const Projection<Double8> h(d, x, y, z);
      const Double8 &wn = h.wn, &t = h.t, &hu = h.hu, &hv = h.hv, &ci = h.ci, &cj = h.cj;
      const Double8 h2 = t * t * h.w2;
      const Double8 inverseT = wn * d.inversePlaneDistance; // 1/t without a second division
      const Double8 inverseT2 = inverseT * inverseT;
      // Conservative projected radius: see SplatPixels for the case this bound does not cover.
      const Double8 radius = t * m_Rho * d.footprintFactor;
      const FootprintBox<Double8, Int8> box =
        BoxOf(ci, cj, radius * d.inverseSu, radius * d.inverseSv, d.columns, firstRow, endRow);
      // Skip a droplet behind the source or beyond the detector (t ≤ 1, or wn = 0: no ray from
      // the source to a pixel reaches it), far off the detector, or with no pixel in the task's
      // rows; near the source it goes pixel by pixel, with the exact bound (as SplatPixels decides).
      // (Compared as floats, whose masks are integers of the same width: GCC makes one scalar
      // comparison per lane of a comparison of doubles used as integers.)
      const Int8 seen = (__builtin_convertvector(t, Float8) > 1) & (__builtin_convertvector(Abs(ci), Float8) < 1.0e9f) &
                        (__builtin_convertvector(Abs(cj), Float8) < 1.0e9f);
      const Int8 near = ~(rho < __builtin_convertvector(SmallAngle * Abs(wn), Float8));
      const Int8 filled = (box.i0 <= box.i1) & (box.j0 <= box.j1);
      const Int8 width = box.i1 - box.i0;
      const Int8 height = box.j1 - box.j0;
      const Int8 fits4 = windowed & (width < 4) & (height < 4) & ~near;
      const Int8 fits2 = fits4 & (width < 2) & (height < 2);
      // ByPixel + 2 where the box fits in 4 × 4, − 1 where it fits in 2 × 2.
      const Int8 kind = ((present & seen & (near | filled)) & ((fits4 & (Window4 - ByPixel)) + fits2 + int(ByPixel))) |
                        (present & seen & near & (Near - ByPixel));
      StoreLanes(p.i0 + g, box.i0);
      StoreLanes(p.i1 + g, box.i1);
      StoreLanes(p.j0 + g, box.j0);
      StoreLanes(p.j1 + g, box.j1);
      StoreLanes(p.baseI + g, box.baseI);
      StoreLanes(p.baseJ + g, box.baseJ);
      StoreLanes(p.fu + g, __builtin_convertvector(box.fu, Float8));
      StoreLanes(p.fv + g, __builtin_convertvector(box.fv, Float8));
      StoreLanes(p.qa + g, __builtin_convertvector((h2 - hu * hu) * inverseT2, Float8));
      StoreLanes(p.qb + g, __builtin_convertvector((h2 - hv * hv) * inverseT2, Float8));
      StoreLanes(p.qc2 + g, __builtin_convertvector(-2 * hu * hv * inverseT2, Float8));
      StoreLanes(p.hu2 + g, __builtin_convertvector(2 * hu, Float8));
      StoreLanes(p.hv2 + g, __builtin_convertvector(2 * hv, Float8));
      StoreLanes(p.h2 + g, __builtin_convertvector(h2, Float8));
      StoreLanes(p.scale + g, __builtin_convertvector(__builtin_convertvector(mu, Double8) * m_Weight * 2, Float8));
      StoreLanes(p.kind + g, kind);
    }
    for (std::size_t k = 0; k < count; ++k)
    {
      // Runs of droplets of 2 × 2 windows, eight or four at a time (SplatGroup).
      if (k + 8 <= count)
      {
        const Run run = RunOf<8>(p.kind + k);
        if (run != Run::Neither)
        {
          if (run == Run::Windows2)
            SplatGroup<8>(d, p, k, image, endRow);
          k += 7;
          continue;
        }
      }
      if (k + 4 <= count && RunOf<4>(p.kind + k) == Run::Windows2)
      {
        SplatGroup<4>(d, p, k, image, endRow);
        k += 3;
        continue;
      }
      const std::int32_t kind = p.kind[k];
      if (kind == Skip)
      {
        continue;
      }
      if (kind == ByPixel || kind == Near)
      {
        double position[3];
        droplets.Position(first + k, position);
        SplatPixels(d, p, k, position, kind == Near, image, rowBegin, rowEnd);
        continue;
      }
      const PixelTerms w = TermsOf(d, p, k, m_Rho2);
      if (kind == Window2)
      {
        SplatWindow<2>(image, columns, WindowStart(w.i0, d.columns, 2), WindowStart(w.j0, endRow, 2), w);
      }
      else
      {
        SplatWindow<4>(image, columns, WindowStart(w.i0, d.columns, 4), WindowStart(w.j0, endRow, 4), w);
      }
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
  SplatDroplets(view, CoordinateArrays { xs, ys, zs, mus, n == 1 ? 0u : 1u }, n, image, rowBegin, rowEnd);
}

#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
VDRR_TARGET_CLONES
#endif
void
Splatter::SplatLattice(std::size_t view,
                       const LatticeDroplet * droplets,
                       std::size_t n,
                       double delta,
                       float * image,
                       unsigned rowBegin,
                       unsigned rowEnd) const
{
  SplatDroplets(view, LatticeArray { droplets, delta }, n, image, rowBegin, rowEnd);
}

} // namespace vdrr
