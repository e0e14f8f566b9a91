#include "vdrrProjectionErrors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>
#include <vector>

namespace vdrr
{

ProjectionErrors
CompareProjections(const float * test,
                   const float * reference,
                   std::size_t columns,
                   std::size_t rows,
                   std::size_t views)
{
  ProjectionErrors e;
  const std::size_t n = columns * rows * views;
  e.pixels = n;
  float peak = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    peak = std::max(peak, reference[i]);
  }
  const float threshold = 1e-6f * peak;
  double l1 = 0, l1Reference = 0, l2 = 0, l2Reference = 0, squaredIntensity = 0;
  double silhouette = 0, silhouetteReference = 0;
  for (std::size_t v = 0; v < views; ++v)
  {
    const std::size_t base = v * columns * rows;
    for (std::size_t r = 0; r < rows; ++r)
    {
      for (std::size_t c = 0; c < columns; ++c)
      {
        const std::size_t i = base + r * columns + c;
        const double p = test[i];
        const double q = reference[i];
        const double d = std::abs(p - q);
        l1 += d;
        l1Reference += std::abs(q);
        l2 += d * d;
        l2Reference += q * q;
        e.maximumAbsolute = std::max(e.maximumAbsolute, d);
        const double di = std::exp(-p) - std::exp(-q);
        squaredIntensity += di * di;
        const bool inside = reference[i] > threshold;
        const auto differs = [&](std::size_t j) { return (reference[j] > threshold) != inside; };
        const bool edge = (c > 0 && differs(i - 1)) || (c + 1 < columns && differs(i + 1)) ||
                          (r > 0 && differs(i - columns)) || (r + 1 < rows && differs(i + columns));
        if (edge)
        {
          ++e.silhouettePixels;
          silhouette += d;
          silhouetteReference += std::abs(q);
        }
      }
    }
  }
  e.relativeL1 = l1Reference > 0 ? l1 / l1Reference : l1;
  e.relativeL2 = l2Reference > 0 ? std::sqrt(l2 / l2Reference) : std::sqrt(l2);
  e.silhouetteRelativeL1 = silhouetteReference > 0 ? silhouette / silhouetteReference : silhouette;
  const double mse = n ? squaredIntensity / static_cast<double>(n) : 0;
  e.intensityPsnr = mse > 0 ? 10 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
  return e;
}

std::ostream &
operator<<(std::ostream & os, const ProjectionErrors & e)
{
  return os << "relative L1 " << e.relativeL1 << ", relative L2 " << e.relativeL2 << ", max abs " << e.maximumAbsolute
            << ", silhouette relative L1 " << e.silhouetteRelativeL1 << " (" << e.silhouettePixels << " pixels), PSNR "
            << e.intensityPsnr << " dB";
}

} // namespace vdrr
