#include "vdrrContrastMixing.h"

#include "vdrrGeneralizedCylinder.h"
#include "vdrrPortableRandom.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vdrr
{

namespace
{

constexpr double Pi = 3.14159265358979323846;

/** Length of a cylinder's centreline from 64 chords (only the pattern's wavelengths depend on it). */
double
CentrelineLength(const CylinderSpec & cylinder)
{
  const auto trajectory = MakeTrajectory(cylinder.trajectory);
  double length = 0;
  Eigen::Vector3d previous = trajectory->Evaluate(0);
  for (int k = 1; k <= 64; ++k)
  {
    const Eigen::Vector3d next = trajectory->Evaluate(k / 64.0);
    length += (next - previous).norm();
    previous = next;
  }
  return length;
}

} // namespace

Scene
ApplyContrastMixing(Scene scene, double amplitude, std::uint64_t seed, double step)
{
  if (!(amplitude >= 0 && amplitude < 1))
  {
    throw std::invalid_argument("ApplyContrastMixing: the amplitude must be in [0, 1), got " +
                                std::to_string(amplitude));
  }
  if (!(step > 0))
  {
    throw std::invalid_argument("ApplyContrastMixing: step must be positive");
  }
  if (amplitude == 0)
  {
    return scene;
  }
  std::uint64_t index = 0;
  for (auto & object : scene.objects)
  {
    for (auto & cylinder : object.cylinders)
    {
      PortableRandom random(seed ^ 0x6d6978696e67ull ^ (0x9e3779b97f4a7c15ull * ++index));
      const double dilution = random.Uniform(0, 1);
      std::array<double, 3> wavelength {}, phase {}, weight {};
      double weights = 0;
      for (std::size_t k = 0; k < 3; ++k)
      {
        wavelength[k] = random.Uniform(4, 20);
        phase[k] = random.Uniform(0, 2 * Pi);
        weight[k] = random.Uniform(0.5, 1);
        weights += weight[k];
      }
      const double length = CentrelineLength(cylinder);
      const auto multiplier = [&](double s)
      {
        double wave = 0;
        for (std::size_t k = 0; k < 3; ++k)
        {
          wave += weight[k] * std::cos(2 * Pi * s * length / wavelength[k] + phase[k]);
        }
        const double u = dilution / 3 + 2.0 / 3 * 0.5 * (1 + wave / weights);
        return 1 - amplitude * u;
      };
      // Knots every `step` mm at most, and at every knot of a scale the cylinder has already.
      const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(length / step)));
      std::vector<double> at;
      for (std::size_t k = 0; k <= n; ++k)
      {
        at.push_back(static_cast<double>(k) / static_cast<double>(n));
      }
      if (cylinder.muScale)
      {
        if (cylinder.muScale->Along() != ProfileParameter::Distance)
        {
          throw std::invalid_argument("ApplyContrastMixing: cylinder " + cylinder.name +
                                      ": its mu scale runs along the parameter, not the distance");
        }
        for (const auto & knot : cylinder.muScale->Knots())
        {
          at.push_back(std::clamp(knot.first, 0.0, 1.0));
        }
        std::sort(at.begin(), at.end());
        at.erase(std::unique(at.begin(), at.end()), at.end());
      }
      std::vector<std::pair<double, double>> knots;
      knots.reserve(at.size());
      for (const double s : at)
      {
        knots.emplace_back(s, multiplier(s) * (cylinder.muScale ? cylinder.muScale->Evaluate(s) : 1.0));
      }
      cylinder.muScale = RadiusProfile(std::move(knots), ProfileParameter::Distance);
    }
  }
  return scene;
}

} // namespace vdrr
