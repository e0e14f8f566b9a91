// libFuzzer target: `*.views.json` through vdrr::ReadViewsFile, then the views' round trip
// through ViewsToJson.
#include "vdrrFuzzCommon.h"
#include "vdrrViewsJson.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const vdrr::fuzz::InputFile input(".views.json");
  const std::string & file = input.Write(data, size);
  vdrr::ProjectionGeometry views;
  if (!vdrr::fuzz::AcceptOrReject("ReadViewsFile", [&] { views = vdrr::ReadViewsFile(file); }))
  {
    return 0;
  }
  if (!vdrr::fuzz::AcceptOrReject("ParseViewsJson(ViewsToJson(views))",
                                  [&] { vdrr::ParseViewsJson(vdrr::ViewsToJson(views), "round-trip"); }))
  {
    vdrr::fuzz::Finding("accepted views do not read back from ViewsToJson");
  }
  return 0;
}
