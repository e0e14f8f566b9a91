#ifndef vdrrInputError_h
#define vdrrInputError_h

#include <sstream>
#include <stdexcept>
#include <string>

namespace vdrr
{

/** \class InputError
 * \brief Bad input: names the file, the field (a JSON path such as `objects[0].cylinders[2].radius`
 * or an XML element) and what was wrong, in one line. Caught once, at an application's main.
 */
class InputError : public std::runtime_error
{
public:
  InputError(const std::string & file, const std::string & field, const std::string & problem)
    : std::runtime_error(Compose(file, field, problem))
    , m_File(file)
    , m_Field(field)
    , m_Problem(problem)
  {
  }

  const std::string & File() const { return m_File; }
  const std::string & Field() const { return m_Field; }
  const std::string & Problem() const { return m_Problem; }

  /** The same problem in `file`, with the field moved under `path` (a JSON path; "" for the top):
   * for checks made on parameters before anyone knew which file they came from. */
  InputError In(const std::string & file, const std::string & path) const
  {
    const std::string field = path.empty() ? m_Field : m_Field.empty() ? path : path + "." + m_Field;
    return InputError(file, field, m_Problem);
  }

private:
  static std::string Compose(const std::string & file, const std::string & field, const std::string & problem)
  {
    std::ostringstream s;
    s << (file.empty() ? std::string("<input>") : file);
    if (!field.empty())
    {
      s << ": " << field;
    }
    s << ": " << problem;
    return s.str();
  }

  std::string m_File;
  std::string m_Field;
  std::string m_Problem;
};

} // namespace vdrr

#endif
