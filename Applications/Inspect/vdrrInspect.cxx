// vdrr-inspect: what a scene's cylinders look like after slicing: lengths, sections, bounds, profiles.
#include "vdrrApplication.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace
{

struct Options
{
  std::string scene;
  vdrr::ImportOptions import;
  double sectionLength = 0.5;
  double profileStep = 0;
};

void
PrintProfileRow(const std::string & object, const vdrr::GeneralizedCylinder & cylinder, double z)
{
  std::cout << object << ',' << cylinder.Name() << ',' << z << ',' << cylinder.Table().ParameterAtDistance(z) << ','
            << cylinder.RadiusAtDistance(z) << '\n';
}

int
Inspect(const Options & options)
{
  vdrr::RequireOption("--section-length", options.sectionLength, vdrr::ValueRange::Above(0), "a number");
  vdrr::RequireOption("--profile", options.profileStep, vdrr::ValueRange::AtLeast(0), "a step", "mm");
  const vdrr::SceneFile file = vdrr::LoadScene(options.scene, options.import);
  vdrr::SceneGeometryOptions geometry;
  geometry.sectionLength = options.sectionLength;
  const auto scene = vdrr::CompileScene(file.scene, options.scene, geometry);
  const auto & cylinders = scene->Cylinders();
  const auto & objects = scene->Objects();
  std::cout << std::setprecision(10);
  if (options.profileStep > 0)
  {
    // A step far below the cylinders' lengths would print without end: refused before any row.
    double rows = 0;
    for (const auto & cylinder : cylinders)
    {
      rows += std::floor(cylinder.Length() / options.profileStep) + 2;
    }
    constexpr double maxRows = 1e7;
    if (rows > maxRows)
    {
      std::ostringstream s;
      s << "--profile " << options.profileStep << " would print about " << rows << " rows, more than " << maxRows
        << "; raise --profile";
      throw std::invalid_argument(s.str());
    }
    std::cout << "object,cylinder,z,u,radius\n";
    for (std::size_t c = 0; c < cylinders.size(); ++c)
    {
      const auto & cylinder = cylinders[c];
      const std::string & object = objects[scene->CylinderObject()[c]].name;
      const double length = cylinder.Length();
      const auto steps = static_cast<std::uint64_t>(std::floor(length / options.profileStep));
      for (std::uint64_t k = 0; k <= steps; ++k)
      {
        const double z = static_cast<double>(k) * options.profileStep;
        if (z < length)
        {
          PrintProfileRow(object, cylinder, z);
        }
      }
      PrintProfileRow(object, cylinder, length);
    }
    return 0;
  }
  std::cout << "scene " << options.scene << ": " << objects.size() << " objects, " << cylinders.size() << " cylinders, "
            << scene->Sections().size() << " sections at d = " << options.sectionLength << " mm\n";
  std::cout << "object,cylinder,mu,length_mm,sections,min_x,min_y,min_z,max_x,max_y,max_z\n";
  for (std::size_t c = 0; c < cylinders.size(); ++c)
  {
    const auto [first, last] = scene->CylinderSections(static_cast<int>(c));
    Eigen::AlignedBox3d box;
    box.setEmpty();
    for (int s = first; s < last; ++s)
    {
      box.extend(scene->Sections()[s].Bounds());
    }
    std::cout << objects[scene->CylinderObject()[c]].name << ',' << cylinders[c].Name() << ',' << cylinders[c].Mu()
              << ',' << cylinders[c].Length() << ',' << (last - first) << ',' << box.min().x() << ',' << box.min().y()
              << ',' << box.min().z() << ',' << box.max().x() << ',' << box.max().y() << ',' << box.max().z() << '\n';
  }
  return 0;
}

} // namespace

int
main(int argc, char ** argv)
{
  return vdrr::RunApplication(
    "vdrr-inspect",
    [&]()
    {
      Options options;
      CLI::App app { "Describe a scene's generalised cylinders: length, sections and bounds, or radius profiles." };
      app.add_option("scene", options.scene, "Scene or vessel tree (.scene.json, .tre, .swc, .csv, .vtk, .vtp)")
        ->required()
        ->check(CLI::ExistingFile);
      app.add_option("--section-length", options.sectionLength, "Section chord length d in mm")->capture_default_str();
      vdrr::AddImportOptions(app, options.import);
      app.add_option("--profile",
                     options.profileStep,
                     "Print CSV object,cylinder,z,u,radius at z = 0, STEP, 2 STEP, ... and the end point");
      if (const auto status = vdrr::ParseCommandLine(app, argc, argv))
      {
        return *status;
      }
      return Inspect(options);
    });
}
