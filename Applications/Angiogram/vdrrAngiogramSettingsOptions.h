#ifndef vdrrAngiogramSettingsOptions_h
#define vdrrAngiogramSettingsOptions_h

#include "vdrrAngiogramOptions.h"

#include <CLI/CLI.hpp>
#include <vector>

namespace vdrr
{

/** The command line of the imaging settings, made from AngiogramSettingsKeys(): one option per row
 * (`--scatter` sets detector.scatter_fraction), each checked against the row's range as CLI11
 * parses it, so that what the command line takes its own settings.json gives back, and what a
 * settings file refuses the command line refuses too, in one line naming the option and the value:
 * `--scatter: expected a fraction in [0, 0.95], got 0.97`. Booleans are flags (`--no-noise`).
 * Returns the options added, for refusing them beside `--settings`. */
std::vector<const CLI::Option *> AddAngiogramSettingsOptions(CLI::App & app, AngiogramSettings & settings);

/** CheckAngiogramSettingsTogether, the message naming the option instead of the key
 * (`--white-percentile: expected a percentile in (50, 100], got 40`). Throws
 * std::invalid_argument. */
void CheckAngiogramSettingsOptions(const AngiogramSettings & settings);

} // namespace vdrr

#endif
