#ifndef vdrrWarning_h
#define vdrrWarning_h

#include <functional>
#include <iostream>
#include <string>

namespace vdrr
{

/** Where a reader says what it changed or skipped in a real file (merged points, shortened
 * sections, unknown elements): one line per file, never a silent change. */
using WarningSink = std::function<void(const std::string &)>;

/** Hands `line` to `sink`; without one, prints it on std::cerr as `warning: line`. */
inline void
Warn(const WarningSink & sink, const std::string & line)
{
  if (sink)
  {
    sink(line);
  }
  else
  {
    std::cerr << "warning: " << line << '\n';
  }
}

} // namespace vdrr

#endif
