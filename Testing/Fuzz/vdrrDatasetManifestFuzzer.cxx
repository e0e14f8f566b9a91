// libFuzzer target: dataset manifests through vdrr::ReadDatasetManifest (the vdrr-dataset path:
// JSON syntax, every key and range, the imaging settings block, the views it draws), then the imaging
// settings' round trip through AngiogramSettingsToJson.
#include "vdrrDataset.h"
#include "vdrrFuzzCommon.h"

extern "C" int
LLVMFuzzerTestOneInput(const std::uint8_t * data, std::size_t size)
{
  static const vdrr::fuzz::InputFile input(".dataset.json");
  const std::string & file = input.Write(data, size);
  vdrr::DatasetManifest manifest;
  if (!vdrr::fuzz::AcceptOrReject("ReadDatasetManifest", [&] { manifest = vdrr::ReadDatasetManifest(file); }))
  {
    return 0;
  }
  // What the reader accepts, the writer must write in a form the reader accepts again, unchanged
  // (keys in the same order too).
  const nlohmann::ordered_json written = vdrr::AngiogramSettingsToJson(manifest.imaging);
  vdrr::AngiogramSettings again;
  if (!vdrr::fuzz::AcceptOrReject("ParseAngiogramSettings(AngiogramSettingsToJson(settings))",
                                  [&] { again = vdrr::ParseAngiogramSettings(written, "round-trip", "imaging"); }))
  {
    vdrr::fuzz::Finding("accepted imaging settings do not read back from AngiogramSettingsToJson");
  }
  if (vdrr::AngiogramSettingsToJson(again) != written)
  {
    vdrr::fuzz::Finding("imaging settings change in a round trip through AngiogramSettingsToJson");
  }
  return 0;
}
