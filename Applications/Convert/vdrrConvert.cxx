// vdrr-convert: a vessel tree from one format to another (*.scene.json, TubeTK .tre, SWC, CSV
// centreline table), chosen by the file names' endings.
#include "vdrrApplication.h"
#include "vdrrInputError.h"
#include "vdrrVesselFormats.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <sstream>

namespace
{

struct Options
{
  std::string input;
  std::string output;
  std::optional<double> mu;
  std::string swcUnits;
  double sectionLength = 0.5;
};

int
Convert(const Options & options)
{
  const vdrr::VesselFormat from = vdrr::VesselFormatOf(options.input);
  vdrr::VesselFormatOf(options.output); // refuse an unknown output ending before reading anything
  if (!(options.sectionLength > 0) || !std::isfinite(options.sectionLength))
  {
    std::ostringstream s;
    s << "--section-length: expected a positive number, got " << options.sectionLength;
    throw std::invalid_argument(s.str());
  }
  vdrr::VesselReadOptions read;
  if (options.mu)
  {
    if (!(*options.mu >= 0) || !std::isfinite(*options.mu))
    {
      std::ostringstream s;
      s << "--mu: expected a finite number >= 0 (mm^-1), got " << *options.mu;
      throw std::invalid_argument(s.str());
    }
    if (from == vdrr::VesselFormat::SceneJson)
    {
      throw std::invalid_argument("--mu: a scene file has its own mu; the option is for .tre, .swc and .csv input");
    }
    read.mu = *options.mu;
  }
  if (!options.swcUnits.empty())
  {
    read.swcUnits = vdrr::ParseLengthUnit(options.swcUnits);
    if (!read.swcUnits)
    {
      throw std::invalid_argument("--swc-units: expected mm or um, got '" + options.swcUnits + "'");
    }
    if (from != vdrr::VesselFormat::Swc)
    {
      throw std::invalid_argument("--swc-units: the input is not an SWC file");
    }
  }
  const vdrr::SceneFile scene = vdrr::ReadVesselFile(options.input, read);
  vdrr::SceneGeometryOptions geometry;
  geometry.sectionLength = options.sectionLength;
  // Build the geometry once so that a tree that cannot be rendered is refused here, naming its file.
  const auto compiled = vdrr::CompileScene(scene.scene, options.input, geometry);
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
  CLI::App app{ "Convert a vessel tree between *.scene.json, TubeTK .tre, SWC and CSV centreline tables "
                "(x,y,z,r[,branch]); the formats are told by the file name endings. Curves and radius profiles "
                "are written to .tre/.swc/.csv as points every section length along the curve, with the radius there.",
                "vdrr-convert" };
  app.add_option("input", options.input, "Input tree (.scene.json, .json, .tre, .swc, .csv)")->required();
  app.add_option("output", options.output, "Output tree (.scene.json, .json, .tre, .swc, .csv), written atomically")
    ->required();
  app.add_option("--mu", options.mu,
                 "Attenuation of an imported tree in mm^-1 (.tre/.swc/.csv carry none; default 0.0975, iodinated blood)");
  app.add_option("--swc-units", options.swcUnits, "Unit of an SWC input, mm or um; overrides its '# units:' header line");
  app.add_option("--section-length", options.sectionLength,
                 "Section length d in mm: the spacing of the points written for curves given otherwise")
    ->capture_default_str();
  return vdrr::RunApplication("vdrr-convert", [&] {
    if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
    {
      return *status;
    }
    return Convert(options);
  });
}
