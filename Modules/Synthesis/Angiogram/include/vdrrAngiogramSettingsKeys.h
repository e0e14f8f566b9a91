#ifndef vdrrAngiogramSettingsKeys_h
#define vdrrAngiogramSettingsKeys_h

#include "vdrrAngiogramOptions.h"
#include "vdrrValueRange.h"

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace vdrr
{

/** \struct AngiogramSettingsKey
 * \brief One imaging setting, declared once: its key in `settings.json` (and a dataset manifest's
 * `imaging` block), its command-line option, the values it may take and the field it sets.
 *
 * The settings reader, the settings writer and the command line of vdrr-angiogram all walk
 * AngiogramSettingsKeys(), so that a value the command line takes is a value its own settings.json
 * gives back, under the same limits and in the same words; a new setting is one more row.
 */
struct AngiogramSettingsKey
{
  /** Where the field lives in the settings; captureless lambdas, one per row. */
  using Field = std::variant<double & (*)(AngiogramSettings &),
                             unsigned & (*)(AngiogramSettings &),
                             std::uint64_t & (*)(AngiogramSettings &),
                             bool & (*)(AngiogramSettings &)>;

  const char * key;    ///< JSON path in the settings, `detector.scatter_fraction`; the writer's key order
  const char * option; ///< `--scatter`; for a boolean, a flag that sets `flagValue`
  const char * help;   ///< the command line's help text
  const char * noun;   ///< what the value is, for messages: "a fraction"
  const char * unit;   ///< "kV", "mm", or "" for none
  ValueRange range;    ///< numbers only; whole numbers for the integer fields
  Field field;
  bool flagValue = true; ///< booleans: what the option sets (`--no-noise` sets false)

  /** `expected ...` as the messages say it: `a fraction in [0, 0.95]`. */
  std::string Expected() const { return range.Describe(noun, unit); }
  bool IsBoolean() const { return std::holds_alternative<bool & (*)(AngiogramSettings &)>(field); }
  bool IsInteger() const { return range.IsInteger(); }
};

/** Every setting, in the order the settings documents list them (the writer's key order). */
const std::vector<AngiogramSettingsKey> & AngiogramSettingsKeys();

/** The row of `key` (a JSON path such as `display.gamma`); throws std::out_of_range for none. */
const AngiogramSettingsKey & FindAngiogramSetting(const std::string & key);

/** Check one value against its row (`sequence.bolus.velocity_mm_per_s`): the Validate() of the
 * parameter structs the settings fill (sequence, bolus, cardiac motion) use the table's limits and
 * words, so that a struct set in code and a settings file are held to the same ranges. Throws
 * InputError("", key, "expected <row's range>, got <value>"). */
void RequireAngiogramSetting(const char * key, double value);

/** The rules between imaging settings, which no single row can say: the white percentile above the
 * black one and the white grey level above the black one (ranges whose lower end is the partner,
 * XADisplayRanges), a depth of 8 or 16 bits. Throws InputError("", key, problem) naming the later
 * key; readers re-home it with In(). AngiogramParameters::Validate() checks them too. */
void CheckAngiogramSettingsTogether(const AngiogramParameters & imaging);

} // namespace vdrr

#endif
