#include "vdrrAngiogramSettingsOptions.h"

#include "vdrrAngiogramSettingsKeys.h"

#include <cstdlib>
#include <type_traits>
#include <variant>

namespace vdrr
{

namespace
{

/** The row's range, checked on the text as given; text that is no number is left to CLI11's own
 * conversion, which says so. */
CLI::Validator
InRange(const AngiogramSettingsKey & row)
{
  return CLI::Validator(
    [&row](std::string & text)
    {
      char * end = nullptr;
      const double value = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || row.range.Contains(value))
      {
        return std::string();
      }
      return "expected " + row.Expected() + ", got " + text;
    },
    row.Expected());
}

} // namespace

std::vector<const CLI::Option *>
AddAngiogramSettingsOptions(CLI::App & app, AngiogramSettings & settings)
{
  std::vector<const CLI::Option *> options;
  for (const AngiogramSettingsKey & row : AngiogramSettingsKeys())
  {
    const std::string help = std::string(row.help) + " [" + row.key + "]";
    std::visit(
      [&](auto field)
      {
        auto & value = field(settings);
        using Value = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<Value, bool>)
        {
          const bool set = row.flagValue;
          options.push_back(app.add_flag_callback(
            row.option, [&value, set]() { value = set; }, help));
        }
        else
        {
          options.push_back(app.add_option(row.option, value, help)->capture_default_str()->check(InRange(row)));
        }
      },
      row.field);
  }
  return options;
}

void
CheckAngiogramSettingsOptions(const AngiogramSettings & settings)
{
  try
  {
    CheckAngiogramSettingsTogether(settings.imaging);
  }
  catch (const InputError & e)
  {
    throw std::invalid_argument(std::string(FindAngiogramSetting(e.Field()).option) + ": " + e.Problem());
  }
}

} // namespace vdrr
