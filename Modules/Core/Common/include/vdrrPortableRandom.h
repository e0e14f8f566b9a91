#ifndef vdrrPortableRandom_h
#define vdrrPortableRandom_h

#include <cmath>
#include <cstdint>
#include <random>

namespace vdrr
{

/** \class PortableRandom
 * \brief The toolkit's one random stream: the same seed gives the same numbers with every standard
 * library and compiler.
 *
 * std::mt19937_64's output sequence is fixed by the C++ standard, but the standard distributions
 * (uniform_real_distribution, normal_distribution, ...) are implementation-defined, so a tree,
 * an anatomy or a random view drawn through them could change with the library. Every variate
 * here is made from the engine's raw 64-bit output by formulas written out below: uniform from
 * the top 53 bits, normal by Box–Muller. The tree generator, the thorax phantom and the dataset's
 * random views draw from it; the detector's Poisson noise does not (it needs a counter-based
 * generator, one value per pixel whatever the thread count: see DetectorImageFilter).
 */
class PortableRandom
{
public:
  explicit PortableRandom(std::uint64_t seed)
    : m_Engine(seed)
  {
  }

  /** Uniform in [0, 1): the top 53 bits of the next 64-bit output times 2^-53. */
  double Uniform() { return static_cast<double>(m_Engine() >> 11) * 0x1.0p-53; }
  /** Uniform in [a, b). */
  double Uniform(double a, double b) { return a + (b - a) * Uniform(); }
  /** True with probability p. */
  bool Chance(double p) { return Uniform() < p; }
  /** −1 or +1, each with probability 1/2. */
  int Sign() { return Uniform() < 0.5 ? -1 : 1; }
  /** Standard normal by Box–Muller (the cosine branch; two uniforms per variate). */
  double Normal()
  {
    const double u1 = 1 - Uniform(); // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * 3.14159265358979323846 * u2);
  }

private:
  std::mt19937_64 m_Engine;
};

} // namespace vdrr

#endif
