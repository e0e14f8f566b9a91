// libFuzzer target: RTK geometry XML through vdrr::ReadRtkGeometryFile (ITK's expat-based XML
// reader, then the RTK parameters), then the views' round trip through ViewsToJson.
#include "vdrrFuzzCommon.h"
#include "vdrrRtkGeometryXml.h"
#include "vdrrViewsJson.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const vdrr::fuzz::InputFile input(".xml");
  const std::string & file = input.Write(data, size);
  const vdrr::DetectorSpec detector; // RTK's file has no pixel grid: the applications' default
  vdrr::ProjectionGeometry views;
  if (!vdrr::fuzz::AcceptOrReject("ReadRtkGeometryFile", [&] { views = vdrr::ReadRtkGeometryFile(file, detector); }))
  {
    return 0;
  }
  if (!vdrr::fuzz::AcceptOrReject("ParseViewsJson(ViewsToJson(views))",
                                  [&] { vdrr::ParseViewsJson(vdrr::ViewsToJson(views), "round-trip"); }))
  {
    vdrr::fuzz::Finding("accepted RTK views do not read back from ViewsToJson");
  }
  return 0;
}
