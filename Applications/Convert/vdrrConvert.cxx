// vdrr-convert: a vessel tree from one format to another (*.scene.json, TubeTK .tre, SWC, CSV
// centreline table; VTK polylines are read only), chosen by the file names' endings.
#include "vdrrApplication.h"
#include "vdrrInputError.h"
#include "vdrrVesselFormats.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

namespace
{

struct Options
{
  std::string input;
  std::string output;
  vdrr::ImportOptions import;
  double sectionLength = 0.5;
};

int
Convert(const Options & options)
{
  // Refuse unknown endings before reading anything.
  vdrr::VesselFormatOf(options.input);
  vdrr::VesselFormatOf(options.output);
  vdrr::RequireOption("--section-length", options.sectionLength, vdrr::ValueRange::Above(0), "a number");
  const vdrr::SceneFile scene = vdrr::LoadScene(options.input, options.import);
  vdrr::SceneGeometryOptions geometry;
  geometry.sectionLength = options.sectionLength;
  // Build the geometry once so that a tree that cannot be rendered is refused here, naming its file.
  const auto compiled = vdrr::CompileScene(scene.scene, options.input, geometry);
  const std::filesystem::path parent = std::filesystem::path(options.output).parent_path();
  if (!parent.empty())
  {
    std::filesystem::create_directories(parent); // as vdrr-render creates its output directory
  }
  vdrr::WriteVesselFile(scene, options.output, geometry);
  std::cout << "vdrr-convert: " << compiled->Cylinders().size() << " cylinders, " << options.input << " -> "
            << options.output << '\n';
  return 0;
}

} // namespace

int
main(int argc, char ** argv)
{
  Options options;
  CLI::App app { "Convert a vessel tree between *.scene.json, TubeTK .tre, SWC and CSV centreline tables "
                 "(x,y,z,r[,branch]), or from VTK polylines (.vtk, .vtp); the formats are told by the file name "
                 "endings. Curves and radius profiles "
                 "are written to .tre/.swc/.csv as points every section length along the curve, with the radius there.",
                 "vdrr-convert" };
  app.add_option("input", options.input, "Input tree (.scene.json, .json, .tre, .swc, .csv, .vtk, .vtp)")->required();
  app.add_option("output", options.output, "Output tree (.scene.json, .json, .tre, .swc, .csv), written atomically")
    ->required();
  vdrr::AddImportOptions(app, options.import);
  app
    .add_option("--section-length",
                options.sectionLength,
                "Section length d in mm: the spacing of the points written for curves given otherwise")
    ->capture_default_str();
  return vdrr::RunApplication("vdrr-convert",
                              [&]
                              {
                                if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
                                {
                                  return *status;
                                }
                                return Convert(options);
                              });
}
