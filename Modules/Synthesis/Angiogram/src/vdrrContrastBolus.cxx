#include "vdrrContrastBolus.h"

#include "vdrrAngiogramSettingsKeys.h"
#include "vdrrInputError.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vdrr
{

void
BolusParameters::Validate() const
{
  RequireAngiogramSetting("sequence.bolus.peak_concentration_mg_per_ml", peakConcentration);
  RequireAngiogramSetting("sequence.bolus.arrival_time", arrivalTime);
  RequireAngiogramSetting("sequence.bolus.injection_duration", injectionDuration);
  RequireAngiogramSetting("sequence.bolus.velocity_mm_per_s", velocity);
  RequireAngiogramSetting("sequence.bolus.rise_time", riseTime);
  RequireAngiogramSetting("sequence.bolus.dispersion_s_per_mm", dispersion);
  RequireAngiogramSetting("sequence.bolus.washout_time", washoutTime);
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
    object.mu = IodineMassThicknessPerMm * concentration;
    for (auto & cylinder : object.cylinders)
    {
      cylinder.mu = IodineMassThicknessPerMm * concentration;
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
