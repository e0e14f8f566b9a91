#ifndef vdrrVesselFormatsPrivate_h
#define vdrrVesselFormatsPrivate_h

// Pieces the text readers and writers of the vessel formats share; not installed.

#include "vdrrNumberText.h"
#include "vdrrScene.h"
#include "vdrrVesselFormats.h"
#include "vdrrWarning.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace vdrr
{
namespace detail
{

inline std::string
Trim(const std::string & text)
{
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos)
  {
    return {};
  }
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

inline std::string
Lower(std::string text)
{
  for (auto & c : text)
  {
    if (c >= 'A' && c <= 'Z')
    {
      c = static_cast<char>(c - 'A' + 'a');
    }
  }
  return text;
}

/** A token as shown in a message: quoted and cut short. */
inline std::string
Shown(const std::string & token)
{
  std::string text = token.size() > 40 ? token.substr(0, 37) + "..." : token;
  std::string quoted = "\"";
  for (char c : text)
  {
    quoted += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) ? '?' : c;
  }
  return quoted + "\"";
}

/** The whole token as a double, or false (empty, trailing characters, out of range). */
inline bool
ParseDouble(const std::string & token, double & value)
{
  if (token.empty())
  {
    return false;
  }
  const char * begin = token.c_str();
  char * end = nullptr;
  value = std::strtod(begin, &end);
  return end == begin + token.size();
}

/** The whole token as an integer, or false. */
inline bool
ParseInteger(const std::string & token, long long & value)
{
  const char * begin = token.data();
  const char * end = token.data() + token.size();
  if (begin != end && *begin == '+')
  {
    ++begin;
  }
  const auto result = std::from_chars(begin, end, value);
  return begin != end && result.ec == std::errc() && result.ptr == end;
}

/** Repeated consecutive points, as real files have them (a node at its parent's position): the
 * repeat is dropped, keeping the first point's radius, and the file gets one warning line saying
 * how many were merged and where the first was. Nothing else about the geometry changes. */
class RepeatedPoints
{
public:
  /** Whether `p` repeats `previous`; counts it, and remembers where the first one was. */
  bool Repeats(const Eigen::Vector3d & p, const Eigen::Vector3d & previous, const std::string & where)
  {
    if (p != previous)
    {
      return false;
    }
    if (m_Merged++ == 0)
    {
      m_First = where;
    }
    return true;
  }
  /** The warning line, if anything was merged. */
  void Report(const std::string & file, const VesselReadOptions & options) const
  {
    if (m_Merged == 0)
    {
      return;
    }
    const std::string line = file + ": merged " + std::to_string(m_Merged) + " repeated consecutive point" +
                             (m_Merged == 1 ? "" : "s") + " (the first at " + m_First +
                             ") into the point before; nothing else was changed";
    Warn(options.warning, line);
  }

private:
  std::size_t m_Merged = 0;
  std::string m_First;
};

/** A centreline cylinder with a radius per point, built from what the reader checked. */
inline CylinderSpec
MakeCentrelineCylinder(std::string name, std::vector<Eigen::Vector3d> points, std::vector<double> radii)
{
  CylinderSpec cylinder;
  cylinder.name = std::move(name);
  cylinder.trajectory.type = TrajectorySpec::Type::Centreline;
  cylinder.trajectory.points = std::move(points);
  cylinder.trajectory.pointRadii = std::move(radii);
  cylinder.radiusFromPoints = true;
  return cylinder;
}

/** The structure of a MetaIO (.tre) file, checked in full before ITK 5.2's MetaIO parser reads it,
 * because that parser crashes, overflows or loops on malformed headers (Testing/Fuzz/vdrrTreFuzzer
 * found five ways): a Scene header, then Group and Tube objects, each header line `Key = value` in
 * printable ASCII; the numeric fields MetaIO parses (NDims 2 or 3, NObjects, IDs, TransformMatrix,
 * Offset, CenterOfRotation, ElementSpacing, Color, NPoints) with the right count of finite numbers;
 * PointDim plain names including x, y, z and r; NPoints × PointDim point values (ASCII numbers or
 * 32-bit floats) present; NObjects objects. Throws vdrr::InputError naming the line and field. */
void CheckMetaIOStructure(const std::string & file);

} // namespace detail
} // namespace vdrr

#endif
