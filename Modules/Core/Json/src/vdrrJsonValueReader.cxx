#include "vdrrJsonValueReader.h"

#include "vdrrInputError.h"
#include "vdrrJsonDiagnostics.h"

#include <algorithm>

namespace vdrr
{

using nlohmann::json;

JsonValueReader::JsonValueReader(std::string file)
  : m_File(std::move(file))
{
}

void
JsonValueReader::Fail(const std::string & path, const std::string & expected, const json * value) const
{
  if (value == nullptr)
  {
    throw InputError(m_File, path, "missing: expected " + expected);
  }
  throw InputError(m_File, path, "expected " + expected + ", got " + ShownJsonValue(value));
}

void
JsonValueReader::Fail(const std::string & path, const std::string & problem) const
{
  throw InputError(m_File, path, problem);
}

const json *
JsonValueReader::Get(const json & object, const char * key)
{
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const json &
JsonValueReader::Required(const json & object, const std::string & path, const char * key) const
{
  const json * value = Get(object, key);
  if (value == nullptr)
  {
    Fail(JsonMember(path, key), "missing");
  }
  return *value;
}

const json &
JsonValueReader::Object(const json * value,
                        const std::string & path,
                        const std::string & expected,
                        std::initializer_list<const char *> known) const
{
  if (value == nullptr || !value->is_object())
  {
    Fail(path, expected, value);
  }
  const std::vector<std::string> knownKeys(known.begin(), known.end());
  for (const auto & item : value->items())
  {
    if (std::find(knownKeys.begin(), knownKeys.end(), item.key()) == knownKeys.end())
    {
      Fail(path, "unknown key " + JsonQuoted(item.key()) + NearestSuggestion(item.key(), knownKeys, "known keys"));
    }
  }
  return *value;
}

double
JsonValueReader::Number(const json * value,
                        const std::string & path,
                        const ValueRange & range,
                        const std::string & noun,
                        const std::string & unit) const
{
  if (value == nullptr || !value->is_number() || !range.Contains(value->get<double>()))
  {
    Fail(path, range.Describe(noun, unit), value);
  }
  return value->get<double>();
}

bool
JsonValueReader::Boolean(const json * value, const std::string & path) const
{
  if (value == nullptr || !value->is_boolean())
  {
    Fail(path, "true or false", value);
  }
  return value->get<bool>();
}

std::string
JsonValueReader::String(const json * value, const std::string & path, bool nonEmpty) const
{
  if (value == nullptr || !value->is_string() || (nonEmpty && value->get_ref<const std::string &>().empty()))
  {
    Fail(path, nonEmpty ? "a non-empty string" : "a string", value);
  }
  return value->get<std::string>();
}

std::size_t
JsonValueReader::Choice(const json * value, const std::string & path, const std::vector<std::string> & choices) const
{
  std::string expected = "one of ";
  for (std::size_t i = 0; i < choices.size(); ++i)
  {
    expected += (i == 0 ? "" : ", ") + JsonQuoted(choices[i]);
  }
  if (value == nullptr || !value->is_string())
  {
    Fail(path, expected, value);
  }
  const auto & text = value->get_ref<const std::string &>();
  const auto it = std::find(choices.begin(), choices.end(), text);
  if (it == choices.end())
  {
    Fail(path, "expected " + expected + ", got " + ShownJsonValue(value) + NearestSuggestion(text, choices, "choices"));
  }
  return static_cast<std::size_t>(it - choices.begin());
}

const json &
JsonValueReader::Array(const json * value,
                       const std::string & path,
                       std::size_t minimum,
                       std::size_t maximum,
                       const std::string & expected) const
{
  if (value == nullptr || !value->is_array() || value->size() < minimum || value->size() > maximum)
  {
    Fail(path, expected, value);
  }
  return *value;
}

std::vector<double>
JsonValueReader::Numbers(const json * value, const std::string & path, std::size_t count) const
{
  const json & a = Array(value, path, count, count, "an array of " + std::to_string(count) + " numbers");
  std::vector<double> numbers;
  for (std::size_t i = 0; i < count; ++i)
  {
    numbers.push_back(Number(&a[i], JsonElement(path, i), ValueRange::Finite()));
  }
  return numbers;
}

Eigen::Vector2d
JsonValueReader::Vector2(const json * value, const std::string & path) const
{
  const std::vector<double> n = Numbers(value, path, 2);
  return { n[0], n[1] };
}

Eigen::Vector3d
JsonValueReader::Vector3(const json * value, const std::string & path) const
{
  const std::vector<double> n = Numbers(value, path, 3);
  return { n[0], n[1], n[2] };
}

} // namespace vdrr
