#include "vdrrAngiogramOptions.h"

#include "vdrrInputError.h"
#include "vdrrJsonDiagnostics.h"
#include "vdrrJsonObjectReader.h"

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

namespace vdrr
{

void
SequenceParameters::Validate() const
{
  RequireParameter(frames <= 10000, "sequence.frames", "at most 10000 frames", frames);
  RequireParameter(std::isfinite(frameRate) && frameRate > 0 && frameRate <= 1000,
                   "sequence.frame_rate",
                   "a rate in (0, 1000] frames per second",
                   frameRate);
  RequireParameter(std::isfinite(startTime), "sequence.start_time", "a finite time in s", startTime);
  bolus.Validate();
  cardiac.Validate();
}

namespace
{

constexpr double Huge = 1e300;
using detail::ObjectReader;

} // namespace

AngiogramSettings
ParseAngiogramSettings(const nlohmann::json & document,
                       const std::string & file,
                       const std::string & path,
                       AngiogramSettings s)
{
  ObjectReader r(document, file, path);
  AngiogramParameters & p = s.imaging;
  r.Number("concentration_mg_per_ml", s.concentration, 0, 1000, "a concentration in [0, 1000] mg iodine/ml");
  r.Boolean("labels", s.labels);
  r.Count("seed", s.seed, 0, 4294967295.0, "an integer seed in [0, 2^32)");
  r.Count("supersampling", p.supersampling, 1, 8, "an integer in [1, 8]");
  r.Number("section_length_mm", p.sectionLength, 1e-3, 100, "a length in [0.001, 100] mm");
  r.Object("beam",
           [&](ObjectReader & b)
           {
             b.Number("kvp", p.kVp, 20.000001, 150, "a tube voltage in (20, 150] kV");
             b.Number("filtration_al_mm", p.filtrationAlMm, 0, 100, "a thickness in [0, 100] mm");
             b.Number("filtration_cu_mm", p.filtrationCuMm, 0, 10, "a thickness in [0, 10] mm");
             b.Number("bin_kev", p.spectrumBinKeV, 1e-3, 10, "a bin width in (0, 10] keV");
             b.Number("energy_kev", p.energyKeV, 0, 150, "0 (the spectrum) or a single energy in [10, 150] keV");
             if (p.energyKeV > 0 && p.energyKeV < 10)
             {
               throw InputError(file,
                                JsonMember(JsonMember(path, "beam"), "energy_kev"),
                                "expected 0 (the spectrum) or a single energy in [10, 150] keV, got " +
                                  std::to_string(p.energyKeV));
             }
           });
  r.Object("anatomy",
           [&](ObjectReader & a)
           {
             a.Boolean("enabled", p.anatomy);
             a.Count("seed", p.thorax.seed, 0, 1.8e19, "a non-negative integer seed");
             a.Number("scale", p.thorax.scale, 0.5, 2, "a patient size scale in [0.5, 2]");
             a.Number("variation", p.thorax.variation, 0, 5, "a variation in [0, 5]");
             a.Number("water_slab_mm", p.waterSlabMm, 0, 1000, "a thickness in [0, 1000] mm");
           });
  r.Object("detector",
           [&](ObjectReader & d)
           {
             d.Number("quanta", p.detectorQuanta, 0, 1e9, "quanta per pixel at the median pixel, in [0, 1e9]");
             d.Boolean("noise", p.noise);
             d.Number("scatter_fraction", p.detector.scatterFraction, 0, 0.95, "a fraction in [0, 0.95]");
             d.Number("scatter_sigma_mm", p.detector.scatterSigmaMm, 1e-3, 1000, "a width in (0, 1000] mm");
             d.Number("blur_mm", p.detector.blurSigmaMm, 0, 10, "a sigma in [0, 10] mm");
             d.Number("electronic_noise", p.detector.electronicNoise, 0, 1e6, "an rms in [0, 1e6] quanta");
           });
  r.Object("display",
           [&](ObjectReader & d)
           {
             d.Number("black_percentile", p.blackPercentile, 0, 100, "a percentile in [0, 100]");
             d.Number("white_percentile", p.whitePercentile, 0, 100, "a percentile in [0, 100]");
             d.Number("gamma", p.gamma, 1e-3, 10, "a gamma in (0, 10]");
             d.Number("output_minimum", p.displayMinimum, 0, 1, "a grey level in [0, 1]");
             d.Number("output_maximum", p.displayMaximum, 0, 1, "a grey level in [0, 1]");
             d.Count("bits", p.displayBits, 8, 16, "8 or 16");
             d.Number("edge_enhancement", p.edgeEnhancement, 0, 10, "a strength in [0, 10]");
             d.Number("edge_sigma_mm", p.edgeEnhancementSigmaMm, 1e-3, 100, "a sigma in (0, 100] mm");
           });
  r.Object(
    "sequence",
    [&](ObjectReader & q)
    {
      SequenceParameters & seq = s.sequence;
      q.Count("frames", seq.frames, 0, 10000, "a number of frames in [0, 10000]");
      q.Number("frame_rate", seq.frameRate, 1e-3, 1000, "a rate in (0, 1000] frames per second");
      q.Number("start_time", seq.startTime, -Huge, Huge, "a time in s");
      q.Object(
        "bolus",
        [&](ObjectReader & b)
        {
          b.Number(
            "peak_concentration_mg_per_ml", seq.bolus.peakConcentration, 1e-3, 1000, "a concentration in (0, 1000]");
          b.Number("arrival_time", seq.bolus.arrivalTime, -Huge, Huge, "a time in s");
          b.Number("injection_duration", seq.bolus.injectionDuration, 0, 1e4, "a duration in [0, 1e4] s");
          b.Number("velocity_mm_per_s", seq.bolus.velocity, 1e-3, 1e5, "a speed in (0, 1e5] mm/s");
          b.Number("rise_time", seq.bolus.riseTime, 1e-4, 1e3, "a time in (0, 1000] s");
          b.Number("dispersion_s_per_mm", seq.bolus.dispersion, 0, 1, "a value in [0, 1] s/mm");
          b.Number("washout_time", seq.bolus.washoutTime, 1e-4, 1e4, "a time in (0, 1e4] s");
        });
      q.Object("motion",
               [&](ObjectReader & m)
               {
                 m.Boolean("enabled", seq.motion);
                 m.Number("heart_rate_bpm", seq.cardiac.heartRate, 1, 300, "a rate in [1, 300] beats per minute");
                 m.Number("systole_fraction", seq.cardiac.systoleFraction, 0.05, 0.95, "a fraction in [0.05, 0.95]");
                 m.Number(
                   "longitudinal_shortening", seq.cardiac.longitudinalShortening, 0, 0.49, "a fraction in [0, 0.49]");
                 m.Number("radial_contraction", seq.cardiac.radialContraction, 0, 0.49, "a fraction in [0, 0.49]");
                 m.Number("twist_deg", seq.cardiac.twistDeg, -45, 45, "an angle in [-45, 45] degrees");
               });
    });
  r.Finish();
  try
  {
    s.imaging.Validate();
    s.sequence.Validate();
  }
  catch (const InputError & e)
  {
    // The parameters' own checks name their field but no file.
    throw e.In(file, path);
  }
  catch (const std::invalid_argument & e)
  {
    throw InputError(file, path, e.what());
  }
  return s;
}

nlohmann::json
AngiogramSettingsToJson(const AngiogramSettings & s)
{
  const AngiogramParameters & p = s.imaging;
  const SequenceParameters & q = s.sequence;
  nlohmann::json j;
  j["concentration_mg_per_ml"] = s.concentration;
  j["labels"] = s.labels;
  j["seed"] = s.seed;
  j["supersampling"] = p.supersampling;
  j["section_length_mm"] = p.sectionLength;
  j["beam"] = { { "kvp", p.kVp },
                { "filtration_al_mm", p.filtrationAlMm },
                { "filtration_cu_mm", p.filtrationCuMm },
                { "bin_kev", p.spectrumBinKeV },
                { "energy_kev", p.energyKeV } };
  j["anatomy"] = { { "enabled", p.anatomy },
                   { "seed", p.thorax.seed },
                   { "scale", p.thorax.scale },
                   { "variation", p.thorax.variation },
                   { "water_slab_mm", p.waterSlabMm } };
  j["detector"] = { { "quanta", p.detectorQuanta },
                    { "noise", p.noise },
                    { "scatter_fraction", p.detector.scatterFraction },
                    { "scatter_sigma_mm", p.detector.scatterSigmaMm },
                    { "blur_mm", p.detector.blurSigmaMm },
                    { "electronic_noise", p.detector.electronicNoise } };
  j["display"] = {
    { "black_percentile", p.blackPercentile }, { "white_percentile", p.whitePercentile },    { "gamma", p.gamma },
    { "output_minimum", p.displayMinimum },    { "output_maximum", p.displayMaximum },       { "bits", p.displayBits },
    { "edge_enhancement", p.edgeEnhancement }, { "edge_sigma_mm", p.edgeEnhancementSigmaMm }
  };
  j["sequence"] = { { "frames", q.frames },
                    { "frame_rate", q.frameRate },
                    { "start_time", q.startTime },
                    { "bolus",
                      { { "peak_concentration_mg_per_ml", q.bolus.peakConcentration },
                        { "arrival_time", q.bolus.arrivalTime },
                        { "injection_duration", q.bolus.injectionDuration },
                        { "velocity_mm_per_s", q.bolus.velocity },
                        { "rise_time", q.bolus.riseTime },
                        { "dispersion_s_per_mm", q.bolus.dispersion },
                        { "washout_time", q.bolus.washoutTime } } },
                    { "motion",
                      { { "enabled", q.motion },
                        { "heart_rate_bpm", q.cardiac.heartRate },
                        { "systole_fraction", q.cardiac.systoleFraction },
                        { "longitudinal_shortening", q.cardiac.longitudinalShortening },
                        { "radial_contraction", q.cardiac.radialContraction },
                        { "twist_deg", q.cardiac.twistDeg } } } };
  return j;
}

} // namespace vdrr
