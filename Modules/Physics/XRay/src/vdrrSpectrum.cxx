#include "vdrrSpectrum.h"

#include "vdrrInputError.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <sstream>
#include <utility>

namespace vdrr
{

namespace
{

constexpr double LowestTubeEnergyKeV = 15.0;
constexpr double TungstenKEdgeKeV = 69.525;

struct Line
{
  double energyKeV;
  double relativeIntensity;
};
// Tungsten K lines: Kα2, Kα1, and the Kβ group (Kβ1,3 at 67.24 keV and Kβ2 at 69.1 keV) at 67.2 keV.
constexpr Line TungstenKLines[] = { { 57.982, 0.58 }, { 59.318, 1.0 }, { 67.2, 0.40 } };

// Tungsten μ/ρ (cm²/g) from 15 keV up, NIST SRD 126 Table 3 (ElemTab/z74), K edge at 69.525 keV
// as two entries; for the anode's self-filtration only (the spectrum starts at 15 keV, above the
// L edges).
constexpr double TungstenGridKeV[] = { 15, 20, 30, 40, 50, 60, TungstenKEdgeKeV, TungstenKEdgeKeV, 80, 100, 150 };
constexpr double TungstenMu[] = { 138.9, 65.73, 22.73, 10.67, 5.949, 3.713, 2.552, 11.23, 7.810, 4.438, 1.581 };
constexpr double TungstenDensity = 19.3;
// Effective path of the photons through the anode (mm of tungsten): see the class comment.
constexpr double AnodePathMm = 0.008;

double
AnodeTransmission(double energyKeV)
{
  const double massAttenuation = LogLogInterpolate(TungstenGridKeV, TungstenMu, std::size(TungstenGridKeV), energyKeV);
  return std::exp(-massAttenuation * TungstenDensity / 10.0 * AnodePathMm);
}

// Kramers' photon count ∫_a^b (V − E)/E dE.
double
KramersCount(double kVp, double a, double b)
{
  return kVp * std::log(b / a) - (b - a);
}

// Fraction of the unfiltered bremsstrahlung photons (≥ 15 keV) that the K lines add (class comment).
double
KLineFraction(double kVp)
{
  if (kVp <= TungstenKEdgeKeV)
  {
    return 0;
  }
  constexpr double anchorKVp = 100.0;
  constexpr double anchorFraction = 0.05;
  const double u = kVp / TungstenKEdgeKeV - 1.0;
  const double uAnchor = anchorKVp / TungstenKEdgeKeV - 1.0;
  return anchorFraction * std::pow(u / uAnchor, 1.63) * KramersCount(anchorKVp, LowestTubeEnergyKeV, anchorKVp) /
         KramersCount(kVp, LowestTubeEnergyKeV, kVp);
}

void
RequireInRange(bool ok, const char * field, const char * expected, double value)
{
  if (!ok)
  {
    std::ostringstream problem;
    problem << "expected " << expected << ", got " << value;
    throw InputError("", field, problem.str());
  }
}

double
AluminiumMuPerMm(double energyKeV)
{
  return LinearAttenuation(Material::Aluminium, energyKeV, NominalDensity(Material::Aluminium));
}

} // namespace

Spectrum::Spectrum(std::vector<double> energiesKeV, std::vector<double> weights, double binWidthKeV)
  : m_Energies(std::move(energiesKeV))
  , m_Weights(std::move(weights))
  , m_BinWidth(binWidthKeV)
{
  if (m_Energies.empty() || m_Energies.size() != m_Weights.size())
  {
    std::ostringstream problem;
    problem << "expected as many weights as energies (at least one), got " << m_Energies.size() << " energies and "
            << m_Weights.size() << " weights";
    throw InputError("", "spectrum", problem.str());
  }
  RequireInRange(
    binWidthKeV >= 0 && std::isfinite(binWidthKeV), "spectrum.bin_width_keV", "a bin width >= 0 keV", binWidthKeV);
  double sum = 0;
  for (std::size_t i = 0; i < m_Energies.size(); ++i)
  {
    RequireInRange(m_Energies[i] >= MinimumTabulatedEnergyKeV && m_Energies[i] <= MaximumTabulatedEnergyKeV,
                   "spectrum.energies_keV",
                   "energies in [10, 150] keV",
                   m_Energies[i]);
    RequireInRange(i == 0 || m_Energies[i] >= m_Energies[i - 1],
                   "spectrum.energies_keV",
                   "energies in ascending order",
                   m_Energies[i]);
    RequireInRange(m_Weights[i] >= 0 && std::isfinite(m_Weights[i]), "spectrum.weights", "weights >= 0", m_Weights[i]);
    sum += m_Weights[i];
  }
  RequireInRange(sum > 0, "spectrum.weights", "a positive sum of weights", sum);
  for (double & w : m_Weights)
  {
    w /= sum;
  }
}

Spectrum
Spectrum::Monochromatic(double energyKeV)
{
  return Spectrum({ energyKeV }, { 1.0 }, 0.0);
}

Spectrum
Spectrum::Tungsten(double kVp, double mmAl, double mmCu, double binKeV)
{
  RequireInRange(kVp > 20 && kVp <= MaximumTabulatedEnergyKeV, "spectrum.kvp", "a tube voltage in (20, 150] kV", kVp);
  RequireInRange(mmAl >= 0 && std::isfinite(mmAl), "spectrum.filtration_mm_al", "a thickness >= 0 mm", mmAl);
  RequireInRange(mmCu >= 0 && std::isfinite(mmCu), "spectrum.filtration_mm_cu", "a thickness >= 0 mm", mmCu);
  RequireInRange(binKeV > 0 && binKeV <= 10, "spectrum.bin_keV", "a bin width in (0, 10] keV", binKeV);

  std::vector<std::pair<double, double>> entries; // (energy, unfiltered photons)
  double bremsstrahlung = 0;
  const auto bins = static_cast<std::size_t>(std::ceil((kVp - LowestTubeEnergyKeV) / binKeV - 1e-9));
  for (std::size_t i = 0; i < bins; ++i)
  {
    const double a = LowestTubeEnergyKeV + static_cast<double>(i) * binKeV;
    const double b = std::min(kVp, a + binKeV);
    if (!(b > a))
    {
      break;
    }
    const double count = KramersCount(kVp, a, b);
    // The bin's photons sit at their mean energy ∫E·Φ dE / ∫Φ dE, so the mean energy is exact.
    const double meanEnergy = (kVp * (b - a) - 0.5 * (b * b - a * a)) / count;
    entries.emplace_back(meanEnergy, count);
    bremsstrahlung += count;
  }
  const double lineFraction = KLineFraction(kVp);
  if (lineFraction > 0)
  {
    double intensitySum = 0;
    for (const Line & line : TungstenKLines)
    {
      intensitySum += line.relativeIntensity;
    }
    for (const Line & line : TungstenKLines)
    {
      entries.emplace_back(line.energyKeV, lineFraction * bremsstrahlung * line.relativeIntensity / intensitySum);
    }
  }
  std::stable_sort(entries.begin(), entries.end(), [](const auto & x, const auto & y) { return x.first < y.first; });

  std::vector<double> energies;
  std::vector<double> weights;
  for (const auto & [energy, photons] : entries)
  {
    const double muAl = LinearAttenuation(Material::Aluminium, energy, NominalDensity(Material::Aluminium));
    const double muCu = LinearAttenuation(Material::Copper, energy, NominalDensity(Material::Copper));
    energies.push_back(energy);
    weights.push_back(photons * AnodeTransmission(energy) * std::exp(-muAl * mmAl - muCu * mmCu));
  }
  return Spectrum(std::move(energies), std::move(weights), binKeV);
}

Spectrum
Spectrum::Filtered(Material material, double thicknessMm) const
{
  RequireInRange(
    thicknessMm >= 0 && std::isfinite(thicknessMm), "filter.thickness_mm", "a thickness >= 0 mm", thicknessMm);
  std::vector<double> weights(m_Weights);
  for (std::size_t i = 0; i < weights.size(); ++i)
  {
    weights[i] *= std::exp(-LinearAttenuation(material, m_Energies[i], NominalDensity(material)) * thicknessMm);
  }
  return Spectrum(m_Energies, std::move(weights), m_BinWidth);
}

double
Spectrum::MeanEnergy() const
{
  return std::inner_product(m_Energies.begin(), m_Energies.end(), m_Weights.begin(), 0.0);
}

double
Spectrum::FirstHvlMmAl() const
{
  std::vector<double> kerma(m_Energies.size());
  std::vector<double> mu(m_Energies.size());
  double kerma0 = 0;
  for (std::size_t i = 0; i < m_Energies.size(); ++i)
  {
    kerma[i] = m_Weights[i] * m_Energies[i] * AirMassEnergyAbsorption(m_Energies[i]);
    mu[i] = AluminiumMuPerMm(m_Energies[i]);
    kerma0 += kerma[i];
  }
  auto transmitted = [&](double t)
  {
    double k = 0;
    for (std::size_t i = 0; i < kerma.size(); ++i)
    {
      k += kerma[i] * std::exp(-mu[i] * t);
    }
    return k;
  };
  // Every component halves between ln2/μ_max and ln2/μ_min, so the kerma does too.
  double lo = std::log(2.0) / *std::max_element(mu.begin(), mu.end());
  double hi = std::log(2.0) / *std::min_element(mu.begin(), mu.end());
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-13 * hi; ++iteration)
  {
    const double mid = 0.5 * (lo + hi);
    (transmitted(mid) > 0.5 * kerma0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double
Spectrum::EffectiveEnergy() const
{
  const double target = std::log(2.0) / FirstHvlMmAl();
  // μ_Al decreases monotonically over 10–150 keV (no edge there): bisect in log energy.
  double lo = std::log(MinimumTabulatedEnergyKeV);
  double hi = std::log(MaximumTabulatedEnergyKeV);
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-14; ++iteration)
  {
    const double mid = 0.5 * (lo + hi);
    (AluminiumMuPerMm(std::exp(mid)) > target ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

} // namespace vdrr
