#include "vdrrSplatter.h"

#include <algorithm>
#include <stdexcept>

namespace vdrr
{

Splatter::Splatter(const ProjectionGeometry & geometry, double rho, double weight)
  : m_Rho(rho)
  , m_Rho2(rho * rho)
  , m_Weight(weight)
{
  if (!geometry.HasCommonDetector())
  {
    throw std::invalid_argument("all views of one projection stack must share one detector size and spacing");
  }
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
    d.planeDistance = (d.origin - d.source).dot(d.normal);
    d.columns = static_cast<int>(view.Detector().size[0]);
    d.rows = static_cast<int>(view.Detector().size[1]);
    m_Views.push_back(d);
    m_PixelsPerView = static_cast<std::size_t>(d.columns) * static_cast<std::size_t>(d.rows);
  }
}

void
Splatter::Splat(std::size_t view, const Eigen::Vector3d & x, double mu, float * image, unsigned rowBegin, unsigned rowEnd) const
{
  const ViewData & d = m_Views[view];
  const Eigen::Vector3d w = x - d.source;
  const double wn = w.dot(d.normal);
  if (wn == 0)
  {
    return;
  }
  // Central projection onto the detector plane: H = S + t·w; t is the magnification at x.
  const double t = d.planeDistance / wn;
  if (!(t > 1))
  {
    return; // behind the source, or beyond the detector: no ray from source to pixel reaches it
  }
  const double distance = w.norm();
  if (distance <= m_Rho)
  {
    return; // the source inside the droplet: a degenerate, unphysical configuration
  }
  const Eigen::Vector3d rel = w * t - (d.origin - d.source);
  const double ci = rel.dot(d.u) / d.su;
  const double cj = rel.dot(d.v) / d.sv;
  // Conservative projected radius: the droplet subtends a half-angle α = asin(ρ/|w|); a ray inside
  // that cone meets the plane within |H − S|·tan α / cos²(φ + α) of H, φ the ray's obliquity.
  const double sinAlpha = m_Rho / distance;
  const double cosAlpha = std::sqrt(1 - sinAlpha * sinAlpha);
  const double cosPhi = std::abs(wn) / distance;
  const double sinPhi = std::sqrt(std::max(0.0, 1 - cosPhi * cosPhi));
  const double cosTilted = std::max(1e-3, cosPhi * cosAlpha - sinPhi * sinAlpha);
  const double radius = t * distance * (sinAlpha / cosAlpha) / (cosTilted * cosTilted);
  const int i0 = std::max(0, static_cast<int>(std::ceil(ci - radius / d.su)));
  const int i1 = std::min(d.columns - 1, static_cast<int>(std::floor(ci + radius / d.su)));
  const int j0 = std::max(static_cast<int>(rowBegin), static_cast<int>(std::ceil(cj - radius / d.sv)));
  const int j1 = std::min(static_cast<int>(rowEnd) - 1, static_cast<int>(std::floor(cj + radius / d.sv)));
  if (i0 > i1 || j0 > j1)
  {
    return;
  }
  const double scale = mu * m_Weight * 2;
  for (int j = j0; j <= j1; ++j)
  {
    const Eigen::Vector3d rowPoint = d.origin + (j * d.sv) * d.v;
    float * row = image + static_cast<std::size_t>(j) * static_cast<std::size_t>(d.columns);
    for (int i = i0; i <= i1; ++i)
    {
      // b² = |e|² − (e·q)²/|q|², e from the pixel to x, q from the source to the pixel: measuring
      // e from the pixel keeps the subtraction well conditioned for distant sources.
      const Eigen::Vector3d pixel = rowPoint + (i * d.su) * d.u;
      const Eigen::Vector3d q = pixel - d.source;
      const Eigen::Vector3d e = x - pixel;
      const double eq = e.dot(q);
      const double b2 = e.squaredNorm() - eq * eq / q.squaredNorm();
      if (b2 < m_Rho2)
      {
        row[i] += static_cast<float>(scale * std::sqrt(m_Rho2 - b2)); // METHOD.md §7: s(b) = 2√(ρ² − b²)
      }
    }
  }
}

} // namespace vdrr
