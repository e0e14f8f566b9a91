#ifndef vdrrJsonValueReader_h
#define vdrrJsonValueReader_h

#include "vdrrValueRange.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

namespace vdrr
{

/** \class JsonValueReader
 * \brief The typed reads of every JSON reader (views, scenes, settings, manifests): one rule for
 * what each kind of value must be and one way of saying what was wrong.
 *
 * Each check takes the value (nullptr: the key is absent) and its JSON path, and throws a one-line
 * InputError naming the file, the path and the value: `file: path: expected <what>, got <value>`,
 * or `file: path: missing: expected <what>` for an absent one. Numbers are checked against a
 * vdrr::ValueRange, so that a limit and its words are written once. JsonObjectReader reads an
 * object's members with it.
 */
class JsonValueReader
{
public:
  explicit JsonValueReader(std::string file);

  const std::string & File() const { return m_File; }

  /** `expected <expected>, got <value>`, or `missing: expected <expected>` for nullptr. */
  [[noreturn]] void Fail(const std::string & path, const std::string & expected, const nlohmann::json * value) const;

  /** A problem in words of its own. */
  [[noreturn]] void Fail(const std::string & path, const std::string & problem) const;

  /** The member `key` of an object, or nullptr when absent. */
  static const nlohmann::json * Get(const nlohmann::json & object, const char * key);

  /** The member `key`, which must be there (`path.key: missing`). */
  const nlohmann::json & Required(const nlohmann::json & object, const std::string & path, const char * key) const;

  /** `value` must be an object whose keys are all among `known` (an unknown one is reported at the
   * object's path with the nearest known key); returns it. */
  const nlohmann::json & Object(const nlohmann::json * value,
                                const std::string & path,
                                const std::string & expected,
                                std::initializer_list<const char *> known) const;

  /** A number in `range`, described as `range.Describe(noun, unit)`: "a positive number". */
  double Number(const nlohmann::json * value,
                const std::string & path,
                const ValueRange & range,
                const std::string & noun = "a number",
                const std::string & unit = "") const;

  bool Boolean(const nlohmann::json * value, const std::string & path) const;

  /** A string; `nonEmpty` refuses "". */
  std::string String(const nlohmann::json * value, const std::string & path, bool nonEmpty = true) const;

  /** A string that must be one of `choices` (the nearest suggested); returns its index. */
  std::size_t Choice(const nlohmann::json * value,
                     const std::string & path,
                     const std::vector<std::string> & choices) const;

  /** An array with between `minimum` and `maximum` elements. */
  const nlohmann::json & Array(const nlohmann::json * value,
                               const std::string & path,
                               std::size_t minimum,
                               std::size_t maximum,
                               const std::string & expected) const;

  /** An array of `count` finite numbers. */
  std::vector<double> Numbers(const nlohmann::json * value, const std::string & path, std::size_t count) const;

  Eigen::Vector2d Vector2(const nlohmann::json * value, const std::string & path) const;
  Eigen::Vector3d Vector3(const nlohmann::json * value, const std::string & path) const;

  /** Array() without an upper limit on the number of elements. */
  static constexpr std::size_t Unbounded = static_cast<std::size_t>(-1);

private:
  std::string m_File;
};

} // namespace vdrr

#endif
