#ifndef vdrrProjectorParameters_h
#define vdrrProjectorParameters_h

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace vdrr
{

/** \class ProjectorParameters
 * \brief The typed parameters a ProjectorFactory creator reads (e.g. "delta" for the point sampler,
 * "supersampling" for the exact projector), by name.
 *
 * One set can serve every projector: a creator reads the names it knows and ignores the others,
 * so an application can fill the set from all its options and let the projector's name choose.
 * The values are typed (a flag, a count, a length), so a creator never parses text; asking for a
 * parameter with another type than it was set with is a programming error (std::logic_error).
 */
class ProjectorParameters
{
public:
  using Value = std::variant<bool, unsigned, double>;

  ProjectorParameters & Set(const std::string & name, Value value)
  {
    m_Values[name] = value;
    return *this;
  }

  bool Has(const std::string & name) const { return m_Values.count(name) != 0; }

  /** The value set for `name`, or `fallback` (the projector's default) when none was set. */
  template<typename T>
  T Get(const std::string & name, T fallback) const
  {
    const auto found = m_Values.find(name);
    if (found == m_Values.end())
    {
      return fallback;
    }
    if (const T * value = std::get_if<T>(&found->second))
    {
      return *value;
    }
    throw std::logic_error("projector parameter '" + name + "' was set with another type");
  }

private:
  std::map<std::string, Value> m_Values;
};

} // namespace vdrr

#endif
