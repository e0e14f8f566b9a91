#include "vdrrAngiogramOptions.h"

#include "vdrrAngiogramSettingsKeys.h"
#include "vdrrInputError.h"
#include "vdrrJsonObjectReader.h"

#include <algorithm>
#include <type_traits>
#include <variant>
#include <vector>

namespace vdrr
{

void
SequenceParameters::Validate() const
{
  RequireAngiogramSetting("sequence.frames", frames);
  RequireAngiogramSetting("sequence.frame_rate", frameRate);
  RequireAngiogramSetting("sequence.start_time", startTime);
  bolus.Validate();
  cardiac.Validate();
}

namespace
{

using Row = AngiogramSettingsKey;

/** The rows under `prefix` ("" for the top, "sequence.bolus." ...), read from one object: leaves
 * by their kind and range, groups (`beam`, `sequence.motion`) as objects of their own. */
void
ReadGroup(JsonObjectReader & r, const std::string & prefix, AngiogramSettings & s)
{
  std::vector<std::string> groups;
  for (const Row & row : AngiogramSettingsKeys())
  {
    const std::string key = row.key;
    if (key.rfind(prefix, 0) != 0)
    {
      continue;
    }
    const std::string rest = key.substr(prefix.size());
    const auto dot = rest.find('.');
    if (dot != std::string::npos)
    {
      const std::string group = rest.substr(0, dot);
      if (std::find(groups.begin(), groups.end(), group) == groups.end())
      {
        groups.push_back(group);
        r.Object(group.c_str(), [&](JsonObjectReader & inner) { ReadGroup(inner, prefix + group + ".", s); });
      }
      continue;
    }
    const std::string expected = row.Expected();
    std::visit(
      [&](auto field)
      {
        auto & value = field(s);
        using Value = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<Value, bool>)
        {
          r.Boolean(rest.c_str(), value);
        }
        else if constexpr (std::is_same_v<Value, double>)
        {
          r.Number(rest.c_str(), value, row.range, expected);
        }
        else
        {
          r.Count(rest.c_str(), value, row.range, expected);
        }
      },
      row.field);
  }
}

/** `settings` as ordered_json under `prefix`, in the rows' order. */
void
WriteRow(nlohmann::ordered_json & document, const std::string & key, AngiogramSettings & s, const Row & row)
{
  const auto dot = key.find('.');
  if (dot != std::string::npos)
  {
    WriteRow(document[key.substr(0, dot)], key.substr(dot + 1), s, row);
    return;
  }
  std::visit([&](auto field) { document[key] = field(s); }, row.field);
}

} // namespace

AngiogramSettings
ParseAngiogramSettings(const nlohmann::json & document,
                       const std::string & file,
                       const std::string & path,
                       AngiogramSettings s)
{
  JsonObjectReader r(document, file, path);
  ReadGroup(r, "", s);
  r.Finish();
  try
  {
    s.imaging.Validate(); // with CheckAngiogramSettingsTogether
    s.sequence.Validate();
    s.catheter.Validate();
    s.guidewire.Validate();
  }
  catch (const InputError & e)
  {
    // The parameters' own checks name their field but no file.
    throw e.In(file, path);
  }
  catch (const std::invalid_argument & e)
  {
    throw InputError(file, path, e.what());
  }
  return s;
}

nlohmann::ordered_json
AngiogramSettingsToJson(const AngiogramSettings & settings)
{
  AngiogramSettings s = settings;
  nlohmann::ordered_json document = nlohmann::ordered_json::object();
  for (const Row & row : AngiogramSettingsKeys())
  {
    WriteRow(document, row.key, s, row);
  }
  return document;
}

} // namespace vdrr
