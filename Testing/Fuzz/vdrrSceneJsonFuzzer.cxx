// libFuzzer target: `*.scene.json` through vdrr::ReadSceneFile (the applications' path: JSON syntax,
// duplicate keys, the format), then the scene's round trip through SceneToJson, then its geometry.
#include "vdrrFuzzCommon.h"
#include "vdrrSceneJson.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const vdrr::fuzz::InputFile input(".scene.json");
  const std::string & file = input.Write(data, size);
  vdrr::SceneFile scene;
  if (!vdrr::fuzz::AcceptOrReject("ReadSceneFile", [&] { scene = vdrr::ReadSceneFile(file); }))
  {
    return 0;
  }
  // What the reader accepts, the writer must write in a form the reader accepts again.
  if (!vdrr::fuzz::AcceptOrReject("ParseSceneJson(SceneToJson(scene))",
                                  [&]
                                  { vdrr::ParseSceneJson(vdrr::SceneToJson(scene.scene, scene.views), "round-trip"); }))
  {
    vdrr::fuzz::Finding("an accepted scene does not read back from SceneToJson");
  }
  vdrr::fuzz::CompileScene(scene.scene);
  return 0;
}
