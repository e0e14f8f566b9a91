#ifndef vdrrNumberText_h
#define vdrrNumberText_h

// How numbers become text, once for the whole toolkit: a file and an error message hold the number
// exactly (so that what is written reads back, and a message shows the value that was refused), a
// summary line rounds it as people write it ("80 kVp", not "80.000000 kVp").

#include <charconv>
#include <cstdio>
#include <string>

namespace vdrr
{

/** The shortest decimal text that reads back as the same double (std::to_chars): "0.1", "80",
 * "1e-06", "inf", "nan". */
inline std::string
ExactNumberText(double value)
{
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

/** A number rounded to at most `digits` significant digits, without trailing zeros ("%g"): "80",
 * "0.35", "1.23457e+06". For summaries and tables, never for files. */
inline std::string
NumberText(double value, int digits = 6)
{
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", digits, value);
  return buffer;
}

} // namespace vdrr

#endif
