// libFuzzer target: SWC through vdrr::ParseSwc (the text reader ReadSwcFile calls), then the
// tree's round trip through SwcText, then its geometry. Units come from the file's header (no
// option), as in a plain `vdrr-convert tree.swc ...`.
#include "vdrrFuzzCommon.h"
#include "vdrrVesselFormats.h"

#include <sstream>

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  std::istringstream in(std::string(reinterpret_cast<const char *>(data), size));
  vdrr::Scene scene;
  if (!vdrr::fuzz::AcceptOrReject("ParseSwc", [&] { scene = vdrr::ParseSwc(in, "fuzz.swc"); }))
  {
    return 0;
  }
  // What the reader accepts, the writer must write in a form the reader accepts again.
  if (!vdrr::fuzz::AcceptOrReject("ParseSwc(SwcText(scene))",
                                  [&]
                                  {
                                    std::istringstream text(vdrr::SwcText(scene));
                                    vdrr::ParseSwc(text, "round-trip.swc");
                                  }))
  {
    vdrr::fuzz::Finding("an accepted SWC tree does not read back from SwcText");
  }
  vdrr::fuzz::CompileScene(scene);
  return 0;
}
