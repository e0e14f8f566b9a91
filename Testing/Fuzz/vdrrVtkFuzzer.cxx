// libFuzzer target: VTK polyline centrelines through vdrr::ParseVtk (legacy .vtk) or
// vdrr::ParseVtp (XML .vtp, when the input starts with '<'), then the tree's geometry. Both readers
// decode binary blocks, base64 and zlib streams whose sizes the file itself announces.
#include "vdrrFuzzCommon.h"
#include "vdrrVesselFormats.h"

#include <string>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char *>(data), size);
  vdrr::VesselReadOptions options;
  options.warning = [](const std::string &) {};
  vdrr::Scene scene;
  const bool xml = !text.empty() && text[0] == '<';
  if (!vdrr::fuzz::AcceptOrReject(
        xml ? "ParseVtp" : "ParseVtk",
        [&] { scene = xml ? vdrr::ParseVtp(text, "fuzz.vtp", options) : vdrr::ParseVtk(text, "fuzz.vtk", options); }))
  {
    return 0;
  }
  vdrr::fuzz::CompileScene(scene);
  return 0;
}
