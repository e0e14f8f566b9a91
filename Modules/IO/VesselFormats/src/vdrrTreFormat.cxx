#include "vdrrVesselFormats.h"

#include "vdrrAtomicFile.h"
#include "vdrrInputError.h"
#include "vdrrJsonDiagnostics.h"
#include "vdrrVesselFormatsPrivate.h"

#include "itkGroupSpatialObject.h"
#include "itkSpatialObjectWriter.h"
#include "itkTubeSpatialObject.h"
#include "metaScene.h"
#include "metaTube.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

namespace vdrr
{

namespace
{
using SpatialObjectType = itk::SpatialObject<3>;
using TubeType = itk::TubeSpatialObject<3>;
using GroupType = itk::GroupSpatialObject<3>;

/** MetaIO reports parse problems on std::cerr and std::cout before ITK throws: keep them off the
 * terminal (an application's error is one line) and hand them to the message instead. */
class CapturedErrorStream
{
public:
  CapturedErrorStream()
    : m_Saved(std::cerr.rdbuf(m_Buffer.rdbuf()))
    , m_SavedOut(std::cout.rdbuf(m_Buffer.rdbuf()))
  {
  }
  ~CapturedErrorStream()
  {
    std::cerr.rdbuf(m_Saved);
    std::cout.rdbuf(m_SavedOut);
  }
  CapturedErrorStream(const CapturedErrorStream &) = delete;
  CapturedErrorStream & operator=(const CapturedErrorStream &) = delete;

  std::string FirstLine() const
  {
    std::string line = detail::Trim(m_Buffer.str());
    const auto end = line.find('\n');
    return detail::Trim(end == std::string::npos ? line : line.substr(0, end));
  }

private:
  std::ostringstream m_Buffer;
  std::streambuf * m_Saved;
  std::streambuf * m_SavedOut;
};

std::string
TubeField(std::size_t k, int id)
{
  return "tube " + std::to_string(k) + " (Id " + std::to_string(id) + ")";
}

struct Tube
{
  int id = -1;
  std::string name;
  int parentTube = -1; ///< index into the tube list, -1 when the parent is not a tube
  std::vector<Eigen::Vector3d> points;
  std::vector<double> radii;
};

/** The point of the polyline closest to x, with the radius interpolated there. */
std::pair<Eigen::Vector3d, double>
ClosestOnPolyline(const Tube & tube, const Eigen::Vector3d & x)
{
  Eigen::Vector3d best = tube.points.front();
  double bestRadius = tube.radii.front();
  double bestDistance = (x - best).squaredNorm();
  for (std::size_t k = 0; k + 1 < tube.points.size(); ++k)
  {
    const Eigen::Vector3d a = tube.points[k];
    const Eigen::Vector3d ab = tube.points[k + 1] - a;
    const double t = std::clamp((x - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector3d p = a + t * ab;
    const double distance = (x - p).squaredNorm();
    if (distance < bestDistance)
    {
      best = p;
      bestDistance = distance;
      bestRadius = tube.radii[k] + t * (tube.radii[k + 1] - tube.radii[k]);
    }
  }
  return { best, bestRadius };
}
} // namespace

Scene
ReadTreFile(const std::string & file, const VesselReadOptions & options)
{
  detail::RepeatedPoints repeated;
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error))
  {
    throw InputError(file, "", "cannot open for reading");
  }
  // ITK 5.2's SpatialObjectReader loses every object's TransformMatrix/Offset: MetaSceneConverter
  // sets the object-to-parent transform in place and AddChild() then recomputes it so that the
  // object keeps its (not yet computed, identity) world transform. So the MetaScene ITK reads is
  // read here directly, with ITK's MetaIO, and the transforms are composed along the ParentIDs
  // as ITK documents them: world = parent's world ∘ (x -> TransformMatrix·x + Offset).
  detail::CheckMetaIOStructure(file);
  MetaScene meta;
  {
    CapturedErrorStream captured;
    bool read = false;
    try
    {
      read = meta.Read(file.c_str());
    }
    catch (const std::exception & e)
    {
      // MetaIO's header parser throws std::out_of_range from std::string::substr on some
      // malformed lines (found by Testing/Fuzz/vdrrTreFuzzer): that is a bad file too.
      throw InputError(file, "", std::string("not a readable MetaIO (.tre) file: ") + e.what());
    }
    if (!read)
    {
      const std::string detail = captured.FirstLine();
      throw InputError(
        file, "", "not a readable MetaIO (.tre) file" + (detail.empty() ? std::string() : ": " + detail));
    }
  }
  struct MetaEntry
  {
    const MetaObject * object;
    Eigen::Affine3d toParent;
    int parent = -1; ///< index into entries, -1 for the top
    std::optional<Eigen::Affine3d> toWorld;
  };
  std::vector<MetaEntry> entries;
  std::map<int, std::size_t> byId;
  for (const MetaObject * object : *meta.GetObjectList())
  {
    if (object->NDims() != 3)
    {
      throw InputError(file,
                       "object " + std::to_string(entries.size()) + " NDims",
                       "expected 3 dimensions, got " + std::to_string(object->NDims()));
    }
    Eigen::Affine3d t = Eigen::Affine3d::Identity();
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        t.linear()(r, c) = object->TransformMatrix()[3 * r + c];
      }
      t.translation()[r] = object->Offset()[r];
    }
    const std::string field = "object " + std::to_string(entries.size()) + " (Id " + std::to_string(object->ID()) + ")";
    if (!t.matrix().allFinite() || std::abs(t.linear().determinant()) < 1e-12)
    {
      throw InputError(file, field + " TransformMatrix", "expected a finite, invertible transform");
    }
    if (object->ID() >= 0 && !byId.emplace(object->ID(), entries.size()).second)
    {
      throw InputError(file, field + " ID", "Id " + std::to_string(object->ID()) + " is used twice");
    }
    entries.push_back(MetaEntry { object, t, -1, std::nullopt });
  }
  for (std::size_t i = 0; i < entries.size(); ++i)
  {
    const int parentId = entries[i].object->ParentID();
    if (parentId < 0)
    {
      continue;
    }
    const auto found = byId.find(parentId);
    if (found == byId.end())
    {
      throw InputError(file,
                       "object " + std::to_string(i) + " (Id " + std::to_string(entries[i].object->ID()) + ") ParentID",
                       "no object has Id " + std::to_string(parentId));
    }
    entries[i].parent = static_cast<int>(found->second);
  }
  for (std::size_t i = 0; i < entries.size(); ++i)
  {
    std::vector<std::size_t> chain { i };
    while (!entries[chain.back()].toWorld && entries[chain.back()].parent >= 0)
    {
      chain.push_back(static_cast<std::size_t>(entries[chain.back()].parent));
      if (chain.size() > entries.size())
      {
        throw InputError(file,
                         "object " + std::to_string(i) + " (Id " + std::to_string(entries[i].object->ID()) +
                           ") ParentID",
                         "the ParentIDs form a cycle");
      }
    }
    Eigen::Affine3d world =
      entries[chain.back()].toWorld ? *entries[chain.back()].toWorld : entries[chain.back()].toParent;
    entries[chain.back()].toWorld = world;
    for (auto it = chain.rbegin() + 1; it != chain.rend(); ++it)
    {
      world = world * entries[*it].toParent;
      entries[*it].toWorld = world;
    }
  }

  std::vector<Tube> tubes;
  std::map<std::size_t, int> tubeOfEntry;
  for (std::size_t i = 0; i < entries.size(); ++i)
  {
    const auto * object = dynamic_cast<const MetaTube *>(entries[i].object);
    if (object == nullptr)
    {
      continue;
    }
    const std::size_t k = tubes.size();
    const std::string field = TubeField(k, object->ID());
    const Eigen::Affine3d & world = *entries[i].toWorld;
    // A radius is a length: scaled by the transform's mean scale (exact for rigid and uniform scaling).
    const double radiusScale = std::cbrt(std::abs(world.linear().determinant()));
    Tube tube;
    tube.id = object->ID();
    tube.name = detail::Trim(object->Name());
    tubeOfEntry[i] = static_cast<int>(k);
    std::size_t j = 0;
    for (const auto * point : object->GetPoints())
    {
      const std::string pointField = field + " point " + std::to_string(j);
      Eigen::Vector3d local;
      for (int d = 0; d < 3; ++d)
      {
        local[d] = static_cast<double>(point->m_X[d]) * object->ElementSpacing(d);
      }
      const Eigen::Vector3d p = world * local;
      const double radius = static_cast<double>(point->m_R) * object->ElementSpacing(0) * radiusScale;
      if (!p.allFinite())
      {
        throw InputError(file,
                         pointField,
                         "expected a finite position, got (" + ExactNumberText(p.x()) + ", " + ExactNumberText(p.y()) +
                           ", " + ExactNumberText(p.z()) + ")");
      }
      if (!(radius > 0) || !std::isfinite(radius))
      {
        throw InputError(file, pointField, "expected a positive radius, got " + ExactNumberText(radius));
      }
      if (tube.points.empty() || !repeated.Repeats(p, tube.points.back(), pointField))
      {
        tube.points.push_back(p);
        tube.radii.push_back(radius);
      }
      ++j;
    }
    if (tube.points.size() < 2)
    {
      throw InputError(file,
                       field,
                       "has " + std::to_string(tube.points.size()) +
                         " point(s); a tube needs at least two distinct points");
    }
    tubes.push_back(std::move(tube));
  }
  if (tubes.empty())
  {
    throw InputError(file, "", "no tubes (ObjectType = Tube) in the file");
  }
  for (const auto & [entry, k] : tubeOfEntry)
  {
    const int parent = entries[entry].parent;
    const auto found = parent >= 0 ? tubeOfEntry.find(static_cast<std::size_t>(parent)) : tubeOfEntry.end();
    tubes[k].parentTube = found == tubeOfEntry.end() ? -1 : found->second;
  }

  SceneObject object;
  object.name = "vessels";
  object.mu = options.mu;
  for (std::size_t k = 0; k < tubes.size(); ++k)
  {
    Tube tube = tubes[k];
    if (tube.parentTube >= 0)
    {
      // The junction: the child's end nearer its parent reaches onto the parent's centreline, so
      // that the union overlaps there and the exactly-once rule counts it once.
      const Tube & parent = tubes[tube.parentTube];
      const auto [atFirst, firstRadius] = ClosestOnPolyline(parent, tube.points.front());
      const auto [atLast, lastRadius] = ClosestOnPolyline(parent, tube.points.back());
      const double dFirst = (atFirst - tube.points.front()).norm();
      const double dLast = (atLast - tube.points.back()).norm();
      const bool first = dFirst <= dLast;
      const double distance = first ? dFirst : dLast;
      const double reach = (first ? firstRadius : lastRadius) + 2 * (first ? tube.radii.front() : tube.radii.back());
      if (distance > 1e-6 && distance <= reach)
      {
        if (first)
        {
          tube.points.insert(tube.points.begin(), atFirst);
          tube.radii.insert(tube.radii.begin(), tube.radii.front());
        }
        else
        {
          tube.points.push_back(atLast);
          tube.radii.push_back(tube.radii.back());
        }
      }
    }
    // The tube's Name when it has one (the writer stores the cylinder's name there), else its Id.
    std::string name =
      tube.name.empty() ? "tube-" + std::to_string(tube.id >= 0 ? tube.id : static_cast<int>(k)) : tube.name;
    object.cylinders.push_back(
      detail::MakeCentrelineCylinder(std::move(name), std::move(tube.points), std::move(tube.radii)));
  }
  // Names must be unique within an object; MetaIO names need not be.
  std::set<std::string> names;
  for (std::size_t k = 0; k < object.cylinders.size(); ++k)
  {
    while (!names.insert(object.cylinders[k].name).second)
    {
      object.cylinders[k].name += "-" + std::to_string(k);
    }
  }
  Scene scene;
  scene.objects.push_back(std::move(object));
  repeated.Report(file, options);
  return scene;
}

void
WriteTreFile(const Scene & scene, const std::string & file, const SceneGeometryOptions & options)
{
  const auto lines = SampleCentrelines(scene, options);
  auto group = GroupType::New();
  group->SetId(0);
  int id = 0;
  for (const auto & line : lines)
  {
    auto tube = TubeType::New();
    tube->SetId(++id);
    tube->GetProperty().SetName(line.name);
    TubeType::TubePointListType points;
    for (std::size_t k = 0; k < line.points.size(); ++k)
    {
      TubeType::TubePointType point;
      TubeType::PointType position;
      for (unsigned d = 0; d < 3; ++d)
      {
        position[d] = line.points[k][d];
      }
      point.SetPositionInObjectSpace(position);
      point.SetRadiusInObjectSpace(line.radii[k]);
      points.push_back(point);
    }
    tube->SetPoints(points);
    tube->Update();
    group->AddChild(tube);
  }
  group->Update();
  WriteFileAtomically(file,
                      [&](const std::string & temporary)
                      {
                        using WriterType = itk::SpatialObjectWriter<3>;
                        auto writer = WriterType::New();
                        writer->SetInput(group);
                        writer->SetFileName(temporary);
                        // ASCII would keep 6 significant digits; binary keeps the full 32-bit float MetaIO holds.
                        writer->SetBinaryPoints(true);
                        writer->Update();
                      });
}

} // namespace vdrr
