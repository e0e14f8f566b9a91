// The JSON layer's pieces on their own: the range's words, the typed reader's messages and the
// writer's key order and exact numbers.
#include "vdrrJsonObjectReader.h"
#include "vdrrJsonParser.h"
#include "vdrrJsonWriter.h"
#include "vdrrValueRange.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{

using vdrr::ValueRange;

std::string
ReadMessage(const std::string & text, const std::function<void(vdrr::JsonObjectReader &)> & read)
{
  const nlohmann::json document = vdrr::ParseJsonText(text, "f.json");
  try
  {
    vdrr::JsonObjectReader r(document, "f.json", "");
    read(r);
    r.Finish();
  }
  catch (const vdrr::InputError & e)
  {
    return e.what();
  }
  return "";
}

TEST(ValueRange, DescribesEachKindOfInterval)
{
  EXPECT_EQ(ValueRange::Closed(0, 0.95).Describe("a fraction"), "a fraction in [0, 0.95]");
  EXPECT_EQ(ValueRange::LeftOpen(20, 150).Describe("a tube voltage", "kV"), "a tube voltage in (20, 150] kV");
  EXPECT_EQ(ValueRange::RightOpen(0, 1).Describe("a grey level"), "a grey level in [0, 1)");
  EXPECT_EQ(ValueRange::Closed(0, 1e9).Describe("quanta"), "quanta in [0, 1e9]");
  EXPECT_EQ(ValueRange::Above(0).Describe("a speed", "mm/s"), "a positive speed in mm/s");
  EXPECT_EQ(ValueRange::AtLeast(0).Describe("a number"), "a non-negative number");
  EXPECT_EQ(ValueRange::AtLeast(1).Describe("a duration", "s"), "a duration >= 1 s");
  EXPECT_EQ(ValueRange::Finite().Describe("a number"), "a finite number");
  EXPECT_EQ(ValueRange::Closed(10, 150).OrZero("the spectrum").Describe("a single energy", "keV"),
            "0 (the spectrum) or a single energy in [10, 150] keV");
}

TEST(ValueRange, ContainsItsEdgesOnlyWhereClosed)
{
  const ValueRange r = ValueRange::LeftOpen(0, 1);
  EXPECT_FALSE(r.Contains(0));
  EXPECT_TRUE(r.Contains(std::nextafter(0.0, 1.0)));
  EXPECT_TRUE(r.Contains(1));
  EXPECT_FALSE(r.Contains(std::nextafter(1.0, 2.0)));
  EXPECT_FALSE(r.Contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(ValueRange::Finite().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(ValueRange::Closed(0, 10).Integers().Contains(2.5));
  EXPECT_TRUE(ValueRange::Closed(10, 150).OrZero("off").Contains(0));
  EXPECT_FALSE(ValueRange::Closed(10, 150).OrZero("off").Contains(5));
}

TEST(ValueRange, RequireInRangeNamesTheFieldAndTheValue)
{
  try
  {
    vdrr::RequireInRange("detector.scatter_fraction", 0.97, ValueRange::Closed(0, 0.95), "a fraction");
    FAIL() << "0.97 accepted";
  }
  catch (const vdrr::InputError & e)
  {
    EXPECT_EQ(e.Field(), "detector.scatter_fraction");
    EXPECT_EQ(e.Problem(), "expected a fraction in [0, 0.95], got 0.97");
  }
  EXPECT_NO_THROW(vdrr::RequireInRange("x", 0.95, ValueRange::Closed(0, 0.95), "a fraction"));
}

TEST(JsonObjectReader, ReadsMembersAndRefusesWhatIsWrongInOneLine)
{
  double fraction = 0;
  unsigned count = 0;
  const ValueRange unit = ValueRange::Closed(0, 1);
  EXPECT_EQ(ReadMessage(R"({"a": {"f": 0.5}, "n": 3})",
                        [&](vdrr::JsonObjectReader & r)
                        {
                          r.Object("a", [&](vdrr::JsonObjectReader & a) { a.Number("f", fraction, unit, "a unit"); });
                          r.Count("n", count, ValueRange::Closed(0, 9).Integers(), "a digit");
                        }),
            "");
  EXPECT_EQ(fraction, 0.5);
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(ReadMessage(R"({"a": {"f": 2}})",
                        [&](vdrr::JsonObjectReader & r) {
                          r.Object("a", [&](vdrr::JsonObjectReader & a) { a.Number("f", fraction, unit, "a unit"); });
                        }),
            "f.json: a.f: expected a unit, got 2");
  EXPECT_EQ(ReadMessage(R"({"n": 2.5})",
                        [&](vdrr::JsonObjectReader & r)
                        { r.Count("n", count, ValueRange::Closed(0, 9).Integers(), "a digit"); }),
            "f.json: n: expected a digit, got 2.5");
  EXPECT_EQ(ReadMessage(R"({"cuont": 1})",
                        [&](vdrr::JsonObjectReader & r)
                        { r.Count("count", count, ValueRange::Closed(0, 9).Integers(), "a digit"); }),
            "f.json: unknown key \"cuont\" (did you mean \"count\"?)");
}

TEST(JsonWriter, KeepsTheKeyOrderAndReadsBackExactly)
{
  nlohmann::ordered_json document;
  document["format"] = "x/1";
  document["zeta"] = 0.1;
  document["alpha"] = nlohmann::ordered_json::array({ 1.0 / 3.0, 2, 3 });
  const std::string text = vdrr::JsonText(document);
  EXPECT_LT(text.find("\"format\""), text.find("\"zeta\""));
  EXPECT_LT(text.find("\"zeta\""), text.find("\"alpha\""));
  EXPECT_NE(text.find("[0.3333333333333333, 2, 3]"), std::string::npos) << text;
  const nlohmann::json back = vdrr::ParseJsonText(text, "x.json");
  EXPECT_EQ(back["alpha"][0].get<double>(), 1.0 / 3.0);
  EXPECT_EQ(back["zeta"].get<double>(), 0.1);
}

} // namespace
