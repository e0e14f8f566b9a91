#include "vdrrAngiogramSettingsKeys.h"

#include "vdrrExportMask.h"
#include "vdrrNumberText.h"
#include "vdrrXADisplayImageFilter.h"

#include <sstream>
#include <stdexcept>

namespace vdrr
{

namespace
{

using Settings = AngiogramSettings;

/** Far beyond any time a run can mean, but still a number the bolus and the heart can compute with. */
constexpr double Huge = 1e300;

std::vector<AngiogramSettingsKey>
MakeKeys()
{
  const ValueRange fraction = ValueRange::Closed(0, 0.95);
  // clang-format off
  return {
    { "concentration_mg_per_ml", "--concentration", "Iodine in the vessels of a still frame, mg/ml",
      "a concentration", "mg iodine/ml", ValueRange::Closed(0, 1000),
      +[](Settings & s) -> double & { return s.concentration; } },
    { "contrast_mixing", "--mixing",
      "Inhomogeneous filling: each vessel's iodine varies along it and between branches by up to this fraction (0: even)",
      "a fraction", "", ValueRange::Closed(0, 0.9),
      +[](Settings & s) -> double & { return s.contrastMixing; } },
    { "labels", "--no-labels", "Write the images only", "", "", ValueRange::Finite(),
      +[](Settings & s) -> bool & { return s.labels; }, false },
    { "mask_min_iodine_mg_per_cm2", "--mask-min-iodine",
      "Vessel mask only where the projected iodine reaches this, mg/cm² (0: every lumen pixel)",
      "a mass thickness", "mg iodine/cm²", ValueRange::Closed(0, 1000),
      +[](Settings & s) -> double & { return s.maskMinIodine; } },
    { "seed", "--seed", "Seed of the noise", "a seed", "", ValueRange::Closed(0, 4294967295.0).Integers(),
      +[](Settings & s) -> unsigned & { return s.seed; } },
    { "supersampling", "--supersampling", "k × k rays per pixel for the vessels", "a number of rays per pixel side", "",
      ValueRange::Closed(1, 8).Integers(), +[](Settings & s) -> unsigned & { return s.imaging.supersampling; } },
    { "section_length_mm", "--section-length", "Length of the sections the vessels are cut into, mm",
      "a length", "mm", ValueRange::Closed(1e-3, 10),
      +[](Settings & s) -> double & { return s.imaging.sectionLength; } },

    { "beam.kvp", "--kvp", "Tube voltage, kV", "a tube voltage", "kV", ValueRange::LeftOpen(20, 150),
      +[](Settings & s) -> double & { return s.imaging.kVp; } },
    { "beam.filtration_al_mm", "--al", "Total aluminium filtration, mm", "a thickness", "mm",
      ValueRange::Closed(0, 100), +[](Settings & s) -> double & { return s.imaging.filtrationAlMm; } },
    { "beam.filtration_cu_mm", "--cu", "Copper filtration, mm", "a thickness", "mm", ValueRange::Closed(0, 10),
      +[](Settings & s) -> double & { return s.imaging.filtrationCuMm; } },
    { "beam.bin_kev", "--bin-kev", "Width of the spectrum's energy bins, keV", "a bin width", "keV",
      ValueRange::Closed(1e-3, 10), +[](Settings & s) -> double & { return s.imaging.spectrumBinKeV; } },
    { "beam.energy_kev", "--kev", "A single energy instead of the spectrum, keV (0: spectrum)", "a single energy",
      "keV", ValueRange::Closed(10, 150).OrZero("the spectrum"),
      +[](Settings & s) -> double & { return s.imaging.energyKeV; } },

    { "anatomy.enabled", "--no-anatomy", "Leave out the thorax (spine, ribs, lungs, heart, diaphragm)", "", "",
      ValueRange::Finite(), +[](Settings & s) -> bool & { return s.imaging.anatomy; }, false },
    { "anatomy.seed", "--anatomy-seed", "Seed of the anatomy's variation", "a seed", "",
      ValueRange::Closed(0, 1.8e19).Integers(), +[](Settings & s) -> std::uint64_t & { return s.imaging.thorax.seed; } },
    { "anatomy.supersampling", "--anatomy-supersampling",
      "k × k rays per pixel for the thorax (its mass thickness is continuous: 1 is enough)",
      "a number of rays per pixel side", "", ValueRange::Closed(1, 8).Integers(),
      +[](Settings & s) -> unsigned & { return s.imaging.anatomySupersampling; } },
    { "anatomy.scale", "--anatomy-scale", "Patient size, relative to the mean patient", "a patient size scale", "",
      ValueRange::Closed(0.5, 2), +[](Settings & s) -> double & { return s.imaging.thorax.scale; } },
    { "anatomy.variation", "--anatomy-variation", "Scale of the anatomy's random variation (0: the mean anatomy)",
      "a variation", "", ValueRange::Closed(0, 5), +[](Settings & s) -> double & { return s.imaging.thorax.variation; } },
    { "anatomy.water_slab_mm", "--water-slab", "A uniform water slab, mm (added to the anatomy)", "a thickness", "mm",
      ValueRange::Closed(0, 1000), +[](Settings & s) -> double & { return s.imaging.waterSlabMm; } },

    { "devices.catheter", "--no-catheter", "Leave out the guiding catheter engaged in the ostium", "", "",
      ValueRange::Finite(), +[](Settings & s) -> bool & { return s.catheter.enabled; }, false },
    { "devices.catheter_french", "--catheter-french", "Guiding catheter's outer diameter, French (3 F = 1 mm)",
      "a catheter size", "F", ValueRange::Closed(4, 10), +[](Settings & s) -> double & { return s.catheter.french; } },
    { "devices.contrast_reflux", "--reflux",
      "Contrast refluxing into the aortic root while injecting, fraction of the injected concentration (0: none)",
      "a fraction", "", ValueRange::Closed(0, 0.5), +[](Settings & s) -> double & { return s.catheter.reflux; } },
    { "devices.guidewire", "--guidewire", "A 0.014\" guidewire with a radiopaque tip down the tree's longest path", "", "",
      ValueRange::Finite(), +[](Settings & s) -> bool & { return s.guidewire.enabled; }, true },

    { "detector.quanta", "--quanta", "Quanta per pixel at the median pixel (exposure control)",
      "quanta per pixel at the median pixel", "", ValueRange::Closed(0, 1e9),
      +[](Settings & s) -> double & { return s.imaging.detectorQuanta; } },
    { "detector.noise", "--no-noise", "Expected values: no quantum or electronic noise", "", "", ValueRange::Finite(),
      +[](Settings & s) -> bool & { return s.imaging.noise; }, false },
    { "detector.scatter_fraction", "--scatter", "Scatter fraction S/(S+P)", "a fraction", "", fraction,
      +[](Settings & s) -> double & { return s.imaging.detector.scatterFraction; } },
    { "detector.scatter_sigma_mm", "--scatter-sigma", "Width of the scatter's Gaussian, mm", "a width", "mm",
      ValueRange::Closed(1e-3, 1000), +[](Settings & s) -> double & { return s.imaging.detector.scatterSigmaMm; } },
    { "detector.blur_mm", "--blur", "Detector blur sigma, mm", "a sigma", "mm", ValueRange::Closed(0, 10),
      +[](Settings & s) -> double & { return s.imaging.detector.blurSigmaMm; } },
    { "detector.electronic_noise", "--electronic-noise", "Read-out noise rms, quanta", "an rms", "quanta",
      ValueRange::Closed(0, 1e6), +[](Settings & s) -> double & { return s.imaging.detector.electronicNoise; } },

    { "acquisition.collimation", "--collimation", "Collimator blades: how far each comes in from its detector edge, fraction of the side",
      "a fraction", "", ValueRange::Closed(0, 0.45), +[](Settings & s) -> double & { return s.imaging.field.collimation; } },
    { "acquisition.field_diameter", "--round-field", "An image intensifier's round field, diameter / detector side (0: a flat panel's rectangle)",
      "a field diameter", "", ValueRange::Closed(0.2, 1.5).OrZero("a flat panel's rectangular field"),
      +[](Settings & s) -> double & { return s.imaging.field.fieldDiameter; } },
    { "acquisition.edge_mm", "--field-edge", "Softness of the field's edge, Gaussian sigma at the detector, mm",
      "a length", "mm", ValueRange::Closed(0.05, 20), +[](Settings & s) -> double & { return s.imaging.field.edgeMm; } },
    { "acquisition.shutter_transmission", "--shutter-transmission", "Primary beam let through outside the field",
      "a fraction", "", ValueRange::Closed(0, 1), +[](Settings & s) -> double & { return s.imaging.field.shutterTransmission; } },
    { "acquisition.vignetting", "--vignetting", "Brightness lost at the field's radius",
      "a fraction", "", ValueRange::Closed(0, 0.9), +[](Settings & s) -> double & { return s.imaging.field.vignetting; } },

    { "display.black_percentile", "--black-percentile", "Percentile shown black", "a percentile", "",
      XADisplayRanges::BlackPercentile(), +[](Settings & s) -> double & { return s.imaging.blackPercentile; } },
    { "display.white_percentile", "--white-percentile", "Percentile shown white", "a percentile", "",
      XADisplayRanges::WhitePercentile(0), +[](Settings & s) -> double & { return s.imaging.whitePercentile; } },
    { "display.gamma", "--gamma", "Display gamma", "a gamma", "", ValueRange::Closed(1e-3, 10),
      +[](Settings & s) -> double & { return s.imaging.gamma; } },
    { "display.output_minimum", "--display-min", "Grey level (fraction of full scale) of black", "a grey level", "",
      XADisplayRanges::OutputMinimum(), +[](Settings & s) -> double & { return s.imaging.displayMinimum; } },
    { "display.output_maximum", "--display-max", "Grey level (fraction of full scale) of white", "a grey level", "",
      XADisplayRanges::OutputMaximum(0), +[](Settings & s) -> double & { return s.imaging.displayMaximum; } },
    { "display.bits", "--bits", "Displayed frames as 8- or 16-bit PNG", "a depth", "bits",
      ValueRange::Closed(8, 16).Integers(), +[](Settings & s) -> unsigned & { return s.imaging.displayBits; } },
    { "display.edge_enhancement", "--edge-enhancement", "Unsharp-mask strength (0: off)", "a strength", "",
      ValueRange::Closed(0, 10), +[](Settings & s) -> double & { return s.imaging.edgeEnhancement; } },
    { "display.edge_sigma_mm", "--edge-sigma", "Unsharp-mask sigma, mm", "a sigma", "mm", ValueRange::Closed(1e-3, 100),
      +[](Settings & s) -> double & { return s.imaging.edgeEnhancementSigmaMm; } },
    { "export.round_mask", "--round-mask", "The export's round black mask, diameter / shorter side (0: none)",
      "a mask diameter", "", ExportMaskRanges::RoundDiameter(),
      +[](Settings & s) -> double & { return s.imaging.exportMask.roundDiameter; } },
    { "export.border_px", "--black-border", "The export's black rows and columns along each border (integer part)",
      "a border width", "pixels", ExportMaskRanges::BorderPixels(),
      +[](Settings & s) -> double & { return s.imaging.exportMask.borderPixels; } },
    { "export.mask_level", "--mask-level", "Grey level outside the round mask, fraction of full scale (0: black)",
      "a grey level", "", ExportMaskRanges::Level(),
      +[](Settings & s) -> double & { return s.imaging.exportMask.roundLevel; } },

    { "sequence.frames", "--frames", "Frames of a run with a contrast bolus (0: one still frame)",
      "a number of frames", "", ValueRange::Closed(0, 10000).Integers(),
      +[](Settings & s) -> unsigned & { return s.sequence.frames; } },
    { "sequence.frame_rate", "--frame-rate", "Frames per second", "a rate", "frames per second",
      ValueRange::Closed(1e-3, 1000), +[](Settings & s) -> double & { return s.sequence.frameRate; } },
    { "sequence.start_time", "--start-time", "Time of the first frame, s", "a time", "s",
      ValueRange::Closed(-Huge, Huge), +[](Settings & s) -> double & { return s.sequence.startTime; } },
    { "sequence.bolus.peak_concentration_mg_per_ml", "--bolus-peak", "Bolus: iodine when full, mg/ml",
      "a concentration", "mg iodine/ml", ValueRange::Closed(1e-3, 1000),
      +[](Settings & s) -> double & { return s.sequence.bolus.peakConcentration; } },
    { "sequence.bolus.arrival_time", "--bolus-arrival", "Bolus: arrival at the ostium, s", "a time", "s",
      ValueRange::Closed(-Huge, Huge), +[](Settings & s) -> double & { return s.sequence.bolus.arrivalTime; } },
    { "sequence.bolus.injection_duration", "--bolus-duration", "Bolus: injection length, s", "a duration", "s",
      ValueRange::Closed(0, 1e4), +[](Settings & s) -> double & { return s.sequence.bolus.injectionDuration; } },
    { "sequence.bolus.velocity_mm_per_s", "--bolus-velocity", "Bolus: front speed, mm/s", "a speed", "mm/s",
      ValueRange::Closed(1e-3, 1e5), +[](Settings & s) -> double & { return s.sequence.bolus.velocity; } },
    { "sequence.bolus.rise_time", "--bolus-rise", "Bolus: logistic width of the front at the ostium, s", "a time",
      "s", ValueRange::Closed(1e-4, 1e3), +[](Settings & s) -> double & { return s.sequence.bolus.riseTime; } },
    { "sequence.bolus.dispersion_s_per_mm", "--bolus-dispersion", "Bolus: widening of the front downstream, s/mm",
      "a dispersion", "s/mm", ValueRange::Closed(0, 1),
      +[](Settings & s) -> double & { return s.sequence.bolus.dispersion; } },
    { "sequence.bolus.washout_time", "--bolus-washout", "Bolus: washout time constant, s", "a time", "s",
      ValueRange::Closed(1e-4, 1e4), +[](Settings & s) -> double & { return s.sequence.bolus.washoutTime; } },
    { "sequence.motion.enabled", "--motion", "Move the tree with the heart beat between frames", "", "",
      ValueRange::Finite(), +[](Settings & s) -> bool & { return s.sequence.motion; }, true },
    { "sequence.motion.heart_rate_bpm", "--heart-rate", "Heart rate, beats per minute", "a rate", "beats per minute",
      ValueRange::Closed(1, 300), +[](Settings & s) -> double & { return s.sequence.cardiac.heartRate; } },
    { "sequence.motion.systole_fraction", "--systole-fraction", "Fraction of the beat from end diastole to end systole",
      "a fraction", "", ValueRange::Closed(0.05, 0.95),
      +[](Settings & s) -> double & { return s.sequence.cardiac.systoleFraction; } },
    { "sequence.motion.longitudinal_shortening", "--longitudinal-shortening",
      "Shortening of the heart's long axis at end systole", "a fraction", "", ValueRange::Closed(0, 0.49),
      +[](Settings & s) -> double & { return s.sequence.cardiac.longitudinalShortening; } },
    { "sequence.motion.radial_contraction", "--radial-contraction", "Radial contraction of the heart at end systole",
      "a fraction", "", ValueRange::Closed(0, 0.49),
      +[](Settings & s) -> double & { return s.sequence.cardiac.radialContraction; } },
    { "sequence.motion.twist_deg", "--twist", "Twist of the apex relative to the base at end systole, degrees",
      "an angle", "degrees", ValueRange::Closed(-45, 45),
      +[](Settings & s) -> double & { return s.sequence.cardiac.twistDeg; } },
  };
  // clang-format on
}

} // namespace

const std::vector<AngiogramSettingsKey> &
AngiogramSettingsKeys()
{
  static const std::vector<AngiogramSettingsKey> keys = MakeKeys();
  return keys;
}

const AngiogramSettingsKey &
FindAngiogramSetting(const std::string & key)
{
  for (const AngiogramSettingsKey & row : AngiogramSettingsKeys())
  {
    if (key == row.key)
    {
      return row;
    }
  }
  throw std::out_of_range("no imaging setting " + key);
}

void
RequireAngiogramSetting(const char * key, double value)
{
  const AngiogramSettingsKey & row = FindAngiogramSetting(key);
  RequireInRange(row.key, value, row.range, row.noun, row.unit);
}

void
CheckAngiogramSettingsTogether(const AngiogramParameters & p)
{
  // The display filter's own ranges, the partner's value as the lower end.
  RequireInRange("display.white_percentile",
                 p.whitePercentile,
                 XADisplayRanges::WhitePercentile(p.blackPercentile),
                 FindAngiogramSetting("display.white_percentile").noun);
  RequireInRange("display.output_maximum",
                 p.displayMaximum,
                 XADisplayRanges::OutputMaximum(p.displayMinimum),
                 FindAngiogramSetting("display.output_maximum").noun);
  if (p.displayBits != 8 && p.displayBits != 16)
  {
    throw InputError("", "display.bits", "expected 8 or 16, got " + ExactNumberText(p.displayBits));
  }
}

} // namespace vdrr
