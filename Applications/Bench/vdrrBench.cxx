// vdrr-bench: the projectors side by side on one scene.
//
//   vdrr-bench speed    [options]  wall time (median of --repeats), throughput, peak memory and error
//                                  against the exact projector, for each method × detector × view count
//   vdrr-bench accuracy [options]  errors against the exact projector of point sampling at δ, δ/2, δ/4
//                                  and of voxels at several sizes, on the coronary tree and the paper scenes
//
// Each speed configuration runs in a child process of its own, so that its peak resident memory
// (wait4's ru_maxrss) is its own and not the maximum of everything run before it.
#include "vdrrApplication.h"
#include "vdrrAtomicFile.h"
#include "vdrrProjectionErrors.h"
#include "vdrrRegistrationBench.h"
#include "vdrrVesselProjectionImageFilter.h"
#include "vdrrViewsJson.h"

#include "itkImageFileReader.h"
#include "itkImageFileWriter.h"
#include "vdrrNumberText.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace
{

using StackType = itk::Image<float, 3>;

/** The first `count` views of a geometry, on a square detector of `size` pixels covering the same field. */
vdrr::ProjectionGeometry
Resized(const vdrr::ProjectionGeometry & all, unsigned size, unsigned count)
{
  if (count > all.NumberOfViews())
  {
    throw std::invalid_argument("--view-counts: the views file has only " + std::to_string(all.NumberOfViews()) +
                                " views");
  }
  vdrr::ProjectionGeometry geometry;
  for (unsigned v = 0; v < count; ++v)
  {
    const vdrr::ProjectionView & view = all.View(v);
    vdrr::DetectorSpec detector = view.Detector();
    const double field = detector.spacing[0] * detector.size[0];
    detector.spacing = Eigen::Vector2d::Constant(field / size);
    detector.size = { size, size };
    if (view.IsParallel())
    {
      // RTK's parameters centre the new grid where the old one was.
      geometry.AddView(vdrr::ProjectionView::FromRtk(view.Name(), *view.Rtk(), detector));
      continue;
    }
    const Eigen::Vector3d centre = view.DetectorCentre();
    const Eigen::Vector3d origin = centre - 0.5 * (size - 1.0) * detector.spacing[0] * view.UAxis() -
                                   0.5 * (size - 1.0) * detector.spacing[1] * view.VAxis();
    geometry.AddView(
      vdrr::ProjectionView::FromExplicit(view.Name(), view.Source(), origin, view.UAxis(), view.VAxis(), detector));
  }
  return geometry;
}

struct RunResult
{
  std::vector<double> seconds;
  vdrr::ProjectorStatistics statistics;
  StackType::Pointer image;
};

RunResult
RenderRepeatedly(const vdrr::Projector::Pointer & projector,
                 const std::shared_ptr<const vdrr::CompiledScene> & scene,
                 const vdrr::ProjectionGeometry & geometry,
                 unsigned repeats,
                 unsigned threads)
{
  RunResult result;
  for (unsigned r = 0; r < repeats; ++r)
  {
    auto filter = vdrr::VesselProjectionImageFilter::New();
    filter->SetScene(scene);
    filter->SetGeometry(geometry);
    filter->SetProjector(projector);
    if (threads)
    {
      filter->SetNumberOfWorkUnits(threads);
    }
    const auto start = std::chrono::steady_clock::now();
    filter->Update();
    result.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    result.image = filter->GetOutput();
    result.image->DisconnectPipeline();
  }
  result.statistics = projector->GetStatistics();
  return result;
}

double
Median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string
Describe(const vdrr::ProjectorOptions & p)
{
  std::ostringstream s;
  if (p.method == "point")
    s << "point δ=" << p.delta;
  else if (p.method == "exact")
    s << "exact k=" << p.supersampling;
  else
    s << "voxel " << p.voxelSize << " mm";
  return s.str();
}

std::string
MachineDescription()
{
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpuinfo, line))
  {
    if (line.rfind("model name", 0) == 0)
    {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}

struct Common
{
  std::string scene;
  std::string views;
  double sectionLength = 0.5;
  unsigned threads = 0;
};

std::shared_ptr<const vdrr::CompiledScene>
Load(const Common & c)
{
  vdrr::SceneGeometryOptions options;
  options.sectionLength = c.sectionLength;
  return vdrr::CompileScene(vdrr::LoadScene(c.scene).scene, c.scene, options);
}

/** One configuration, in this (child) process: render, print one result line, write the image. */
int
RunOne(const Common & common,
       const vdrr::ProjectorOptions & method,
       unsigned size,
       unsigned count,
       unsigned repeats,
       const std::string & imageFile)
{
  const auto scene = Load(common);
  const auto geometry = Resized(vdrr::ReadViewsFile(common.views), size, count);
  const RunResult r = RenderRepeatedly(vdrr::MakeProjector(method), scene, geometry, repeats, common.threads);
  std::cout << "RESULT " << std::setprecision(9) << Median(r.seconds) << ' '
            << *std::min_element(r.seconds.begin(), r.seconds.end()) << ' ' << r.statistics.samplesTested << ' '
            << r.statistics.samplesAccepted << ' ' << r.statistics.peakWorkingBytes << '\n';
  auto writer = itk::ImageFileWriter<StackType>::New();
  writer->SetInput(r.image);
  writer->SetFileName(imageFile);
  writer->Update();
  return 0;
}

struct ChildResult
{
  double median = 0, minimum = 0;
  std::uint64_t tested = 0, accepted = 0, working = 0;
  double peakRssMB = 0;
};

ChildResult
RunChild(const std::vector<std::string> & arguments)
{
  int pipeFds[2];
  if (pipe(pipeFds) != 0)
  {
    throw std::runtime_error("pipe failed");
  }
  const pid_t pid = fork();
  if (pid == 0)
  {
    dup2(pipeFds[1], STDOUT_FILENO);
    close(pipeFds[0]);
    close(pipeFds[1]);
    std::vector<char *> argv;
    for (const auto & a : arguments)
      argv.push_back(const_cast<char *>(a.c_str()));
    argv.push_back(nullptr);
    execv("/proc/self/exe", argv.data());
    _exit(127);
  }
  close(pipeFds[1]);
  std::string output;
  char buffer[4096];
  ssize_t n;
  while ((n = read(pipeFds[0], buffer, sizeof buffer)) > 0)
    output.append(buffer, static_cast<std::size_t>(n));
  close(pipeFds[0]);
  int status = 0;
  rusage usage {};
  wait4(pid, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
  {
    throw std::runtime_error("benchmark child failed: " + output);
  }
  ChildResult r;
  std::istringstream in(output.substr(output.find("RESULT ") + 7));
  in >> r.median >> r.minimum >> r.tested >> r.accepted >> r.working;
  r.peakRssMB = static_cast<double>(usage.ru_maxrss) / 1024.0; // KiB on Linux
  return r;
}

StackType::Pointer
ReadStack(const std::string & file)
{
  auto reader = itk::ImageFileReader<StackType>::New();
  reader->SetFileName(file);
  reader->Update();
  return reader->GetOutput();
}

vdrr::ProjectionErrors
Errors(const StackType * test, const StackType * reference)
{
  const auto size = reference->GetLargestPossibleRegion().GetSize();
  return vdrr::CompareProjections(test->GetBufferPointer(), reference->GetBufferPointer(), size[0], size[1], size[2]);
}

std::vector<std::string>
Split(const std::string & list)
{
  std::vector<std::string> items;
  std::stringstream s(list);
  std::string item;
  while (std::getline(s, item, ','))
    if (!item.empty())
      items.push_back(item);
  return items;
}

void
WriteTables(const std::string & directory,
            const std::string & name,
            const std::vector<std::string> & header,
            const std::vector<std::vector<std::string>> & rows,
            const std::string & caption)
{
  std::ostringstream csv, md;
  for (std::size_t i = 0; i < header.size(); ++i)
    csv << (i ? "," : "") << header[i];
  csv << '\n';
  md << caption << "\n\n|";
  for (const auto & h : header)
    md << ' ' << h << " |";
  md << "\n|";
  for (std::size_t i = 0; i < header.size(); ++i)
    md << "---|";
  md << '\n';
  for (const auto & row : rows)
  {
    md << '|';
    for (std::size_t i = 0; i < row.size(); ++i)
    {
      csv << (i ? "," : "") << row[i];
      md << ' ' << row[i] << " |";
    }
    csv << '\n';
    md << '\n';
  }
  std::cout << '\n' << md.str();
  if (!directory.empty())
  {
    std::filesystem::create_directories(directory);
    vdrr::WriteTextFileAtomically(std::filesystem::path(directory) / (name + ".csv"), csv.str());
    vdrr::WriteTextFileAtomically(std::filesystem::path(directory) / (name + ".md"), md.str());
  }
}

std::string
Fixed(double value, int decimals)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << value;
  return s.str();
}

struct SpeedOptions
{
  std::string methods = "exact,point,voxel";
  std::string sizes = "512,1024";
  std::string viewCounts = "1,8";
  unsigned repeats = 5;
  vdrr::ProjectorOptions projector;
  std::string output;
};

int
Speed(const std::string & self, const Common & common, const SpeedOptions & options)
{
  const std::filesystem::path scratch =
    std::filesystem::temp_directory_path() / ("vdrr-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(scratch);
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> methods = Split(options.methods);
  // The exact projector is the reference for every configuration: run it first.
  std::stable_partition(methods.begin(), methods.end(), [](const std::string & m) { return m == "exact"; });
  try
  {
    for (const std::string & size : Split(options.sizes))
    {
      for (const std::string & count : Split(options.viewCounts))
      {
        std::string reference;
        for (const std::string & method : methods)
        {
          vdrr::ProjectorOptions p = options.projector;
          p.method = method;
          vdrr::MakeProjector(p); // validate before forking
          const std::string image = (scratch / (method + "-" + size + "-" + count + ".mha")).string();
          std::vector<std::string> args { self,
                                          "run",
                                          "--scene",
                                          common.scene,
                                          "--views",
                                          common.views,
                                          "--size",
                                          size,
                                          "--count",
                                          count,
                                          "--repeats",
                                          std::to_string(options.repeats),
                                          "--image",
                                          image,
                                          "--method",
                                          method,
                                          "--section-length",
                                          vdrr::ExactNumberText(common.sectionLength),
                                          "--threads",
                                          std::to_string(common.threads),
                                          "--delta",
                                          vdrr::ExactNumberText(p.delta),
                                          "--droplet-radius",
                                          vdrr::ExactNumberText(p.dropletRadius),
                                          "--supersampling",
                                          std::to_string(p.supersampling),
                                          "--voxel-size",
                                          vdrr::ExactNumberText(p.voxelSize),
                                          "--voxel-supersampling",
                                          std::to_string(p.voxelSupersampling) };
          std::cerr << "vdrr-bench: " << Describe(p) << ", " << size << "², " << count << " views...\n";
          const ChildResult r = RunChild(args);
          if (method == "exact")
            reference = image;
          std::string error = "n/a";
          if (!reference.empty())
          {
            const auto e = Errors(ReadStack(image), ReadStack(reference));
            error = vdrr::NumberText(100 * e.relativeL1, 3) + "%";
          }
          const double rate = static_cast<double>(r.tested) / r.median;
          rows.push_back({ Describe(p),
                           size + "²",
                           count,
                           Fixed(1000 * r.median, 1),
                           Fixed(1000 * r.minimum, 1),
                           vdrr::NumberText(rate / 1e6, 4) + (method == "point" ? " M samples/s" : " M rays/s"),
                           Fixed(r.peakRssMB, 1),
                           Fixed(static_cast<double>(r.working) / 1e6, 1),
                           error });
        }
      }
    }
  }
  catch (...)
  {
    std::filesystem::remove_all(scratch);
    throw;
  }
  std::filesystem::remove_all(scratch);
  WriteTables(options.output,
              "bench",
              { "method",
                "detector",
                "views",
                "median ms",
                "min ms",
                "throughput",
                "peak RSS MB",
                "working MB",
                "rel. L1 vs exact" },
              rows,
              "Scene `" + std::filesystem::path(common.scene).filename().string() + "`, views `" +
                std::filesystem::path(common.views).filename().string() + "`, median of " +
                std::to_string(options.repeats) + " runs, " + MachineDescription() + ".");
  return 0;
}

struct AccuracyOptions
{
  double delta = 0.1;
  std::string voxelSizes = "0.5,0.25";
  unsigned voxelSupersampling = 3;
  std::vector<std::string> cases; ///< scene=views pairs
  std::string output;
};

int
Accuracy(const Common & common, const AccuracyOptions & options)
{
  std::vector<std::vector<std::string>> rows;
  for (const std::string & pair : options.cases)
  {
    const auto equals = pair.find('=');
    if (equals == std::string::npos)
    {
      throw std::invalid_argument("--case: expected SCENE=VIEWS, got " + pair);
    }
    Common c = common;
    c.scene = pair.substr(0, equals);
    c.views = pair.substr(equals + 1);
    const auto scene = Load(c);
    const auto geometry = vdrr::ReadViewsFile(c.views);
    vdrr::ProjectorOptions exact;
    exact.method = "exact";
    const RunResult reference = RenderRepeatedly(vdrr::MakeProjector(exact), scene, geometry, 1, c.threads);
    std::vector<vdrr::ProjectorOptions> methods;
    for (double d : { options.delta, options.delta / 2, options.delta / 4 })
    {
      vdrr::ProjectorOptions p;
      p.delta = d;
      methods.push_back(p);
    }
    for (const std::string & size : Split(options.voxelSizes))
    {
      vdrr::ProjectorOptions p;
      p.method = "voxel";
      p.voxelSize = std::stod(size);
      p.voxelSupersampling = options.voxelSupersampling;
      methods.push_back(p);
    }
    for (const auto & p : methods)
    {
      std::cerr << "vdrr-bench: " << std::filesystem::path(c.scene).filename().string() << ", " << Describe(p)
                << "...\n";
      const RunResult r = RenderRepeatedly(vdrr::MakeProjector(p), scene, geometry, 1, c.threads);
      const auto e = Errors(r.image, reference.image);
      rows.push_back({ std::filesystem::path(c.scene).stem().stem().string(),
                       Describe(p),
                       vdrr::NumberText(100 * e.relativeL1, 3) + "%",
                       vdrr::NumberText(100 * e.relativeL2, 3) + "%",
                       vdrr::NumberText(e.maximumAbsolute, 3),
                       vdrr::NumberText(100 * e.silhouetteRelativeL1, 3) + "%",
                       Fixed(e.intensityPsnr, 1),
                       Fixed(r.seconds[0], 2) });
    }
  }
  WriteTables(options.output,
              "accuracy",
              { "scene", "method", "rel. L1", "rel. L2", "max abs", "silhouette rel. L1", "PSNR of I (dB)", "seconds" },
              rows,
              "Errors against the exact projector (pixel-centre rays), " + MachineDescription() + ".");
  return 0;
}

} // namespace

int
main(int argc, char ** argv)
{
  return vdrr::RunApplication(
    "vdrr-bench",
    [&]()
    {
      CLI::App app { "Benchmark and accuracy study of the projectors." };
      app.require_subcommand(1);
      Common common;
      const std::string data = VDRR_DATA_DIR;
      common.scene = data + "/Scenes/lca.scene.json";
      common.views = data + "/Views/lca-rotational-8.views.json";
      const auto addCommon = [&](CLI::App * sub)
      {
        sub->add_option("--section-length", common.sectionLength, "Section chord length d in mm")
          ->capture_default_str();
        sub->add_option("--threads", common.threads, "Work units (0: all cores)")->capture_default_str();
      };

      SpeedOptions speed;
      CLI::App * speedApp = app.add_subcommand("speed", "Time, throughput, peak memory and error of each projector");
      addCommon(speedApp);
      speedApp->add_option("--scene", common.scene, "Scene file")->capture_default_str()->check(CLI::ExistingFile);
      speedApp->add_option("--views", common.views, "Views file (its first views are used)")
        ->capture_default_str()
        ->check(CLI::ExistingFile);
      speedApp->add_option("--methods", speed.methods, "Comma-separated: exact, point, voxel")->capture_default_str();
      speedApp->add_option("--sizes", speed.sizes, "Comma-separated detector sizes (same field of view)")
        ->capture_default_str();
      speedApp->add_option("--view-counts", speed.viewCounts, "Comma-separated numbers of views")
        ->capture_default_str();
      speedApp->add_option("--repeats", speed.repeats, "Runs per configuration (the median is reported)")
        ->capture_default_str();
      speedApp->add_option("-o,--output", speed.output, "Directory for bench.csv and bench.md");
      vdrr::AddProjectorOptions(*speedApp, speed.projector);

      AccuracyOptions accuracy;
      CLI::App * accuracyApp =
        app.add_subcommand("accuracy", "Errors of point sampling and voxels against the exact projector");
      addCommon(accuracyApp);
      accuracyApp->add_option("--delta", accuracy.delta, "Point sampling at delta, delta/2, delta/4")
        ->capture_default_str();
      accuracyApp->add_option("--voxel-sizes", accuracy.voxelSizes, "Comma-separated voxel sizes in mm")
        ->capture_default_str();
      accuracyApp
        ->add_option("--voxel-supersampling", accuracy.voxelSupersampling, "Partial-volume sub-samples per voxel side")
        ->capture_default_str();
      accuracy.cases = { data + "/Scenes/lca.scene.json=" + data + "/Views/lca-biplane.views.json",
                         data + "/Scenes/six-tubes.scene.json=" + data + "/Views/six-tubes.views.json",
                         data + "/Scenes/branching-union.scene.json=" + data + "/Views/branching-union.views.json",
                         data + "/Scenes/tubular-flower.scene.json=" + data + "/Views/tubular-flower.views.json" };
      accuracyApp->add_option(
        "--case", accuracy.cases, "SCENE=VIEWS pairs (default: the coronary tree and the paper scenes)");
      accuracyApp->add_option("-o,--output", accuracy.output, "Directory for accuracy.csv and accuracy.md");

      RegistrationBenchOptions registration;
      CLI::App * registrationApp = app.add_subcommand(
        "registration", "2-D/3-D registration on known-answer cases of the default angiograms, random start offsets");
      registrationApp->add_option("--cases", registration.cases, "Cases per view count")->capture_default_str();
      registrationApp
        ->add_option(
          "--only", registration.only, "Comma-separated case indices: these cases instead of 0 to --cases - 1")
        ->delimiter(',');
      registrationApp->add_option("--view-counts", registration.viewCounts, "Comma-separated: 1, 2")
        ->delimiter(',')
        ->capture_default_str();
      registrationApp->add_option("--overlays", registration.overlays, "Cases whose overlays are written")
        ->capture_default_str();
      registrationApp->add_flag("--scale", registration.scale, "Also find an isotropic scale");
      registrationApp->add_flag(
        "--clean", registration.clean, "Frames of the vessels alone (no anatomy, noise, catheter)");
      registrationApp->add_option("--seed", registration.seed, "The cases' stream")->capture_default_str();
      registrationApp
        ->add_option("--image-iterations",
                     registration.imageIterations,
                     "Sweeps of the image stage (the tree rendered against the frames); 0: none")
        ->capture_default_str();
      registrationApp->add_option("-o,--output", registration.output, "Directory for registration.csv and .md")
        ->required();

      // Internal: one speed configuration in a child process.
      vdrr::ProjectorOptions runProjector;
      unsigned runSize = 0, runCount = 0, runRepeats = 1;
      std::string runImage;
      CLI::App * runApp = app.add_subcommand("run", "(internal) one configuration of `speed`");
      runApp->group("");
      addCommon(runApp);
      runApp->add_option("--scene", common.scene)->required();
      runApp->add_option("--views", common.views)->required();
      runApp->add_option("--size", runSize)->required();
      runApp->add_option("--count", runCount)->required();
      runApp->add_option("--repeats", runRepeats)->required();
      runApp->add_option("--image", runImage)->required();
      vdrr::AddProjectorOptions(*runApp, runProjector);

      if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
      {
        return *status;
      }
      if (*runApp)
        return RunOne(common, runProjector, runSize, runCount, runRepeats, runImage);
      if (*speedApp)
        return Speed(argv[0], common, speed);
      if (*registrationApp)
        return RunRegistrationBench(registration);
      return Accuracy(common, accuracy);
    });
}
