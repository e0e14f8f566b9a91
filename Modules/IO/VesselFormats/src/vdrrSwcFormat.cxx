#include "vdrrVesselFormats.h"

#include "vdrrInputError.h"
#include "vdrrVesselFormatsPrivate.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <unordered_map>

namespace vdrr
{

namespace
{
using detail::Shown;

struct Node
{
  long long index = 0;
  long long parent = -1;
  std::size_t line = 0;
  Eigen::Vector3d position;
  double radius = 0;
  std::vector<std::size_t> children; ///< node numbers (file order)
};

std::string
LineField(std::size_t line, const char * column)
{
  return "line " + std::to_string(line) + ", column " + column;
}

/** `# units: mm`, `#units = um`, `# Units mm`: the unit word, or empty if the comment is not one. */
std::string
UnitsComment(const std::string & comment)
{
  std::string body = detail::Trim(comment.substr(1));
  const std::string lower = detail::Lower(body);
  for (const char * key : { "units", "unit" })
  {
    const std::string k = key;
    if (lower.compare(0, k.size(), k) == 0 &&
        (lower.size() == k.size() || !std::isalpha(static_cast<unsigned char>(lower[k.size()]))))
    {
      std::string rest = detail::Trim(body.substr(k.size()));
      if (!rest.empty() && (rest[0] == ':' || rest[0] == '='))
      {
        rest = detail::Trim(rest.substr(1));
      }
      else if (rest.find_first_of(" \t") != std::string::npos)
      {
        return {}; // prose that starts with the word ("# units of the tree ..."), not a header line
      }
      return rest.empty() ? std::string("?") : rest;
    }
  }
  return {};
}
} // namespace

Scene
ParseSwc(std::istream & in, const std::string & file, const VesselReadOptions & options)
{
  std::vector<Node> nodes;
  detail::RepeatedPoints repeated;
  std::unordered_map<long long, std::size_t> byIndex;
  std::optional<LengthUnit> headerUnit;
  std::size_t unitLine = 0;

  std::string text;
  std::size_t lineNumber = 0;
  while (std::getline(in, text))
  {
    ++lineNumber;
    const std::string line = detail::Trim(text);
    if (line.empty())
    {
      continue;
    }
    if (line[0] == '#')
    {
      const std::string unit = UnitsComment(line);
      if (!unit.empty())
      {
        const auto parsed = ParseLengthUnit(unit);
        const std::string where = "line " + std::to_string(lineNumber) + ", header units";
        if (!parsed)
        {
          throw InputError(file, where, "unknown unit " + Shown(unit) + " (known: mm, um)");
        }
        if (headerUnit && *headerUnit != *parsed)
        {
          throw InputError(file, where, "units given differently on line " + std::to_string(unitLine));
        }
        headerUnit = parsed;
        unitLine = lineNumber;
      }
      continue;
    }
    std::istringstream fields(line);
    std::vector<std::string> token;
    for (std::string t; fields >> t;)
    {
      if (t[0] == '#')
      {
        break; // a comment after the values
      }
      token.push_back(t);
    }
    if (token.size() != 7)
    {
      throw InputError(file,
                       "line " + std::to_string(lineNumber),
                       "expected 7 values (index type x y z radius parent), got " + std::to_string(token.size()));
    }
    Node node;
    node.line = lineNumber;
    long long type = 0;
    if (!detail::ParseInteger(token[0], node.index) || node.index < 0)
    {
      throw InputError(file, LineField(lineNumber, "index"), "expected a non-negative integer, got " + Shown(token[0]));
    }
    if (!detail::ParseInteger(token[1], type))
    {
      throw InputError(file, LineField(lineNumber, "type"), "expected an integer, got " + Shown(token[1]));
    }
    const char * names[] = { "x", "y", "z", "radius" };
    double value[4];
    for (int k = 0; k < 4; ++k)
    {
      if (!detail::ParseDouble(token[2 + k], value[k]) || !std::isfinite(value[k]))
      {
        throw InputError(file, LineField(lineNumber, names[k]), "expected a finite number, got " + Shown(token[2 + k]));
      }
    }
    if (!(value[3] > 0))
    {
      throw InputError(file, LineField(lineNumber, "radius"), "expected a positive radius, got " + token[5]);
    }
    if (!detail::ParseInteger(token[6], node.parent) || node.parent < -1)
    {
      throw InputError(
        file, LineField(lineNumber, "parent"), "expected -1 (a root) or the index of a node, got " + Shown(token[6]));
    }
    if (node.parent == node.index)
    {
      throw InputError(file, LineField(lineNumber, "parent"), "node " + token[0] + " is its own parent");
    }
    node.position = Eigen::Vector3d(value[0], value[1], value[2]);
    node.radius = value[3];
    const auto [it, inserted] = byIndex.emplace(node.index, nodes.size());
    if (!inserted)
    {
      throw InputError(file,
                       LineField(lineNumber, "index"),
                       "index " + token[0] + " is already used on line " + std::to_string(nodes[it->second].line));
    }
    nodes.push_back(node);
  }
  if (in.bad())
  {
    throw InputError(file, "", "read failed");
  }
  const std::optional<LengthUnit> unit = options.swcUnits ? options.swcUnits : headerUnit;
  if (!unit)
  {
    throw InputError(file,
                     "header units",
                     "no unit given: add a '# units: mm' (or um) line to the header, or give --swc-units mm|um (every "
                     "application that reads a tree takes it)");
  }
  if (nodes.empty())
  {
    throw InputError(file, "", "no nodes");
  }

  std::vector<std::size_t> roots;
  for (std::size_t i = 0; i < nodes.size(); ++i)
  {
    if (nodes[i].parent == -1)
    {
      roots.push_back(i);
      continue;
    }
    const auto parent = byIndex.find(nodes[i].parent);
    if (parent == byIndex.end())
    {
      throw InputError(
        file, LineField(nodes[i].line, "parent"), "no node has index " + std::to_string(nodes[i].parent));
    }
    nodes[parent->second].children.push_back(i);
  }

  // Runs: from a root or a branch point, through nodes of one child, to a leaf or a branch point.
  const double scale = *unit == LengthUnit::Micrometre ? 1e-3 : 1.0;
  SceneObject object;
  object.name = "vessels";
  object.mu = options.mu;
  std::vector<bool> reached(nodes.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> starts; // (from, first child)
  for (const std::size_t root : roots)
  {
    reached[root] = true;
    if (nodes[root].children.empty())
    {
      throw InputError(file,
                       "line " + std::to_string(nodes[root].line),
                       "node " + std::to_string(nodes[root].index) +
                         " is a tree of one point; a vessel needs at least two distinct points");
    }
    for (auto c = nodes[root].children.rbegin(); c != nodes[root].children.rend(); ++c)
    {
      starts.emplace_back(root, *c);
    }
    while (!starts.empty())
    {
      auto [from, next] = starts.back();
      starts.pop_back();
      std::vector<Eigen::Vector3d> points { scale * nodes[from].position };
      std::vector<double> radii { scale * nodes[from].radius };
      while (true)
      {
        const Node & node = nodes[next];
        reached[next] = true;
        const Eigen::Vector3d p = scale * node.position;
        if (!repeated.Repeats(p, points.back(), "line " + std::to_string(node.line)))
        {
          points.push_back(p);
          radii.push_back(scale * node.radius);
        }
        if (node.children.size() != 1)
        {
          for (auto c = node.children.rbegin(); c != node.children.rend(); ++c)
          {
            starts.emplace_back(next, *c);
          }
          break;
        }
        next = node.children.front();
      }
      if (points.size() < 2)
      {
        throw InputError(file,
                         "line " + std::to_string(nodes[from].line),
                         "node " + std::to_string(nodes[from].index) +
                           " starts a run of one distinct point (its nodes repeat its position); a vessel needs "
                           "at least two distinct points");
      }
      object.cylinders.push_back(detail::MakeCentrelineCylinder(
        "run-" + std::to_string(object.cylinders.size()), std::move(points), std::move(radii)));
    }
  }
  for (std::size_t i = 0; i < nodes.size(); ++i)
  {
    if (!reached[i])
    {
      throw InputError(file,
                       LineField(nodes[i].line, "parent"),
                       "node " + std::to_string(nodes[i].index) +
                         " is on a cycle of parents (it never reaches a root)");
    }
  }
  Scene scene;
  scene.objects.push_back(std::move(object));
  repeated.Report(file, options);
  return scene;
}

Scene
ReadSwcFile(const std::string & file, const VesselReadOptions & options)
{
  std::ifstream in(file, std::ios::binary);
  if (!in)
  {
    throw InputError(file, "", "cannot open for reading");
  }
  return ParseSwc(in, file, options);
}

} // namespace vdrr
