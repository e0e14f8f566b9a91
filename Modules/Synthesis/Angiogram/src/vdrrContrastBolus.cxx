#include "vdrrContrastBolus.h"

#include "vdrrInputError.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vdrr
{

namespace
{

// mg/ml to the μ (mm^-1) whose line integral is mass thickness in g/cm²: c/1000 g/cm³ × 0.1 cm/mm.
constexpr double MassThicknessPerMm = 1e-4;

} // namespace

void
BolusParameters::Validate() const
{
  const auto finite = [](double v) { return std::isfinite(v); };
  RequireParameter(finite(peakConcentration) && peakConcentration > 0 && peakConcentration <= 1000,
                   "bolus.peak_concentration",
                   "a concentration in (0, 1000] mg/ml",
                   peakConcentration);
  RequireParameter(finite(arrivalTime), "bolus.arrival_time", "a finite time in s", arrivalTime);
  RequireParameter(finite(injectionDuration) && injectionDuration >= 0,
                   "bolus.injection_duration",
                   "a duration >= 0 s",
                   injectionDuration);
  RequireParameter(finite(velocity) && velocity > 0, "bolus.velocity", "a positive speed in mm/s", velocity);
  RequireParameter(finite(riseTime) && riseTime > 0, "bolus.rise_time", "a positive time in s", riseTime);
  RequireParameter(finite(dispersion) && dispersion >= 0, "bolus.dispersion", "a value >= 0 s/mm", dispersion);
  RequireParameter(finite(washoutTime) && washoutTime > 0, "bolus.washout_time", "a positive time in s", washoutTime);
}

double
BolusConcentration(const BolusParameters & bolus, double distance, double time)
{
  const double tau = time - bolus.arrivalTime - distance / bolus.velocity;
  const double width = bolus.riseTime + bolus.dispersion * distance;
  // Logistic front: 12% to 88% over one width.
  const double front = 1.0 / (1.0 + std::exp(-4.0 * tau / width));
  const double washout =
    tau <= bolus.injectionDuration ? 1.0 : std::exp(-(tau - bolus.injectionDuration) / bolus.washoutTime);
  return bolus.peakConcentration * front * washout;
}

Scene
FillWithContrast(const Scene & scene, double concentration)
{
  Scene out = scene;
  for (auto & object : out.objects)
  {
    object.mu = MassThicknessPerMm * concentration;
    for (auto & cylinder : object.cylinders)
    {
      cylinder.mu = MassThicknessPerMm * concentration;
      cylinder.muScale.reset();
    }
  }
  return out;
}

Scene
ApplyBolus(const Scene & scene, const VesselTree & tree, const BolusParameters & bolus, double time, double step)
{
  bolus.Validate();
  if (!(step > 0))
  {
    throw std::invalid_argument("ApplyBolus: step must be positive");
  }
  Scene out = FillWithContrast(scene, bolus.peakConcentration);
  std::size_t c = 0;
  for (auto & object : out.objects)
  {
    for (auto & cylinder : object.cylinders)
    {
      const VesselBranch & branch = tree.Branches().at(c++);
      const double length = branch.length;
      const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(length / step)));
      std::vector<std::pair<double, double>> knots;
      knots.reserve(n + 1);
      for (std::size_t k = 0; k <= n; ++k)
      {
        const double s = static_cast<double>(k) / static_cast<double>(n);
        const double concentration = BolusConcentration(bolus, branch.distanceFromRoot + s * length, time);
        knots.emplace_back(s, concentration / bolus.peakConcentration);
      }
      cylinder.muScale = RadiusProfile(std::move(knots), ProfileParameter::Distance);
    }
  }
  if (c != tree.Branches().size())
  {
    throw std::invalid_argument("ApplyBolus: the vessel tree was made from another scene");
  }
  return out;
}

} // namespace vdrr
