#ifndef vdrrSplatVectors_h
#define vdrrSplatVectors_h

// The vector types and lane helpers the splat is written with (vdrrSplatter.cxx), as GCC and Clang
// vector extensions (the compilers this project builds with): one operation on a vector is one
// instruction of the widest instruction set the running clone of Splatter::SplatBlock has
// (AVX-512, AVX2; baseline x86-64 takes two or four). Only vdrrSplatter.cxx includes this file:
// the helpers are always inlined into each clone (left to itself, the compiler calls them as
// functions of the baseline instruction set), so no vector is ever passed by the baseline ABI.
//
// Several helpers are written as they are to keep GCC 12 from splitting a vector operation into
// one scalar operation per lane, which it does for comparisons of doubles used as integer masks and
// for some comparisons of integer vectors: see InsideRange (and the kinds in SplatBlock).

#if !defined(__GNUC__)
#error "vdrrSplatVectors.h needs the GCC or Clang vector extensions"
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#define VDRR_INLINE [[gnu::always_inline]] inline
#pragma GCC diagnostic ignored "-Wpsabi"

namespace vdrr
{
namespace splat
{
using Double8 = double __attribute__((vector_size(8 * sizeof(double))));
using Int8 = std::int32_t __attribute__((vector_size(8 * sizeof(std::int32_t))));
using Float8 = float __attribute__((vector_size(8 * sizeof(float))));
using Float16 = float __attribute__((vector_size(16 * sizeof(float))));
using Int16 = std::int32_t __attribute__((vector_size(16 * sizeof(std::int32_t))));
using Float4 = float __attribute__((vector_size(4 * sizeof(float))));
using Int4 = std::int32_t __attribute__((vector_size(4 * sizeof(std::int32_t))));
// (Comparisons of vectors give masks of −1 for true and 0.)

template<class Vector, class T>
VDRR_INLINE Vector
LoadLanes(const T * p)
{
  Vector v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template<class T, class Vector>
VDRR_INLINE void
StoreLanes(T * p, const Vector & v)
{
  std::memcpy(p, &v, sizeof v);
}

// std::floor and std::ceil are library calls on baseline x86-64 (no SSE4.1 rounding instruction);
// these are the same for the values in question (|x| < 2^31) and inline to a conversion.
VDRR_INLINE int
FloorToInt(double x)
{
  const int i = static_cast<int>(x);
  return i - (x < i);
}

VDRR_INLINE int
CeilToInt(double x)
{
  const int i = static_cast<int>(x);
  return i + (x > i);
}

VDRR_INLINE double
Floor(double x)
{
  return FloorToInt(x);
}

// The same for eight values, exactly: the lanes' std::floor and std::ceil, which GCC makes one
// rounding instruction of the vector (vrndscalepd on AVX-512, vroundpd on AVX2; an exact inline
// sequence on baseline x86-64) where it need not keep the inexact flag, as in vdrrSplatter.cxx
// (-fno-trapping-math). (A truncation corrected by a comparison, as above, costs eight
// instructions: GCC splits the conversions back to doubles into halves.)
VDRR_INLINE Double8
Floor(const Double8 & x)
{
  Double8 f;
  for (std::size_t l = 0; l < 8; ++l)
    f[l] = __builtin_floor(x[l]);
  return f;
}

VDRR_INLINE Double8
Ceil(const Double8 & x)
{
  Double8 c;
  for (std::size_t l = 0; l < 8; ++l)
    c[l] = __builtin_ceil(x[l]);
  return c;
}

VDRR_INLINE Int8
FloorToInt(const Double8 & x)
{
  return __builtin_convertvector(Floor(x), Int8);
}

VDRR_INLINE Int8
CeilToInt(const Double8 & x)
{
  return __builtin_convertvector(Ceil(x), Int8);
}

/** max(lo, min(x, hi)); a NaN gives lo. */
VDRR_INLINE double
Clamp(double x, double lo, double hi)
{
  x = x > lo ? x : lo;
  return x < hi ? x : hi;
}

VDRR_INLINE Double8
Clamp(const Double8 & x, const Double8 & lo, const Double8 & hi)
{
  const Double8 above = x > lo ? x : lo;
  return above < hi ? above : hi;
}

VDRR_INLINE int
Max(int a, int b)
{
  return std::max(a, b);
}

VDRR_INLINE int
Min(int a, int b)
{
  return std::min(a, b);
}

VDRR_INLINE Int8
Max(const Int8 & a, const Int8 & b)
{
  return a > b ? a : b;
}

VDRR_INLINE Int8
Min(const Int8 & a, const Int8 & b)
{
  return a < b ? a : b;
}

VDRR_INLINE Double8
Abs(const Double8 & x)
{
  return x < 0 ? -x : x;
}

/** −1 in the lanes where first ≤ x ≤ last, 0 elsewhere (small integers); and the same for a
 * box, first ≤ column ≤ last and top ≤ row ≤ bottom. By arithmetic, not comparisons: GCC makes one
 * scalar comparison per lane of some comparisons of integer vectors (AVX-512 compares into mask
 * registers). */
template<class Ints, class Bound>
VDRR_INLINE Ints
InsideRange(const Ints & x, const Bound & first, const Bound & last)
{
  return ~(((x - first) | (last - x)) >> 31);
}

template<class Ints, class Bound>
VDRR_INLINE Ints
InsideMask(const Ints & column,
           const Ints & row,
           const Bound & first,
           const Bound & last,
           const Bound & top,
           const Bound & bottom)
{
  return InsideRange(column, first, last) & InsideRange(row, top, bottom);
}

/** min(first, end − side), by arithmetic (InsideRange): where a window of `side` pixels that
 * should start at `first` starts so as to end by `end`. One number or a vector of them. */
template<class Int>
VDRR_INLINE Int
WindowStart(const Int & first, int end, int side)
{
  const Int over = first - (end - side);
  return first - (over & ~(over >> 31));
}

/** The vector types of N lanes (GCC ignores a vector_size that depends on a template parameter). */
template<std::size_t N>
struct VectorsOf;

template<>
struct VectorsOf<4>
{
  using Floats = Float4;
  using Ints = Int4;
};

template<>
struct VectorsOf<8>
{
  using Floats = Float8;
  using Ints = Int8;
};

} // namespace splat
} // namespace vdrr

#endif
