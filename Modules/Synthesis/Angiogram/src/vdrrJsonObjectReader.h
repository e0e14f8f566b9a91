#ifndef vdrrJsonObjectReader_h
#define vdrrJsonObjectReader_h

#include "vdrrInputError.h"
#include "vdrrJsonDiagnostics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace vdrr::detail
{

/** Reads one JSON object's members into fields, refusing unknown keys and bad values. */
class ObjectReader
{
public:
  ObjectReader(const nlohmann::json & object, std::string file, std::string path)
    : m_Object(object)
    , m_File(std::move(file))
    , m_Path(std::move(path))
  {
    if (!m_Object.is_object())
    {
      throw InputError(m_File, m_Path, "expected an object, got " + ShownJsonValue(&m_Object));
    }
  }

  void Number(const char * key, double & field, double lo, double hi, const char * what)
  {
    m_Known.push_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    if (!it->is_number() || !std::isfinite(it->get<double>()) || it->get<double>() < lo || it->get<double>() > hi)
    {
      throw InputError(
        m_File, JsonMember(m_Path, key), std::string("expected ") + what + ", got " + ShownJsonValue(&*it));
    }
    field = it->get<double>();
  }

  template<typename TUnsigned>
  void Count(const char * key, TUnsigned & field, double lo, double hi, const char * what)
  {
    m_Known.push_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    if (!it->is_number_integer() || it->get<double>() < lo || it->get<double>() > hi)
    {
      throw InputError(
        m_File, JsonMember(m_Path, key), std::string("expected ") + what + ", got " + ShownJsonValue(&*it));
    }
    field = static_cast<TUnsigned>(it->get<std::int64_t>());
  }

  void Boolean(const char * key, bool & field)
  {
    m_Known.push_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    if (!it->is_boolean())
    {
      throw InputError(m_File, JsonMember(m_Path, key), "expected true or false, got " + ShownJsonValue(&*it));
    }
    field = it->get<bool>();
  }

  void Object(const char * key, const std::function<void(ObjectReader &)> & read)
  {
    m_Known.push_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    ObjectReader inner(*it, m_File, JsonMember(m_Path, key));
    read(inner);
    inner.Finish();
  }

  void String(const char * key, std::string & field)
  {
    m_Known.push_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    if (!it->is_string())
    {
      throw InputError(m_File, JsonMember(m_Path, key), "expected a string, got " + ShownJsonValue(&*it));
    }
    field = it->get<std::string>();
  }

  void Strings(const char * key, std::vector<std::string> & field)
  {
    m_Known.push_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    if (!it->is_array() || it->empty())
    {
      throw InputError(
        m_File, JsonMember(m_Path, key), "expected a non-empty array of strings, got " + ShownJsonValue(&*it));
    }
    field.clear();
    for (std::size_t i = 0; i < it->size(); ++i)
    {
      if (!(*it)[i].is_string())
      {
        throw InputError(
          m_File, JsonElement(JsonMember(m_Path, key), i), "expected a string, got " + ShownJsonValue(&(*it)[i]));
      }
      field.push_back((*it)[i].get<std::string>());
    }
  }

  /** Two numbers [a, b] with lo <= a <= b <= hi. */
  void Pair(const char * key, std::array<double, 2> & field, double lo, double hi, const char * what)
  {
    m_Known.push_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    const bool ok = it->is_array() && it->size() == 2 && (*it)[0].is_number() && (*it)[1].is_number() &&
                    std::isfinite((*it)[0].get<double>()) && std::isfinite((*it)[1].get<double>()) &&
                    (*it)[0].get<double>() >= lo && (*it)[0].get<double>() <= (*it)[1].get<double>() &&
                    (*it)[1].get<double>() <= hi;
    if (!ok)
    {
      throw InputError(
        m_File, JsonMember(m_Path, key), std::string("expected ") + what + ", got " + ShownJsonValue(&*it));
    }
    field = { { (*it)[0].get<double>(), (*it)[1].get<double>() } };
  }

  /** Accept `key`, read by someone else. */
  void Known(const char * key) { m_Known.push_back(key); }

  /** Two numbers, each in [lo, hi]. */
  void Two(const char * key, std::array<double, 2> & field, double lo, double hi, const char * what)
  {
    m_Known.push_back(key);
    const auto it = m_Object.find(key);
    if (it == m_Object.end())
    {
      return;
    }
    const auto ok = [&](const nlohmann::json & v)
    { return v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() >= lo && v.get<double>() <= hi; };
    if (!it->is_array() || it->size() != 2 || !ok((*it)[0]) || !ok((*it)[1]))
    {
      throw InputError(
        m_File, JsonMember(m_Path, key), std::string("expected ") + what + ", got " + ShownJsonValue(&*it));
    }
    field = { { (*it)[0].get<double>(), (*it)[1].get<double>() } };
  }

  bool Has(const char * key) const { return m_Object.contains(key); }
  const std::string & Path() const { return m_Path; }
  const std::string & File() const { return m_File; }

  /** Refuse keys no call above asked for. */
  void Finish() const
  {
    for (const auto & [key, value] : m_Object.items())
    {
      if (std::find(m_Known.begin(), m_Known.end(), key) == m_Known.end())
      {
        throw InputError(
          m_File, JsonMember(m_Path, key), "unknown key" + NearestSuggestion(key, m_Known, "known keys"));
      }
    }
  }

private:
  const nlohmann::json & m_Object;
  std::string m_File;
  std::string m_Path;
  std::vector<std::string> m_Known;
};

} // namespace vdrr::detail

#endif
