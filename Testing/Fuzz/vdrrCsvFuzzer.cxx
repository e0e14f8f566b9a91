// libFuzzer target: CSV centreline tables through vdrr::ParseCsv (the text reader ReadCsvFile
// calls), then the table's round trip through CsvText, then its geometry.
#include "vdrrFuzzCommon.h"
#include "vdrrVesselFormats.h"

#include <sstream>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  std::istringstream in(std::string(reinterpret_cast<const char *>(data), size));
  vdrr::Scene scene;
  if (!vdrr::fuzz::AcceptOrReject("ParseCsv", [&] { scene = vdrr::ParseCsv(in, "fuzz.csv"); }))
  {
    return 0;
  }
  if (!vdrr::fuzz::AcceptOrReject("ParseCsv(CsvText(scene))",
                                  [&]
                                  {
                                    std::istringstream text(vdrr::CsvText(scene));
                                    vdrr::ParseCsv(text, "round-trip.csv");
                                  }))
  {
    vdrr::fuzz::Finding("an accepted CSV table does not read back from CsvText");
  }
  vdrr::fuzz::CompileScene(scene);
  return 0;
}
