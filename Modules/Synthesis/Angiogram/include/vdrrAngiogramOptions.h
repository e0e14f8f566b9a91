#ifndef vdrrAngiogramOptions_h
#define vdrrAngiogramOptions_h

#include "vdrrAngiogramRenderer.h"
#include "vdrrCardiacMotion.h"
#include "vdrrContrastBolus.h"
#include "vdrrGuidewire.h"
#include "vdrrGuidingCatheter.h"

#include <nlohmann/json.hpp>
#include <string>

namespace vdrr
{

/** A run of frames: the bolus along the tree and, optionally, the heart beating. */
struct SequenceParameters
{
  unsigned frames = 0;   ///< 0: one still frame with the tree full of contrast
  double frameRate = 15; ///< frames per second (clinical coronary cine: 7.5 to 30)
  double startTime = 0;  ///< s, time of the first frame
  BolusParameters bolus;
  bool motion = false;
  CardiacMotionParameters cardiac;
  HeartModel heart;

  void Validate() const;
};

/** Everything `vdrr-angiogram` and a dataset manifest's "imaging" block set. */
struct AngiogramSettings
{
  AngiogramParameters imaging;
  SequenceParameters sequence;
  CatheterParameters catheter;   ///< the guiding catheter the contrast is injected through
  GuidewireParameters guidewire; ///< a coronary guidewire down the longest path (off by default)
  double concentration = 300;    ///< mg iodine / ml in the vessels of a still frame
  /** Inhomogeneous filling (ApplyContrastMixing): each vessel's iodine varies along it and between
   * branches by up to this fraction; 0 (the default) fills every vessel evenly. */
  double contrastMixing = 0;
  bool labels = true;
  /** mg/cm²: the vessel mask (and the segment map) only where the view's projected iodine reaches
   * this mass thickness; 0 marks every pixel whose ray meets a lumen. Annotators of real frames
   * mark the vessels they see, not sub-millimetre branches or a lumen's grazing edge: 30 mg/cm² is
   * 1 mm of lumen at 300 mg/ml (Data/Realism/README.md, sim-to-real). */
  double maskMinIodine = 0;
  std::uint32_t seed = 1; ///< noise of the first frame; frame f, view v: seed + 1000·f + v
};

/** Read the settings from JSON (the manifest's "imaging" block and `vdrr-angiogram --settings`):
 * the keys and limits of AngiogramSettingsKeys(), the same the command line checks; unknown keys
 * are errors naming the nearest known one; values are checked (vdrr::InputError naming `file`, the
 * JSON path and the value). */
AngiogramSettings ParseAngiogramSettings(const nlohmann::json & document,
                                         const std::string & file,
                                         const std::string & path,
                                         AngiogramSettings defaults = {});

/** The settings as JSON (every key, in the order of AngiogramSettingsKeys()), for the index files
 * and for reproducing a run: ParseAngiogramSettings gives back the very same settings. */
nlohmann::ordered_json AngiogramSettingsToJson(const AngiogramSettings & settings);

} // namespace vdrr

#endif
