// Every imaging setting at the edges of its range (AngiogramSettingsKeys()), end to end through
// vdrr-angiogram: a value the command line takes is written to settings.json and views.json, and
// `--settings settings.json` reproduces the run bit for bit; a value just outside is refused, in
// one line naming the option (command line) or the file and the key (settings file), and nothing
// is written. One test per setting, so that ctest runs them side by side.
#include "vdrrAngiogramOptions.h"
#include "vdrrAngiogramSettingsKeys.h"
#include "vdrrJsonParser.h"
#include "vdrrJsonWriter.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

namespace
{

namespace fs = std::filesystem;
using vdrr::AngiogramSettingsKey;

/** Runs longer than a few frames are checked through the settings alone (see FramesMax below). */
constexpr unsigned MostFramesRendered = 4;

/** A view of a few pixels: the settings, not the image, are under test. */
const char * const TinyViews = R"({
  "format": "vesseldrr-views/1",
  "detector": { "size": [12, 10], "spacing": [3, 3] },
  "views": [ { "name": "ap", "carm": { "primary_deg": 20, "secondary_deg": -10, "sid": 1200, "sod": 800 } } ]
})";

/** Settings whose edges only make sense with a partner moved out of the way: the white percentile
 * just above 0 needs the black one at 0, and so on. */
const std::map<std::string, std::pair<std::string, double>> Partners = {
  { "display.black_percentile", { "display.white_percentile", 100 } },
  { "display.white_percentile", { "display.black_percentile", 0 } },
  { "display.output_minimum", { "display.output_maximum", 1 } },
  { "display.output_maximum", { "display.output_minimum", 0 } },
};

struct Result
{
  int status = 0;
  std::string err;
};

std::string
ReadText(const fs::path & file)
{
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string
Quoted(const std::string & word)
{
  return "'" + word + "'";
}

Result
RunAngiogram(const std::vector<std::string> & arguments, const fs::path & stderrFile)
{
  std::string command = Quoted(VDRR_ANGIOGRAM);
  for (const auto & a : arguments)
  {
    command += " " + Quoted(a);
  }
  command += " >/dev/null 2>" + Quoted(stderrFile.string());
  const int status = std::system(command.c_str());
  return { WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadText(stderrFile) };
}

/** The text a value is given as: whole numbers as integers, other numbers so that they read back
 * to the same double. */
std::string
ValueText(const AngiogramSettingsKey & row, double value)
{
  char text[64];
  if (row.IsInteger() && value >= 0)
  {
    std::snprintf(text, sizeof text, "%llu", static_cast<unsigned long long>(value));
  }
  else if (row.IsInteger())
  {
    std::snprintf(text, sizeof text, "%lld", static_cast<long long>(value));
  }
  else
  {
    std::snprintf(text, sizeof text, "%.17g", value);
  }
  return text;
}

/** The next value from `from` towards `towards`: the next whole number for an integer setting
 * (or the next double, where whole numbers are further apart than 1). */
double
Step(const AngiogramSettingsKey & row, double from, double towards)
{
  const double next = row.IsInteger() ? from + (towards > from ? 1 : -1) : from;
  return next != from ? next : std::nextafter(from, towards);
}

/** Set a row's field to `value`. */
void
Assign(const AngiogramSettingsKey & row, vdrr::AngiogramSettings & settings, double value)
{
  std::visit([&](auto field) { field(settings) = static_cast<std::decay_t<decltype(field(settings))>>(value); },
             row.field);
}

double
Get(const AngiogramSettingsKey & row, vdrr::AngiogramSettings settings)
{
  double value = 0;
  std::visit([&](auto field) { value = static_cast<double>(field(settings)); }, row.field);
  return value;
}

/** The edges: each end if it is in, the value just inside it, and 0 where it means something. */
std::vector<double>
InsideValues(const AngiogramSettingsKey & row)
{
  const vdrr::ValueRange & r = row.range;
  std::vector<double> values;
  if (r.MinimumIncluded())
  {
    values.push_back(r.Minimum());
  }
  values.push_back(Step(row, r.Minimum(), r.Maximum()));
  values.push_back(Step(row, r.Maximum(), r.Minimum()));
  if (r.MaximumIncluded())
  {
    values.push_back(r.Maximum());
  }
  if (r.ZeroMeans() != nullptr)
  {
    values.push_back(0);
  }
  return values;
}

/** Just outside each end: the end itself where it is open. */
std::vector<double>
OutsideValues(const AngiogramSettingsKey & row)
{
  const vdrr::ValueRange & r = row.range;
  std::vector<double> values;
  values.push_back(r.MinimumIncluded() ? Step(row, r.Minimum(), -vdrr::ValueRange::Infinity) : r.Minimum());
  values.push_back(r.MaximumIncluded() ? Step(row, r.Maximum(), vdrr::ValueRange::Infinity) : r.Maximum());
  if (r.ZeroMeans() != nullptr)
  {
    values.push_back(std::nextafter(0.0, 1.0));
  }
  return values;
}

std::vector<fs::path>
FilesUnder(const fs::path & directory)
{
  std::vector<fs::path> files;
  for (const auto & entry : fs::recursive_directory_iterator(directory))
  {
    if (entry.is_regular_file())
    {
      files.push_back(fs::relative(entry.path(), directory));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

void
ExpectOneLineRefusal(const Result & result, const std::string & mustName, const fs::path & output)
{
  EXPECT_NE(result.status, 0);
  std::string line = result.err;
  while (!line.empty() && line.back() == '\n')
  {
    line.pop_back();
  }
  EXPECT_EQ(line.find('\n'), std::string::npos) << result.err;
  EXPECT_NE(line.find(mustName), std::string::npos) << "the message does not name " << mustName << ": " << line;
  EXPECT_TRUE(!fs::exists(output) || fs::is_empty(output)) << output << " was written by a refused run";
}

class SettingsEdges : public ::testing::TestWithParam<std::size_t>
{
protected:
  void SetUp() override
  {
    m_Row = &vdrr::AngiogramSettingsKeys()[GetParam()];
    std::string name = m_Row->key;
    std::replace(name.begin(), name.end(), '.', '-');
    // One directory per test and row: ctest runs a row's tests at once, in separate processes.
    const std::string test = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    m_Directory = fs::path(VDRR_TEST_OUTPUT_DIR) / "settings-edges" / name / test.substr(0, test.find('/'));
    fs::remove_all(m_Directory);
    fs::create_directories(m_Directory);
    m_Views = m_Directory / "tiny.views.json";
    std::ofstream(m_Views) << TinyViews;
  }

  /** The command line of a still frame; for the sequence's settings a short run of two frames with
   * the heart beating, so that the bolus and the motion show in the images. `extra` sets the
   * setting under test. (Still frames elsewhere: a run holds the first frame's window, and the
   * display refuses to hold the empty window of a blank first frame, as a single energy of 10 keV
   * through the thorax gives; that is the display's business, not the settings'.) */
  std::vector<std::string> Arguments(const fs::path & output, const std::vector<std::string> & extra) const
  {
    const std::string key = m_Row->key;
    std::vector<std::string> arguments = { VDRR_LCA_SCENE, "--views", m_Views.string(), "-o", output.string() };
    if (key.rfind("sequence.", 0) == 0 && key != "sequence.frames")
    {
      arguments.insert(arguments.end(), { "--frames", "2" });
    }
    if (key.rfind("sequence.", 0) == 0 && key != "sequence.motion.enabled")
    {
      arguments.push_back("--motion");
    }
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return arguments;
  }

  std::vector<std::string> Setting(const std::string & value) const
  {
    std::vector<std::string> extra;
    if (m_Row->IsBoolean())
    {
      extra.push_back(m_Row->option);
    }
    else
    {
      extra = { m_Row->option, value };
    }
    const auto partner = Partners.find(m_Row->key);
    if (partner != Partners.end())
    {
      const AngiogramSettingsKey & other = vdrr::FindAngiogramSetting(partner->second.first);
      extra.insert(extra.end(), { other.option, ValueText(other, partner->second.second) });
    }
    return extra;
  }

  /** Run with the value, read its settings.json back, run again from it: the same files, byte for byte. */
  void ExpectReproduced(const std::string & label, const std::vector<std::string> & extra)
  {
    SCOPED_TRACE(std::string(m_Row->key) + " = " + label);
    const fs::path first = m_Directory / ("run-" + std::to_string(m_Runs));
    const fs::path again = m_Directory / ("again-" + std::to_string(m_Runs));
    ++m_Runs;
    const Result run = RunAngiogram(Arguments(first, extra), m_Directory / "stderr.txt");
    ASSERT_EQ(run.status, 0) << run.err;
    ASSERT_TRUE(fs::exists(first / "settings.json"));
    ASSERT_TRUE(fs::exists(first / "views.json"));
    const Result rerun = RunAngiogram({ VDRR_LCA_SCENE,
                                        "--views",
                                        (first / "views.json").string(),
                                        "--settings",
                                        (first / "settings.json").string(),
                                        "-o",
                                        again.string() },
                                      m_Directory / "stderr.txt");
    ASSERT_EQ(rerun.status, 0) << rerun.err;
    const std::vector<fs::path> files = FilesUnder(first);
    ASSERT_EQ(files, FilesUnder(again));
    for (const fs::path & file : files)
    {
      EXPECT_TRUE(ReadText(first / file) == ReadText(again / file)) << file << " differs between the runs";
    }
    fs::remove_all(first);
    fs::remove_all(again);
  }

  const AngiogramSettingsKey * m_Row = nullptr;
  fs::path m_Directory;
  fs::path m_Views;
  int m_Runs = 0;
};

TEST_P(SettingsEdges, ValuesInsideReproduceTheRunFromItsSettings)
{
  if (m_Row->IsBoolean())
  {
    ExpectReproduced(m_Row->option, Setting(""));
    return;
  }
  for (const double value : InsideValues(*m_Row))
  {
    const std::string text = ValueText(*m_Row, value);
    vdrr::AngiogramSettings settings;
    Assign(*m_Row, settings, value);
    const auto partner = Partners.find(m_Row->key);
    if (partner != Partners.end())
    {
      Assign(vdrr::FindAngiogramSetting(partner->second.first), settings, partner->second.second);
    }
    try
    {
      vdrr::CheckAngiogramSettingsTogether(settings.imaging);
    }
    catch (const vdrr::InputError & e)
    {
      // In the row's range but not with the others (a depth of 12 bits): refused all the same.
      SCOPED_TRACE(std::string(m_Row->key) + " = " + text);
      const fs::path output = m_Directory / "refused";
      ExpectOneLineRefusal(RunAngiogram(Arguments(output, Setting(text)), m_Directory / "stderr.txt"),
                           std::string(vdrr::FindAngiogramSetting(e.Field()).option) + ": expected",
                           output);
      continue;
    }
    // The settings file holds the very value the command line was given.
    const vdrr::AngiogramSettings back = vdrr::ParseAngiogramSettings(
      vdrr::ParseJsonText(vdrr::JsonText(vdrr::AngiogramSettingsToJson(settings)), "s"), "s", "");
    EXPECT_TRUE(Get(*m_Row, back) == value) << text;
    if (std::string(m_Row->key) == "sequence.frames" && value > MostFramesRendered)
    {
      continue; // thousands of frames: read and written above, not rendered
    }
    ExpectReproduced(text, Setting(text));
  }
}

TEST_P(SettingsEdges, ValuesJustOutsideAreRefusedInOneLine)
{
  // A settings file the application wrote itself, to spoil one value of.
  const fs::path good = m_Directory / "good";
  const Result run = RunAngiogram(Arguments(good, {}), m_Directory / "stderr.txt");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json settings = vdrr::ReadJsonFile((good / "settings.json").string());
  const fs::path output = m_Directory / "refused";
  const auto expectFileRefused = [&](const std::string & text, const std::string & expected)
  {
    nlohmann::json spoilt = settings;
    std::string pointer = m_Row->key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    spoilt[nlohmann::json::json_pointer("/" + pointer)] = nlohmann::json::parse(text);
    const fs::path file = m_Directory / "spoilt.settings.json";
    std::ofstream(file) << spoilt.dump(2);
    ExpectOneLineRefusal(
      RunAngiogram({ VDRR_LCA_SCENE, "--views", m_Views.string(), "--settings", file.string(), "-o", output.string() },
                   m_Directory / "stderr.txt"),
      "spoilt.settings.json: " + std::string(m_Row->key) + ": expected " + expected,
      output);
  };
  if (m_Row->IsBoolean())
  {
    // A flag has no value on the command line; in a file, anything but true or false is refused.
    for (const std::string text : { "1", "0", "\"true\"", "null" })
    {
      SCOPED_TRACE(std::string(m_Row->key) + " = " + text);
      expectFileRefused(text, "true or false");
    }
    return;
  }
  for (const double value : OutsideValues(*m_Row))
  {
    const std::string text = ValueText(*m_Row, value);
    SCOPED_TRACE(std::string(m_Row->key) + " = " + text);
    ExpectOneLineRefusal(RunAngiogram(Arguments(output, Setting(text)), m_Directory / "stderr.txt"),
                         std::string(m_Row->option) + ": expected",
                         output);
    expectFileRefused(text, "");
  }
}

INSTANTIATE_TEST_SUITE_P(AllSettings,
                         SettingsEdges,
                         ::testing::Range<std::size_t>(0, vdrr::AngiogramSettingsKeys().size()),
                         [](const ::testing::TestParamInfo<std::size_t> & info)
                         {
                           std::string name = vdrr::AngiogramSettingsKeys()[info.param].key;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

} // namespace
