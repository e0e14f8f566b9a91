// vdrr-angiogram: a realistic synthetic X-ray angiogram of a vessel tree, with its labels: a still
// frame with the tree full of contrast, or a run of frames as the bolus fills and washes out.
#include "vdrrAngiogramRun.h"
#include "vdrrApplication.h"
#include "vdrrInputError.h"
#include "vdrrProgressBar.h"
#include "vdrrViewsJson.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace
{

struct Options
{
  std::string scene;
  vdrr::ImportOptions import;
  vdrr::ViewOptions views;
  std::string output;
  std::string settingsFile;
  vdrr::AngiogramSettings settings;
  bool noAnatomy = false;
  bool noNoise = false;
  bool noLabels = false;
  unsigned threads = 0;
};

int
Run(Options & options, const std::vector<const CLI::Option *> & imagingOptions)
{
  const auto start = std::chrono::steady_clock::now();
  vdrr::AngiogramSettings settings = options.settings;
  if (!options.settingsFile.empty())
  {
    // The file's values alone: an imaging option or flag beside --settings is refused, so that a
    // settings file always reproduces its run.
    vdrr::AngiogramSettings fromFile =
      vdrr::ParseAngiogramSettings(vdrr::ReadJsonFile(options.settingsFile), options.settingsFile, "");
    settings = fromFile;
    for (const CLI::Option * option : imagingOptions)
    {
      if (option->count() > 0)
      {
        throw std::invalid_argument(option->get_name() + ": give either --settings or the imaging options, not both");
      }
    }
  }
  if (options.noAnatomy)
    settings.imaging.anatomy = false;
  if (options.noNoise)
    settings.imaging.noise = false;
  if (options.noLabels)
    settings.labels = false;
  settings.imaging.workUnits = options.threads;
  if (!(settings.concentration >= 0 && settings.concentration <= 1000))
  {
    std::ostringstream s;
    s << "--concentration: expected a concentration in [0, 1000] mg iodine/ml, got " << settings.concentration;
    throw std::invalid_argument(s.str());
  }
  try
  {
    settings.imaging.Validate();
    settings.sequence.Validate();
  }
  catch (const vdrr::InputError & e)
  {
    // Named by the settings key the option sets (`--quanta` is detector.quanta).
    throw std::invalid_argument("options: " + e.Field() + ": " + e.Problem());
  }
  const vdrr::SceneFile scene = vdrr::LoadScene(options.scene, options.import);
  const vdrr::ProjectionGeometry geometry = vdrr::LoadGeometry(options.views, scene, options.scene);
  const auto & detector = geometry.View(0).Detector();
  const double pixels = static_cast<double>(detector.size[0]) * detector.size[1] * geometry.NumberOfViews() *
                        std::max(1u, settings.sequence.frames);
  if (pixels > 2e9)
  {
    std::ostringstream s;
    s << "the run would render " << pixels << " pixels (views × frames × detector), more than 2e9; use fewer";
    throw std::invalid_argument(s.str());
  }
  // Refuse a tree that cannot be built before any work, naming its file.
  vdrr::SceneGeometryOptions geometryOptions;
  geometryOptions.sectionLength = settings.imaging.sectionLength;
  vdrr::CompileScene(scene.scene, options.scene, geometryOptions);

  std::filesystem::create_directories(options.output);
  vdrr::AngiogramRunSummary summary;
  {
    vdrr::ProgressBar bar("rendering");
    summary = vdrr::RunAngiogram(settings, scene.scene, geometry, options.output, [&](double f) { bar.Update(f); });
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "vdrr-angiogram: " << summary.frames << (summary.frames == 1 ? " frame" : " frames") << " × "
            << summary.views << " views, " << detector.size[0] << "x" << detector.size[1] << ", "
            << (settings.imaging.energyKeV > 0 ? std::to_string(settings.imaging.energyKeV) + " keV"
                                               : std::to_string(settings.imaging.kVp) + " kVp")
            << ", " << std::fixed << std::setprecision(2) << seconds << " s -> " << options.output << '\n';
  return 0;
}

} // namespace

int
main(int argc, char ** argv)
{
  return vdrr::RunApplication(
    "vdrr-angiogram",
    [&]()
    {
      Options options;
      vdrr::AngiogramParameters & p = options.settings.imaging;
      vdrr::SequenceParameters & q = options.settings.sequence;
      std::vector<double> displayRange { p.displayMinimum, p.displayMaximum };
      CLI::App app { "Render realistic synthetic X-ray angiograms of a vessel tree with their labels: iodine contrast, "
                     "thorax anatomy, a tungsten spectrum, detector noise and blur, clinical display. Writes "
                     "view-NNN.png, -mask.png, -labels.png, -depth.mha, -centrelines.json, iodine.mha, views.json and "
                     "settings.json (frames prefixed frame-NNN- in a run)." };
      app.add_option("scene", options.scene, "Vessel tree (.scene.json, .tre, .swc, .csv)")
        ->required()
        ->check(CLI::ExistingFile);
      vdrr::AddViewOptions(app, options.views);
      vdrr::AddImportOptions(app, options.import);
      app.add_option("-o,--output", options.output, "Output directory")->required();
      app
        .add_option("--settings",
                    options.settingsFile,
                    "Imaging settings JSON (as a dataset manifest's \"imaging\" block) instead of the options below")
        ->check(CLI::ExistingFile);
      const std::size_t firstImaging = app.get_options().size();
      app
        .add_option("--concentration", options.settings.concentration, "Iodine in the vessels of a still frame, mg/ml")
        ->capture_default_str();
      app.add_option("--kvp", p.kVp, "Tube voltage, kV")->capture_default_str();
      app.add_option("--al", p.filtrationAlMm, "Total aluminium filtration, mm")->capture_default_str();
      app.add_option("--cu", p.filtrationCuMm, "Copper filtration, mm")->capture_default_str();
      app.add_option("--kev", p.energyKeV, "A single energy instead of the spectrum, keV (0: spectrum)")
        ->capture_default_str();
      app.add_flag("--no-anatomy", options.noAnatomy, "Leave out the thorax (spine, ribs, lungs, heart, diaphragm)");
      app.add_option("--anatomy-seed", p.thorax.seed, "Seed of the anatomy's variation")->capture_default_str();
      app.add_option("--water-slab", p.waterSlabMm, "A uniform water slab, mm (added to the anatomy)")
        ->capture_default_str();
      app.add_option("--quanta", p.detectorQuanta, "Quanta per pixel at the median pixel (exposure control)")
        ->capture_default_str();
      app.add_option("--scatter", p.detector.scatterFraction, "Scatter fraction S/(S+P)")->capture_default_str();
      app.add_option("--blur", p.detector.blurSigmaMm, "Detector blur sigma, mm")->capture_default_str();
      app.add_option("--electronic-noise", p.detector.electronicNoise, "Read-out noise rms, quanta")
        ->capture_default_str();
      app.add_flag("--no-noise", options.noNoise, "Expected values: no quantum or electronic noise");
      app.add_option("--seed", options.settings.seed, "Seed of the noise")->capture_default_str();
      app.add_option("--gamma", p.gamma, "Display gamma")->capture_default_str();
      app.add_option("--display-range", displayRange, "Grey levels (fractions of full scale) of black and white")
        ->expected(2)
        ->capture_default_str();
      app.add_option("--bits", p.displayBits, "Displayed frames as 8- or 16-bit PNG")->capture_default_str();
      app.add_option("--edge-enhancement", p.edgeEnhancement, "Unsharp-mask strength (0: off)")->capture_default_str();
      app.add_option("--edge-sigma", p.edgeEnhancementSigmaMm, "Unsharp-mask sigma, mm")->capture_default_str();
      app.add_option("--black-percentile", p.blackPercentile, "Percentile shown black")->capture_default_str();
      app.add_option("--white-percentile", p.whitePercentile, "Percentile shown white")->capture_default_str();
      app.add_option("--supersampling", p.supersampling, "k × k rays per pixel for the vessels")->capture_default_str();
      app.add_flag("--no-labels", options.noLabels, "Write the images only");
      app.add_option("--frames", q.frames, "Frames of a run with a contrast bolus (0: one still frame)")
        ->capture_default_str();
      app.add_option("--frame-rate", q.frameRate, "Frames per second")->capture_default_str();
      app.add_option("--start-time", q.startTime, "Time of the first frame, s")->capture_default_str();
      app.add_option("--bolus-peak", q.bolus.peakConcentration, "Bolus: iodine when full, mg/ml")
        ->capture_default_str();
      app.add_option("--bolus-arrival", q.bolus.arrivalTime, "Bolus: arrival at the ostium, s")->capture_default_str();
      app.add_option("--bolus-duration", q.bolus.injectionDuration, "Bolus: injection length, s")
        ->capture_default_str();
      app.add_option("--bolus-velocity", q.bolus.velocity, "Bolus: front speed, mm/s")->capture_default_str();
      app.add_option("--bolus-washout", q.bolus.washoutTime, "Bolus: washout time constant, s")->capture_default_str();
      app.add_flag("--motion", q.motion, "Move the tree with the heart beat between frames");
      app.add_option("--heart-rate", q.cardiac.heartRate, "Heart rate, beats per minute")->capture_default_str();
      std::vector<const CLI::Option *> imagingOptions;
      for (std::size_t i = firstImaging; i < app.get_options().size(); ++i)
      {
        imagingOptions.push_back(app.get_options()[i]);
      }
      app.add_option("--threads", options.threads, "Work units (0: all cores)")->capture_default_str();
      if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
      {
        return *status;
      }
      p.displayMinimum = displayRange[0];
      p.displayMaximum = displayRange[1];
      return Run(options, imagingOptions);
    });
}
