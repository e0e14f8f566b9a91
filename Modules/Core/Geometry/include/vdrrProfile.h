#ifndef vdrrProfile_h
#define vdrrProfile_h

#include <utility>
#include <vector>

namespace vdrr
{

/** What the profile's abscissa s measures (Documentation/Formats.md `radius.along`). */
enum class ProfileParameter
{
  Distance,  ///< s = z / L, the fraction of the length along the curve (the default; Documentation/Method.md §2)
  Parameter, ///< s = u, the trajectory parameter (kept to compare with the seed paper)
};

/** \class RadiusProfile
 * \brief Piecewise-linear radius r(s) through knots (s, r), s in [0, 1], constant beyond the ends. */
class RadiusProfile
{
public:
  RadiusProfile() = default;
  explicit RadiusProfile(double constantRadius);
  RadiusProfile(std::vector<std::pair<double, double>> knots, ProfileParameter along);

  double Evaluate(double s) const;

  const std::vector<std::pair<double, double>> & Knots() const { return m_Knots; }
  ProfileParameter Along() const { return m_Along; }
  bool IsConstant() const;
  double MaximumRadius() const;

private:
  std::vector<std::pair<double, double>> m_Knots { { 0.0, 1.0 }, { 1.0, 1.0 } };
  ProfileParameter m_Along = ProfileParameter::Distance;
};

} // namespace vdrr

#endif
