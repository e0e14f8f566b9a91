#include "vdrrTrajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vdrr
{

double
Trajectory::SpeedBound(std::size_t) const
{
  return std::numeric_limits<double>::infinity();
}

HermiteTrajectory::HermiteTrajectory(const Eigen::Vector3d & p0,
                                     const Eigen::Vector3d & p1,
                                     const Eigen::Vector3d & t0,
                                     const Eigen::Vector3d & t1)
  : m_P0(p0)
  , m_P1(p1)
  , m_T0(t0)
  , m_T1(t1)
{
}

Eigen::Vector3d
HermiteTrajectory::Evaluate(double u) const
{
  // Documentation/Method.md §1: t(u) = h00 P0 + h10 T0 + h01 P1 + h11 T1
  const double u2 = u * u;
  const double u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1;
  const double h10 = u3 - 2 * u2 + u;
  const double h01 = -2 * u3 + 3 * u2;
  const double h11 = u3 - u2;
  return h00 * m_P0 + h10 * m_T0 + h01 * m_P1 + h11 * m_T1;
}

Eigen::Vector3d
HermiteTrajectory::Derivative(double u) const
{
  const double u2 = u * u;
  const double d00 = 6 * u2 - 6 * u;
  const double d10 = 3 * u2 - 4 * u + 1;
  const double d01 = -6 * u2 + 6 * u;
  const double d11 = 3 * u2 - 2 * u;
  return d00 * m_P0 + d10 * m_T0 + d01 * m_P1 + d11 * m_T1;
}

double
HermiteTrajectory::SpeedBound(std::size_t) const
{
  // Bézier control points P0, P0 + T0/3, P1 − T1/3, P1: the legs are T0/3, P1 − P0 − (T0 + T1)/3, T1/3.
  const double middle = (m_P1 - m_P0 - (m_T0 + m_T1) / 3).norm();
  return std::max({ m_T0.norm(), 3 * middle, m_T1.norm() });
}

namespace
{
/** Centripetal knot intervals: t_{k+1} - t_k = |p_{k+1} - p_k|^(1/2) (Catmull-Rom, alpha = 1/2). */
std::vector<double>
CentripetalIntervals(const std::vector<Eigen::Vector3d> & p)
{
  std::vector<double> dt(p.size() - 1);
  for (std::size_t k = 0; k + 1 < p.size(); ++k)
  {
    dt[k] = std::sqrt((p[k + 1] - p[k]).norm());
  }
  return dt;
}

std::vector<HermiteTrajectory>
CatmullRomSpans(const std::vector<Eigen::Vector3d> & p, const std::vector<double> & dt)
{
  const std::size_t n = p.size();
  // Tangents with respect to the knot parameter, by the non-uniform three-point formula; one-sided
  // at the ends. Each span's Hermite tangents are then rescaled to its local parameter in [0, 1].
  std::vector<Eigen::Vector3d> m(n);
  if (n == 2)
  {
    m[0] = m[1] = (p[1] - p[0]) / dt[0];
  }
  else
  {
    for (std::size_t k = 1; k + 1 < n; ++k)
    {
      const double a = dt[k - 1];
      const double b = dt[k];
      m[k] = (p[k] - p[k - 1]) / a - (p[k + 1] - p[k - 1]) / (a + b) + (p[k + 1] - p[k]) / b;
    }
    m[0] = 2 * (p[1] - p[0]) / dt[0] - m[1];
    m[n - 1] = 2 * (p[n - 1] - p[n - 2]) / dt[n - 2] - m[n - 2];
  }
  std::vector<HermiteTrajectory> spans;
  spans.reserve(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k)
  {
    spans.emplace_back(p[k], p[k + 1], m[k] * dt[k], m[k + 1] * dt[k]);
  }
  return spans;
}
} // namespace

CentrelineTrajectory::CentrelineTrajectory(std::vector<Eigen::Vector3d> points)
  : m_Points(std::move(points))
{
  if (m_Points.size() < 2)
  {
    throw std::invalid_argument("a centreline needs at least two points");
  }
  for (std::size_t k = 0; k + 1 < m_Points.size(); ++k)
  {
    if ((m_Points[k + 1] - m_Points[k]).norm() <= 1e-9)
    {
      throw std::invalid_argument("centreline points " + std::to_string(k) + " and " + std::to_string(k + 1) +
                                  " coincide");
    }
  }
  const std::vector<double> dt = CentripetalIntervals(m_Points);
  m_Spans = CatmullRomSpans(m_Points, dt);
  // u is the knot parameter scaled to [0, 1], so that the knot-parameter tangents stay C1 in u.
  m_Knots.assign(m_Points.size(), 0.0);
  double total = 0;
  for (double h : dt)
  {
    total += h;
  }
  double sum = 0;
  for (std::size_t k = 1; k + 1 < m_Points.size(); ++k)
  {
    sum += dt[k - 1];
    m_Knots[k] = sum / total;
  }
  m_Knots.back() = 1.0;
}

std::pair<std::size_t, double>
CentrelineTrajectory::Locate(double u) const
{
  const double v = std::clamp(u, 0.0, 1.0);
  // The last knot with u_k <= v; v = 1 belongs to the last span.
  const auto after = std::upper_bound(m_Knots.begin() + 1, m_Knots.end() - 1, v);
  const std::size_t k = static_cast<std::size_t>(after - m_Knots.begin()) - 1;
  return { k, (v - m_Knots[k]) / (m_Knots[k + 1] - m_Knots[k]) };
}

Eigen::Vector3d
CentrelineTrajectory::Evaluate(double u) const
{
  const auto [k, local] = Locate(u);
  return m_Spans[k].Evaluate(local);
}

Eigen::Vector3d
CentrelineTrajectory::Derivative(double u) const
{
  const auto [k, local] = Locate(u);
  return m_Spans[k].Derivative(local) / (m_Knots[k + 1] - m_Knots[k]);
}

std::vector<double>
CentrelineTrajectory::Breakpoints() const
{
  return m_Knots;
}

double
CentrelineTrajectory::SpeedBound(std::size_t piece) const
{
  return m_Spans.at(piece).SpeedBound(0) / (m_Knots[piece + 1] - m_Knots[piece]);
}

} // namespace vdrr
