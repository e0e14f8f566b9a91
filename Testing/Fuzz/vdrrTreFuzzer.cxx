// libFuzzer target: TubeTK `.tre` through vdrr::ReadTreFile (ITK's MetaIO SpatialObjectReader, then
// the tube checks and the junction extension), then the tree's geometry.
#include "vdrrFuzzCommon.h"
#include "vdrrVesselFormats.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const vdrr::fuzz::InputFile input(".tre");
  const std::string & file = input.Write(data, size);
  vdrr::Scene scene;
  if (!vdrr::fuzz::AcceptOrReject("ReadTreFile", [&] { scene = vdrr::ReadTreFile(file); }))
  {
    return 0;
  }
  vdrr::fuzz::CompileScene(scene);
  return 0;
}
