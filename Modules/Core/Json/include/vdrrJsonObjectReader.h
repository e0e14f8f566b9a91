#ifndef vdrrJsonObjectReader_h
#define vdrrJsonObjectReader_h

#include "vdrrInputError.h"
#include "vdrrJsonDiagnostics.h"
#include "vdrrJsonValueReader.h"
#include "vdrrValueRange.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace vdrr
{

/** \class JsonObjectReader
 * \brief Reads one JSON object's members into fields, refusing bad values and, at Finish(), the
 * keys no call asked for (at the object's path, naming the nearest known key, as
 * JsonValueReader::Object does).
 *
 * Every error is a one-line InputError naming the file, the member's JSON path and the value:
 * `settings.json: detector.scatter_fraction: expected a fraction in [0, 0.95], got 0.97`. A member
 * that is absent leaves its field as it was (the defaults). Limits are vdrr::ValueRange, described
 * with the quantity's noun and unit, so that a range and its message are written once; the words
 * of every message are JsonValueReader's.
 */
class JsonObjectReader
{
public:
  JsonObjectReader(const nlohmann::json & object, std::string file, std::string path)
    : m_Object(object)
    , m_Values(std::move(file))
    , m_Path(std::move(path))
  {
    if (!m_Object.is_object())
    {
      m_Values.Fail(m_Path, "an object", &m_Object);
    }
  }

  /** A number in `range`; `expected` says what it is ("a fraction in [0, 0.95]"). */
  void Number(const char * key, double & field, const ValueRange & range, const std::string & expected)
  {
    m_Known.emplace_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    if (!it->is_number() || !range.Contains(it->get<double>()))
    {
      m_Values.Fail(JsonMember(m_Path, key), expected, &*it);
    }
    field = it->get<double>();
  }

  /** A whole number (written without a fraction) in `range`, into an unsigned field. */
  template<typename TUnsigned>
  void Count(const char * key, TUnsigned & field, const ValueRange & range, const std::string & expected)
  {
    static_assert(std::is_unsigned_v<TUnsigned>, "counts and seeds are unsigned");
    m_Known.emplace_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    if (!it->is_number_integer() || !range.Contains(it->get<double>()) ||
        (it->is_number_unsigned() ? it->get<std::uint64_t>() > std::numeric_limits<TUnsigned>::max()
                                  : it->get<std::int64_t>() < 0))
    {
      m_Values.Fail(JsonMember(m_Path, key), expected, &*it);
    }
    field = static_cast<TUnsigned>(it->is_number_unsigned() ? it->get<std::uint64_t>()
                                                            : static_cast<std::uint64_t>(it->get<std::int64_t>()));
  }

  void Boolean(const char * key, bool & field)
  {
    m_Known.emplace_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    field = m_Values.Boolean(&*it, JsonMember(m_Path, key));
  }

  /** The members of the object `key`, read by `read` and then finished. */
  void Object(const char * key, const std::function<void(JsonObjectReader &)> & read)
  {
    m_Known.emplace_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    JsonObjectReader inner(*it, m_Values.File(), JsonMember(m_Path, key));
    read(inner);
    inner.Finish();
  }

  void String(const char * key, std::string & field)
  {
    m_Known.emplace_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    field = m_Values.String(&*it, JsonMember(m_Path, key), false);
  }

  void Strings(const char * key, std::vector<std::string> & field)
  {
    m_Known.emplace_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    if (!it->is_array() || it->empty())
    {
      m_Values.Fail(JsonMember(m_Path, key), "a non-empty array of strings", &*it);
    }
    field.clear();
    for (std::size_t i = 0; i < it->size(); ++i)
    {
      field.push_back(m_Values.String(&(*it)[i], JsonElement(JsonMember(m_Path, key), i), false));
    }
  }

  /** Two numbers [a, b], a <= b, both in `range`. */
  void Pair(const char * key, std::array<double, 2> & field, const ValueRange & range, const std::string & expected)
  {
    m_Known.emplace_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    const bool ok = it->is_array() && it->size() == 2 && (*it)[0].is_number() && (*it)[1].is_number() &&
                    range.Contains((*it)[0].get<double>()) && range.Contains((*it)[1].get<double>()) &&
                    (*it)[0].get<double>() <= (*it)[1].get<double>();
    if (!ok)
    {
      m_Values.Fail(JsonMember(m_Path, key), expected, &*it);
    }
    field = { { (*it)[0].get<double>(), (*it)[1].get<double>() } };
  }

  /** Accept `key`, read by someone else. */
  void Known(const char * key) { m_Known.emplace_back(key); }

  /** Two numbers, each in `range`. */
  void Two(const char * key, std::array<double, 2> & field, const ValueRange & range, const std::string & expected)
  {
    m_Known.emplace_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    const auto ok = [&](const nlohmann::json & v) { return v.is_number() && range.Contains(v.get<double>()); };
    if (!it->is_array() || it->size() != 2 || !ok((*it)[0]) || !ok((*it)[1]))
    {
      m_Values.Fail(JsonMember(m_Path, key), expected, &*it);
    }
    field = { { (*it)[0].get<double>(), (*it)[1].get<double>() } };
  }

  bool Has(const char * key) const { return m_Object.contains(key); }
  const std::string & Path() const { return m_Path; }
  const std::string & File() const { return m_Values.File(); }

  /** Refuse keys no call above asked for. */
  void Finish() const
  {
    for (const auto & [key, value] : m_Object.items())
    {
      if (std::find(m_Known.begin(), m_Known.end(), key) == m_Known.end())
      {
        m_Values.Fail(m_Path, "unknown key " + JsonQuoted(key) + NearestSuggestion(key, m_Known, "known keys"));
      }
    }
  }

private:
  const nlohmann::json & m_Object;
  JsonValueReader m_Values;
  std::string m_Path;
  std::vector<std::string> m_Known;
};

} // namespace vdrr

#endif // vdrrJsonObjectReader_h
