#ifndef vdrrPercentile_h
#define vdrrPercentile_h

// The one rule for a percentile of a set of pixel values, shared by the display's window
// (XADisplayImageFilter) and the image statistics the comparisons and the realism score use, so
// that "the 0.5th percentile" means the same number in both.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace vdrr
{

/** The p-th percentile (p in [0, 100], not checked) of `values`, linear between order statistics
 * at rank p/100·(n − 1); NaN for no values. `values` is reordered (nth_element). */
template<typename T>
double
LinearPercentile(std::vector<T> & values, double p)
{
  if (values.empty())
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const double rank = p / 100.0 * static_cast<double>(values.size() - 1);
  const auto lower = static_cast<std::size_t>(std::floor(rank));
  const double fraction = rank - static_cast<double>(lower);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(lower), values.end());
  const double low = values[lower];
  if (fraction == 0 || lower + 1 >= values.size())
  {
    return low;
  }
  const double high = *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(lower) + 1, values.end());
  return low + fraction * (high - low);
}

} // namespace vdrr

#endif
