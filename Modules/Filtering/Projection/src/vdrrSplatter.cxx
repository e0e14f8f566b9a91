#include "vdrrSplatter.h"

#include <algorithm>
#include <stdexcept>

#include "vdrrTargetClones.h"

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
} // namespace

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
  double t[BlockSize], ci[BlockSize], cj[BlockSize], radius[BlockSize], w2[BlockSize], wn[BlockSize], qa[BlockSize],
    qb[BlockSize], qc[BlockSize];
  for (std::size_t first = 0; first < n; first += BlockSize)
  {
    const std::size_t count = std::min(BlockSize, n - first);
    // Everything of every droplet of the block that does not depend on its pixels, in one loop
    // without branches that the compiler vectorises: the central projection H = S + t·w onto the
    // detector plane (t the magnification at x), the conservative projected radius, and the
    // quadratic form of b² (SplatPixels). Per droplet and view this was most of the cost: the
    // footprints themselves are a few pixels.
    for (std::size_t k = 0; k < count; ++k)
    {
      const std::size_t e = (first + k) * stride;
      const double x = xs[e] - d.source.x();
      const double y = ys[e] - d.source.y();
      const double z = zs[e] - d.source.z();
      wn[k] = x * d.normal.x() + y * d.normal.y() + z * d.normal.z();
      t[k] = d.planeDistance / wn[k];
      const double wu = x * d.u.x() + y * d.u.y() + z * d.u.z();
      const double wv = x * d.v.x() + y * d.v.y() + z * d.v.z();
      w2[k] = x * x + y * y + z * z;
      ci[k] = (wu * t[k] - d.originU) * d.inverseSu;
      cj[k] = (wv * t[k] - d.originV) * d.inverseSv;
      // Conservative projected radius: see SplatPixels for the case this bound does not cover.
      radius[k] = t[k] * m_Rho * d.footprintFactor;
      const double hu = t[k] * wu;
      const double hv = t[k] * wv;
      const double h2 = t[k] * t[k] * w2[k];
      const double inverseT = wn[k] * d.inversePlaneDistance; // 1/t without a second division
      const double inverseT2 = inverseT * inverseT;
      qa[k] = (h2 - hu * hu) * inverseT2;
      qb[k] = (h2 - hv * hv) * inverseT2;
      qc[k] = -hu * hv * inverseT2;
    }
    for (std::size_t k = 0; k < count; ++k)
    {
      SplatPixels(d,
                  t[k],
                  ci[k],
                  cj[k],
                  radius[k],
                  w2[k],
                  wn[k],
                  qa[k],
                  qb[k],
                  qc[k],
                  mus[(first + k) * stride],
                  image,
                  rowBegin,
                  rowEnd);
    }
  }
}

inline void
Splatter::SplatPixels(const ViewData & d,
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
                      unsigned rowEnd) const
{
  if (!(t > 1))
  {
    return; // behind the source, or beyond the detector (or wn = 0): no ray from source to pixel reaches it
  }
  // The droplet subtends a half-angle α = asin(ρ/|w|); a ray inside that cone meets the plane within
  // |H − S|·tan α / cos²(φ + α) = t·ρ / (cos α·cos²(φ + α)) of H, φ the ray's obliquity. The block
  // used the view's bound on 1/(cos α·cos²(φ + α)) over the whole detector, valid while α is below
  // asin(SmallAngle) (|w| ≥ |w·n|); closer droplets get the exact value here.
  if (!(m_Rho < SmallAngle * std::abs(wn)))
  {
    const double distance = std::sqrt(w2);
    if (distance <= m_Rho)
    {
      return; // the source inside the droplet: a degenerate, unphysical configuration
    }
    const double sinAlpha = m_Rho / distance;
    const double cosAlpha = std::sqrt(1 - sinAlpha * sinAlpha);
    const double cosPhi = std::abs(wn) / distance;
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
  const float scaleF = static_cast<float>(mu * m_Weight * 2);
  // b from the detector plane: with h = H − S (H the projection of x) and Δ = P − H for a pixel P,
  // (P − S) × (x − S) = Δ × h / t, so b² = (|Δ|²|h|² − (Δ·h)²) / (t²·|P − S|²). With Δ = du·u + dv·v
  // the numerator is the quadratic form a·du² + 2c·du·dv + b·dv² (nothing cancels: everything is in
  // terms of the small offset Δ), and 1/|P − S|² comes from a per-view table, so a pixel costs a
  // handful of multiplications and no division. a, b and c come from the block (SplatBlock).
  const float * inverseRay2 = d.inverseRayLength2.data();
  const double du0 = (i0 - ci) * d.su;
  for (int j = j0; j <= j1; ++j)
  {
    const double dv = (j - cj) * d.sv;
    const double rowConstant = b * dv * dv;
    const double rowLinear = 2 * c * dv;
    const std::size_t rowStart = static_cast<std::size_t>(j) * static_cast<std::size_t>(d.columns);
    float * row = image + rowStart;
    const float * inverseRow = inverseRay2 + rowStart;
    double du = du0;
    for (int i = i0; i <= i1; ++i, du += d.su)
    {
      const double b2 = ((a * du + rowLinear) * du + rowConstant) * inverseRow[i];
      // Documentation/Method.md §7: s(b) = 2√(ρ² − b²) for b < ρ, else 0. Branch-free (adding an exact 0 outside
      // the droplet changes nothing): whether a pixel of the footprint box falls inside the droplet
      // is too irregular for a branch predictor. Single precision is what the image stores anyway.
      const float inside = static_cast<float>(std::max(m_Rho2 - b2, 0.0));
      row[i] += scaleF * std::sqrt(inside);
    }
  }
}

} // namespace vdrr
