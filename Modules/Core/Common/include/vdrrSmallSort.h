#ifndef vdrrSmallSort_h
#define vdrrSmallSort_h

#include <algorithm>

namespace vdrr
{

/** Sorts [first, last) by `less`, by insertion for up to 32 elements and std::sort beyond.
 *
 * The lists a ray gathers (its section hits, a cylinder's intervals) are short and often nearly
 * sorted already, where insertion beats std::sort's set-up; per ray this is a measurable part of
 * the exact projector's time. Not stable beyond 32 elements, so callers must not depend on the
 * order of equal elements. */
template<typename T, typename TLess>
void
SmallSort(T * first, T * last, TLess less)
{
  if (last - first > 32)
  {
    std::sort(first, last, less);
    return;
  }
  for (T * i = first + 1; i < last; ++i)
  {
    T value = *i;
    T * j = i;
    while (j > first && less(value, *(j - 1)))
    {
      *j = *(j - 1);
      --j;
    }
    *j = value;
  }
}

} // namespace vdrr

#endif
