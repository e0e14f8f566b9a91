#include "vdrrProfile.h"

#include <algorithm>
#include <stdexcept>

namespace vdrr
{

RadiusProfile::RadiusProfile(double constantRadius)
  : m_Knots { { 0.0, constantRadius }, { 1.0, constantRadius } }
{
}

RadiusProfile::RadiusProfile(std::vector<std::pair<double, double>> knots, ProfileParameter along)
  : m_Knots(std::move(knots))
  , m_Along(along)
{
  if (m_Knots.empty())
  {
    throw std::invalid_argument("a radius profile needs at least one knot");
  }
  for (std::size_t k = 1; k < m_Knots.size(); ++k)
  {
    if (!(m_Knots[k].first > m_Knots[k - 1].first))
    {
      throw std::invalid_argument("radius knots must have strictly increasing s");
    }
  }
}

double
RadiusProfile::Evaluate(double s) const
{
  if (s <= m_Knots.front().first)
  {
    return m_Knots.front().second;
  }
  if (s >= m_Knots.back().first)
  {
    return m_Knots.back().second;
  }
  const auto it = std::upper_bound(m_Knots.begin(),
                                   m_Knots.end(),
                                   s,
                                   [](double value, const std::pair<double, double> & k) { return value < k.first; });
  const auto & b = *it;
  const auto & a = *(it - 1);
  return a.second + (b.second - a.second) * (s - a.first) / (b.first - a.first);
}

bool
RadiusProfile::IsConstant() const
{
  return std::all_of(
    m_Knots.begin(), m_Knots.end(), [this](const auto & k) { return k.second == m_Knots.front().second; });
}

double
RadiusProfile::MaximumRadius() const
{
  double r = 0;
  for (const auto & k : m_Knots)
  {
    r = std::max(r, k.second);
  }
  return r;
}

} // namespace vdrr
