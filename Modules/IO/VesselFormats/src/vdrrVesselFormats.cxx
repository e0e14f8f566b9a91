#include "vdrrVesselFormats.h"

#include "vdrrAtomicFile.h"
#include "vdrrInputError.h"
#include "vdrrVesselFormatsPrivate.h"

#include <set>
#include <stdexcept>

namespace vdrr
{

namespace
{
bool
EndsWith(const std::string & text, const std::string & ending)
{
  return text.size() >= ending.size() && text.compare(text.size() - ending.size(), ending.size(), ending) == 0;
}
} // namespace

VesselFormat
VesselFormatOf(const std::string & file)
{
  const std::string name = detail::Lower(file);
  if (EndsWith(name, ".json"))
  {
    return VesselFormat::SceneJson;
  }
  if (EndsWith(name, ".tre"))
  {
    return VesselFormat::Tre;
  }
  if (EndsWith(name, ".swc"))
  {
    return VesselFormat::Swc;
  }
  if (EndsWith(name, ".csv"))
  {
    return VesselFormat::Csv;
  }
  if (EndsWith(name, ".vtk"))
  {
    return VesselFormat::Vtk;
  }
  if (EndsWith(name, ".vtp"))
  {
    return VesselFormat::Vtp;
  }
  throw InputError(file, "", "unknown file type (known endings: .scene.json, .json, .tre, .swc, .csv, .vtk, .vtp)");
}

std::optional<LengthUnit>
ParseLengthUnit(const std::string & text)
{
  const std::string unit = detail::Lower(detail::Trim(text));
  for (const char * mm : { "mm", "millimetre", "millimetres", "millimeter", "millimeters" })
  {
    if (unit == mm)
    {
      return LengthUnit::Millimetre;
    }
  }
  for (const char * um : { "um",
                           "\xc2\xb5m",
                           "\xce\xbcm",
                           "micron",
                           "microns",
                           "micrometre",
                           "micrometres",
                           "micrometer",
                           "micrometers" })
  {
    if (unit == um)
    {
      return LengthUnit::Micrometre;
    }
  }
  return std::nullopt;
}

SceneFile
ReadVesselFile(const std::string & file, const VesselReadOptions & options)
{
  if (!(options.mu >= 0) || !std::isfinite(options.mu))
  {
    throw std::invalid_argument("mu: expected a finite number >= 0 (mm^-1), got " + std::to_string(options.mu));
  }
  switch (VesselFormatOf(file))
  {
    case VesselFormat::SceneJson:
      return ReadSceneFile(file);
    case VesselFormat::Tre:
      return SceneFile { ReadTreFile(file, options), std::nullopt };
    case VesselFormat::Swc:
      return SceneFile { ReadSwcFile(file, options), std::nullopt };
    case VesselFormat::Csv:
      return SceneFile { ReadCsvFile(file, options), std::nullopt };
    case VesselFormat::Vtk:
      return SceneFile { ReadVtkFile(file, options), std::nullopt };
    case VesselFormat::Vtp:
      return SceneFile { ReadVtpFile(file, options), std::nullopt };
  }
  throw std::logic_error("unreachable");
}

std::vector<SampledCentreline>
SampleCentrelines(const Scene & scene, const SceneGeometryOptions & options)
{
  std::vector<SampledCentreline> lines;
  for (const auto & object : scene.objects)
  {
    if (object.expression)
    {
      // Only the union of all the object's cylinders, each once, survives a list of tubes.
      const auto & e = *object.expression;
      bool pureUnion = e.op == CsgExpression::Op::Cylinder && object.cylinders.size() == 1;
      if (e.op == CsgExpression::Op::Union)
      {
        std::set<std::string> leaves;
        pureUnion = true;
        for (const auto & a : e.args)
        {
          pureUnion = pureUnion && a.op == CsgExpression::Op::Cylinder && leaves.insert(a.cylinder).second;
        }
        pureUnion = pureUnion && leaves.size() == object.cylinders.size();
      }
      if (!pureUnion)
      {
        throw std::invalid_argument("object '" + object.name + "': its expression is not the union of all its " +
                                    "cylinders, which .tre, SWC and CSV cannot express");
      }
    }
    for (const auto & spec : object.cylinders)
    {
      if (spec.section.shape != CrossSectionSpec::Shape::Circle)
      {
        throw std::invalid_argument("cylinder '" + spec.name + "': an elliptic cross-section cannot be written to " +
                                    ".tre, SWC or CSV (their tubes are circular)");
      }
      SampledCentreline line;
      line.name = spec.name;
      const auto & t = spec.trajectory;
      if (t.type == TrajectorySpec::Type::Centreline && spec.radiusFromPoints && t.pointRadii.size() == t.points.size())
      {
        line.points = t.points;
        line.radii = t.pointRadii;
        lines.push_back(std::move(line));
        continue;
      }
      const GeneralizedCylinder cylinder(spec, 0.0, options.sectionLength);
      const auto & table = cylinder.Table();
      const std::size_t n = table.NumberOfEntries();
      for (std::size_t i = 0; i < n; ++i)
      {
        // A remainder this short is below what float (.tre) or a reader's distinctness check keeps.
        if (i == n - 2 && n > 2 && table.Z()[n - 1] - table.Z()[n - 2] < 0.01 * table.ChordLength())
        {
          continue;
        }
        line.points.push_back(cylinder.GetTrajectory().Evaluate(table.U()[i]));
        line.radii.push_back(cylinder.RadiusAtDistance(table.Z()[i]));
      }
      lines.push_back(std::move(line));
    }
  }
  if (lines.empty())
  {
    throw std::invalid_argument("the scene has no cylinders to write");
  }
  return lines;
}

std::string
SwcText(const Scene & scene, const SceneGeometryOptions & options)
{
  std::string text = "# SWC written by VesselDRR: index type x y z radius parent\n"
                     "# units: mm\n"
                     "# Each cylinder is its own root chain (type 0, undefined); its name follows 'cylinder'.\n";
  long long index = 0;
  for (const auto & line : SampleCentrelines(scene, options))
  {
    text += "# cylinder " + line.name + "\n";
    const long long first = index + 1;
    for (std::size_t k = 0; k < line.points.size(); ++k)
    {
      ++index;
      const auto & p = line.points[k];
      text += std::to_string(index) + " 0 " + ExactNumberText(p.x()) + " " + ExactNumberText(p.y()) + " " +
              ExactNumberText(p.z()) + " " + ExactNumberText(line.radii[k]) + " " +
              std::to_string(k == 0 ? -1 : (first + static_cast<long long>(k) - 1)) + "\n";
    }
  }
  return text;
}

void
WriteSwcFile(const Scene & scene, const std::string & file, const SceneGeometryOptions & options)
{
  WriteTextFileAtomically(file, SwcText(scene, options));
}

std::string
CsvText(const Scene & scene, const SceneGeometryOptions & options)
{
  std::string text = "branch,x,y,z,r\n";
  std::size_t branch = 0;
  for (const auto & line : SampleCentrelines(scene, options))
  {
    for (std::size_t k = 0; k < line.points.size(); ++k)
    {
      const auto & p = line.points[k];
      text += std::to_string(branch) + "," + ExactNumberText(p.x()) + "," + ExactNumberText(p.y()) + "," +
              ExactNumberText(p.z()) + "," + ExactNumberText(line.radii[k]) + "\n";
    }
    ++branch;
  }
  return text;
}

void
WriteCsvFile(const Scene & scene, const std::string & file, const SceneGeometryOptions & options)
{
  WriteTextFileAtomically(file, CsvText(scene, options));
}

void
WriteVesselFile(const SceneFile & scene, const std::string & file, const SceneGeometryOptions & options)
{
  switch (VesselFormatOf(file))
  {
    case VesselFormat::SceneJson:
      WriteSceneFile(scene.scene, file, scene.views);
      return;
    case VesselFormat::Tre:
      WriteTreFile(scene.scene, file, options);
      return;
    case VesselFormat::Swc:
      WriteSwcFile(scene.scene, file, options);
      return;
    case VesselFormat::Csv:
      WriteCsvFile(scene.scene, file, options);
      return;
    case VesselFormat::Vtk:
    case VesselFormat::Vtp:
      throw InputError(file, "", "VTK files are read, not written (write .scene.json, .tre, .swc or .csv)");
  }
}

} // namespace vdrr
