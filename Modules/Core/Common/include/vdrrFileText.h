#ifndef vdrrFileText_h
#define vdrrFileText_h

#include "vdrrInputError.h"

#include <fstream>
#include <sstream>
#include <string>

namespace vdrr
{

/** The whole content of `file`, bytes as they are, for the readers that parse a file in memory.
 * Throws vdrr::InputError naming the file: "cannot open for reading" or "read failed". */
inline std::string
ReadFileText(const std::string & file)
{
  std::ifstream in(file, std::ios::binary);
  if (!in)
  {
    throw InputError(file, "", "cannot open for reading");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
  {
    throw InputError(file, "", "read failed");
  }
  return text.str();
}

} // namespace vdrr

#endif
