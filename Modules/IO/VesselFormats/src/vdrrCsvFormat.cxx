#include "vdrrVesselFormats.h"

#include "vdrrInputError.h"
#include "vdrrJsonDiagnostics.h"
#include "vdrrVesselFormatsPrivate.h"

#include <fstream>
#include <map>

namespace vdrr
{

namespace
{
using detail::Shown;

std::vector<std::string>
SplitCsv(const std::string & line)
{
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true)
  {
    const auto comma = line.find(',', start);
    fields.push_back(detail::Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos)
    {
      return fields;
    }
    start = comma + 1;
  }
}

std::string
LineField(std::size_t line, const std::string & column)
{
  return "line " + std::to_string(line) + ", column " + column;
}

struct Branch
{
  std::string id;
  std::size_t firstLine = 0;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
};
} // namespace

Scene
ParseCsv(std::istream & in, const std::string & file, const VesselReadOptions & options)
{
  const std::vector<std::string> known { "x", "y", "z", "r", "branch" };
  detail::RepeatedPoints repeated;
  // Column index of x, y, z, r, branch; -1 until the header names it.
  int column[5] = { -1, -1, -1, -1, -1 };
  std::size_t columns = 0;
  bool haveHeader = false;
  std::vector<Branch> branches;
  std::map<std::string, std::size_t> branchIndex;

  std::string text;
  std::size_t lineNumber = 0;
  while (std::getline(in, text))
  {
    ++lineNumber;
    if (lineNumber == 1 && text.compare(0, 3, "\xEF\xBB\xBF") == 0)
    {
      text.erase(0, 3); // a UTF-8 byte order mark, as spreadsheets write
    }
    const std::string line = detail::Trim(text);
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    const auto fields = SplitCsv(line);
    if (!haveHeader)
    {
      haveHeader = true;
      columns = fields.size();
      for (std::size_t i = 0; i < fields.size(); ++i)
      {
        const std::string name = detail::Lower(fields[i]);
        const std::string where = "line " + std::to_string(lineNumber) + ", header column " + std::to_string(i + 1);
        std::size_t k = 0;
        while (k < known.size() && known[k] != name)
        {
          ++k;
        }
        if (k == known.size())
        {
          throw InputError(
            file, where, "unknown column " + Shown(fields[i]) + NearestSuggestion(name, known, "known columns"));
        }
        if (column[k] >= 0)
        {
          throw InputError(file, where, "column " + Shown(fields[i]) + " is given twice");
        }
        column[k] = static_cast<int>(i);
      }
      for (std::size_t k = 0; k < 4; ++k)
      {
        if (column[k] < 0)
        {
          throw InputError(file,
                           "line " + std::to_string(lineNumber) + ", header",
                           "no column " + Shown(known[k]) + " (the header must name x, y, z, r and optionally branch)");
        }
      }
      continue;
    }
    if (fields.size() != columns)
    {
      throw InputError(file,
                       "line " + std::to_string(lineNumber),
                       "expected " + std::to_string(columns) + " values as in the header, got " +
                         std::to_string(fields.size()));
    }
    double value[4];
    for (std::size_t k = 0; k < 4; ++k)
    {
      const std::string & token = fields[column[k]];
      if (!detail::ParseDouble(token, value[k]) || !std::isfinite(value[k]))
      {
        throw InputError(file, LineField(lineNumber, known[k]), "expected a finite number, got " + Shown(token));
      }
    }
    if (!(value[3] > 0))
    {
      throw InputError(file, LineField(lineNumber, "r"), "expected a positive radius, got " + fields[column[3]]);
    }
    std::string id;
    if (column[4] >= 0)
    {
      id = fields[column[4]];
      if (id.empty())
      {
        throw InputError(file, LineField(lineNumber, "branch"), "expected a branch id, got nothing");
      }
    }
    auto [it, inserted] = branchIndex.emplace(id, branches.size());
    if (inserted)
    {
      branches.push_back(Branch { id, lineNumber, {}, {} });
    }
    Branch & branch = branches[it->second];
    const Eigen::Vector3d p(value[0], value[1], value[2]);
    if (!branch.points.empty() && repeated.Repeats(p, branch.points.back(), "line " + std::to_string(lineNumber)))
    {
      continue;
    }
    branch.points.push_back(p);
    branch.radii.push_back(value[3]);
  }
  if (in.bad())
  {
    throw InputError(file, "", "read failed");
  }
  if (!haveHeader)
  {
    throw InputError(file, "header", "no header line (expected columns x, y, z, r and optionally branch)");
  }
  if (branches.empty())
  {
    throw InputError(file, "", "no points after the header");
  }
  SceneObject object;
  object.name = "vessels";
  object.mu = options.mu;
  for (auto & branch : branches)
  {
    if (branch.points.size() < 2)
    {
      throw InputError(file,
                       "line " + std::to_string(branch.firstLine),
                       (column[4] >= 0 ? "branch " + Shown(branch.id) : std::string("the table")) +
                         " has one point; a centreline needs at least two distinct points");
    }
    object.cylinders.push_back(detail::MakeCentrelineCylinder(
      column[4] >= 0 ? "branch-" + branch.id : "branch", std::move(branch.points), std::move(branch.radii)));
  }
  Scene scene;
  scene.objects.push_back(std::move(object));
  repeated.Report(file, options);
  return scene;
}

Scene
ReadCsvFile(const std::string & file, const VesselReadOptions & options)
{
  std::ifstream in(file, std::ios::binary);
  if (!in)
  {
    throw InputError(file, "", "cannot open for reading");
  }
  return ParseCsv(in, file, options);
}

} // namespace vdrr
