#ifndef vdrrMaterialName_h
#define vdrrMaterialName_h

#include <string_view>

namespace vdrr
{

/** What the `[a-z0-9_]+` material names look like, said once for both sides of the seam they
 * cross: a scene object names its material (IO/Scene reads it) and the physics looks the same name
 * up in its MaterialLibrary (Physics/XRay registers it). Lower case only, so that a name never
 * depends on how someone capitalised it; no spaces or punctuation, so that it is also a safe part
 * of a file name or a key. */
constexpr const char * MaterialNameRule = "a non-empty string of a-z, 0-9 and _";

/** Whether `name` follows MaterialNameRule. */
constexpr bool
IsMaterialName(std::string_view name)
{
  if (name.empty())
  {
    return false;
  }
  for (const char c : name)
  {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
    {
      return false;
    }
  }
  return true;
}

} // namespace vdrr

#endif
