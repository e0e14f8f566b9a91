#ifndef vdrrApplication_h
#define vdrrApplication_h

#include "vdrrGeneralizedCylinder.h"
#include "vdrrImageFileWriting.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"
#include "vdrrSceneJson.h"
#include "vdrrValueRange.h"

#include "vdrrVesselImport.h"

#include <CLI/CLI.hpp>

#include "itkImage.h"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vdrr
{

/** A message on one line: each run of white space holding a line break becomes one blank. */
std::string OneLine(const std::string & message);

/** Run an application body; any exception becomes one line `<program>: error: <what>` on stderr
 * and exit status 1 (errors are caught once, at main). */
int RunApplication(const char * program, const std::function<int()> & body);

/** Parse a command line. Returns an exit status when the program should stop at once (--help,
 * which CLI11 prints), nothing when it should go on; any other mistake throws a one-line error for
 * RunApplication, instead of CLI11's message followed by its "Run with --help" line. */
std::optional<int> ParseCommandLine(CLI::App & app, int argc, char ** argv);

/** Check an option's value with the one range check (vdrr::RequireInRange): unless `range`
 * contains it, throws std::invalid_argument `--delta: expected a positive number, got -1`. */
void RequireOption(const char * option,
                   double value,
                   const ValueRange & range,
                   const std::string & noun,
                   const std::string & unit = "");

/** How imported trees (.tre, .swc, .csv carry no μ, SWC may carry no unit) are read. */
/** The import options (`--mu`, `--swc-units`, `--radius-array`, `--centre`, `--translate`). */
using ImportOptions = VesselImportOptions;

/** Add `--mu`, `--swc-units`, `--radius-array`, `--centre` and `--translate` to a command line. */
void AddImportOptions(CLI::App & app, ImportOptions & options);

/** Read a scene from any vessel format by the file name's ending (vdrr::ReadVesselFile):
 * `*.scene.json`/`*.json`, TubeTK `.tre`, `.swc` (units from its header or --swc-units), `.csv`
 * centreline tables, VTK `.vtk`/`.vtp` polylines (radius from --radius-array); imported trees get μ = --mu or
 * vdrr::DefaultVesselMu. The options are checked against the file (one-line errors: a negative μ, an unknown unit, --mu
 * for a scene file,
 * --swc-units for a file that is not SWC). Then `--centre` moves the tree's bounding-box centre to
 * the isocentre and `--translate X,Y,Z` moves it by that many mm (vdrr::TranslatedScene); a
 * scene's own views stay where they are. */
SceneFile LoadScene(const std::string & file, const ImportOptions & import = {});

/** Where the views come from: a views file, an RTK geometry with a detector, or the scene itself. */
struct ViewOptions
{
  std::string views;
  std::string rtkGeometry;
  std::vector<unsigned> detectorSize { 1024, 1024 };
  std::vector<double> detectorSpacing { 0.2, 0.2 };
};

/** Add `--views`, `--rtk-geometry`, `--detector-size` and `--detector-spacing` to a command line. */
void AddViewOptions(CLI::App & app, ViewOptions & options);

/** The views the options name, or the scene's own (`sceneFileName` for messages). The readers
 * refuse views whose detectors differ (one projection stack, one detector: ProjectionGeometry) with
 * a one-line error naming the file and the view. */
ProjectionGeometry LoadGeometry(const ViewOptions & options,
                                const SceneFile & scene,
                                const std::string & sceneFileName);

/** For what needs a point source (a projector whose CanProjectParallelBeam() is false, an
 * angiogram): throws vdrr::InputError naming the file the views came from (the views file, the RTK
 * geometry or the scene), the first parallel-beam view and `who`. */
void RequirePointSources(const ProjectionGeometry & geometry,
                         const ViewOptions & options,
                         const std::string & sceneFileName,
                         const std::string & who);

/** Compile a scene, turning the geometry's std::invalid_argument into an InputError naming the file. */
std::shared_ptr<const CompiledScene> CompileScene(const Scene & scene,
                                                  const std::string & file,
                                                  const SceneGeometryOptions & options);

/** The projector choices the applications offer, with their parameters. */
struct ProjectorOptions
{
  std::string method = "point";    ///< point | exact | voxel
  double delta = 0.05;             ///< point: lattice step δ, mm (relative L1 below 2% on the coronary views)
  double dropletRadius = 0;        ///< point: ρ, mm; 0 means √3·δ
  bool exclusion = true;           ///< point: the exactly-once rule (off only for debugging)
  unsigned supersampling = 1;      ///< exact: k × k rays per pixel
  double voxelSize = 0.2;          ///< voxel: voxel edge, mm
  unsigned voxelSupersampling = 3; ///< voxel: s³ sub-samples per voxel for partial volume
};

/** Add the projector options to a command line (`--method`, `--delta`, ...). */
void AddProjectorOptions(CLI::App & app, ProjectorOptions & options);

/** Check the options (one-line errors naming the option and value) and make the projector
 * `--method` names through vdrr::ProjectorFactory. What a render would cost it is
 * Projector::EstimateCost. */
Projector::Pointer MakeProjector(const ProjectorOptions & options);

/** Write one view of a line-integral stack as an 8-bit PNG of its intensity I0·exp(−p), windowed
 * [low, I0] to [0, 255] (I0, the unattenuated background, is white). */
void WriteViewPng(const itk::Image<float, 3> * lineIntegrals,
                  unsigned view,
                  double i0,
                  float low,
                  const std::string & file,
                  ImageCompression compression);

} // namespace vdrr

#endif
