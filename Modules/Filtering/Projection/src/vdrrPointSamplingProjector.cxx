#include "vdrrPointSamplingProjector.h"

#include "vdrrSectionIndex.h"
#include "vdrrSplatter.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace vdrr
{

namespace
{
/** A rendered lattice point: its integer lattice coordinates and μ. */
struct Droplet
{
  std::int32_t i, j, k;
  float mu;
};

struct LatticeBox
{
  std::int64_t lo[3];
  std::int64_t hi[3];

  std::uint64_t
  Count() const
  {
    std::uint64_t n = 1;
    for (int a = 0; a < 3; ++a)
    {
      n *= static_cast<std::uint64_t>(hi[a] - lo[a] + 1);
    }
    return n;
  }
};

/** METHOD.md §5: snap outward to the global lattice, lo = δ⌊lo/δ⌋, hi = δ⌈hi/δ⌉ (as indices). */
LatticeBox
SnapToLattice(const Eigen::AlignedBox3d & box, double delta)
{
  LatticeBox b;
  for (int a = 0; a < 3; ++a)
  {
    const double lo = std::floor(box.min()[a] / delta);
    const double hi = std::ceil(box.max()[a] / delta);
    if (!(lo > -2.0e9 && hi < 2.0e9))
    {
      throw std::invalid_argument("the scene extends beyond the lattice coordinates that δ allows");
    }
    b.lo[a] = static_cast<std::int64_t>(lo);
    b.hi[a] = static_cast<std::int64_t>(hi);
  }
  return b;
}

/** The membership rule of METHOD.md §6 for a point x of section `s`. */
class MembershipTest
{
public:
  MembershipTest(const CompiledScene & scene, const SectionIndex & index, bool exclusion)
    : m_Scene(scene)
    , m_Sections(scene.Sections())
    , m_Index(index)
    , m_Exclusion(exclusion)
  {
    // The common case (every object so far a plain union) needs no expression evaluation.
    bool allUnion = true;
    for (const auto & o : scene.Objects())
    {
      allUnion = allUnion && o.pureUnion;
      m_UnionUpTo.push_back(allUnion);
    }
  }

  bool
  Accept(const Section & s, const Eigen::Vector3d & x) const
  {
    if (!m_Exclusion)
    {
      const auto & object = m_Scene.Objects()[s.object];
      return object.pureUnion || EvaluateObject(s.object, x, s.cylinder);
    }
    const auto [first, last] = m_Index.Candidates(x);
    if (m_UnionUpTo[s.object])
    {
      // Rendered before = inside any earlier (rendered) section.
      for (const int * c = first; c != last && *c < s.order; ++c)
      {
        const Section & other = m_Sections[*c];
        if (other.rendered && other.Contains(x))
        {
          return false;
        }
      }
      return true;
    }
    return AcceptGeneral(s, x, first, last);
  }

private:
  /** Full rule: not in an earlier rendered section of this object, not in any earlier object's
   * expression, and inside this object's expression. */
  bool
  AcceptGeneral(const Section & s, const Eigen::Vector3d & x, const int * first, const int * last) const
  {
    // Cylinders (of objects up to this one) that contain x; a handful at most.
    int inside[64];
    int count = 0;
    inside[count++] = s.cylinder;
    for (const int * c = first; c != last; ++c)
    {
      const Section & other = m_Sections[*c];
      if (other.object > s.object)
      {
        break;
      }
      if (*c == s.order || !other.Contains(x))
      {
        continue;
      }
      if (other.object == s.object && other.rendered && *c < s.order)
      {
        return false;
      }
      if (count < 64 && std::find(inside, inside + count, other.cylinder) == inside + count)
      {
        inside[count++] = other.cylinder;
      }
    }
    const auto contains = [&](int cylinder) { return std::find(inside, inside + count, cylinder) != inside + count; };
    const auto & objects = m_Scene.Objects();
    const auto & cylinderObject = m_Scene.CylinderObject();
    for (int n = 1; n < count; ++n)
    {
      const int o = cylinderObject[inside[n]];
      if (o < s.object && objects[o].expression.Evaluate(contains))
      {
        return false;
      }
    }
    return objects[s.object].expression.Evaluate(contains);
  }

  bool
  EvaluateObject(int object, const Eigen::Vector3d & x, int knownCylinder) const
  {
    const auto [first, last] = m_Index.Candidates(x);
    const auto contains = [&](int cylinder) {
      if (cylinder == knownCylinder)
      {
        return true;
      }
      for (const int * c = first; c != last; ++c)
      {
        if (m_Sections[*c].cylinder == cylinder && m_Sections[*c].Contains(x))
        {
          return true;
        }
      }
      return false;
    };
    return m_Scene.Objects()[object].expression.Evaluate(contains);
  }

  const CompiledScene & m_Scene;
  const std::vector<Section> & m_Sections;
  const SectionIndex & m_Index;
  bool m_Exclusion;
  std::vector<bool> m_UnionUpTo;
};
} // namespace

double
PointSamplingProjector::GetEffectiveDropletRadius() const
{
  return m_DropletRadius > 0 ? m_DropletRadius : std::sqrt(3.0) * m_Delta;
}

std::uint64_t
PointSamplingProjector::EstimateSamples(const CompiledScene & scene) const
{
  if (!(m_Delta > 0) || !std::isfinite(m_Delta))
  {
    throw std::invalid_argument("delta must be a positive number");
  }
  double total = 0;
  for (const Section & s : scene.Sections())
  {
    if (!s.rendered)
    {
      continue;
    }
    const Eigen::Vector3d n = (s.Bounds().sizes() / m_Delta).array() + 2;
    total += n.prod();
  }
  return total > 1.8e19 ? std::uint64_t(-1) : static_cast<std::uint64_t>(total);
}

void
PointSamplingProjector::Project(const CompiledScene & scene,
                                const ProjectionGeometry & geometry,
                                const ProjectionTarget & target)
{
  if (!(m_Delta > 0) || !std::isfinite(m_Delta))
  {
    throw std::invalid_argument("delta must be a positive number");
  }
  const double rho = GetEffectiveDropletRadius();
  if (!(rho > 0) || !std::isfinite(rho))
  {
    throw std::invalid_argument("droplet radius must be a positive number");
  }
  m_Statistics = ProjectorStatistics{};
  const std::vector<Section> & sections = scene.Sections();
  m_Statistics.sections = sections.size();
  const SectionIndex index(sections);
  const MembershipTest membership(scene, index, m_Exclusion);
  // METHOD.md §7: each droplet stands for a cell of volume δ³ while ∫ s(b) dA = (4/3)πρ³.
  const double weight = m_Delta * m_Delta * m_Delta / (4.0 / 3.0 * M_PI * rho * rho * rho);
  const Splatter splatter(geometry, rho, weight);

  std::vector<int> order;
  std::vector<LatticeBox> boxes(sections.size());
  std::uint64_t totalPoints = 0;
  for (const Section & s : sections)
  {
    if (s.rendered)
    {
      order.push_back(s.order);
      boxes[s.order] = SnapToLattice(s.Bounds(), m_Delta);
      totalPoints += boxes[s.order].Count();
    }
  }

  itk::MultiThreaderBase * threader = target.threader;
  const auto parallel = [threader](std::size_t n, const std::function<void(std::size_t)> & body) {
    if (threader)
    {
      threader->ParallelizeArray(0, n, [&body](itk::SizeValueType i) { body(i); }, nullptr);
    }
    else
    {
      for (std::size_t i = 0; i < n; ++i)
        body(i);
    }
  };
  const unsigned workUnits = threader ? std::max(1u, threader->GetNumberOfWorkUnits()) : 1u;
  const std::size_t views = geometry.NumberOfViews();
  const unsigned rows = views ? geometry.View(0).Detector().size[1] : 0;
  // Enough (view, band) tasks to keep every work unit busy; the bands do not change the result.
  const unsigned bandsPerView = std::max(1u, std::min(rows, static_cast<unsigned>((2 * workUnits + views - 1) / std::max<std::size_t>(views, 1))));

  std::vector<std::vector<Droplet>> accepted;
  std::vector<std::uint64_t> tested;
  std::uint64_t pointsDone = 0;
  std::size_t next = 0;
  while (next < order.size())
  {
    // One batch: consecutive sections up to the point budget (at least one section).
    std::size_t end = next;
    std::uint64_t batchPoints = 0;
    while (end < order.size() && (end == next || batchPoints + boxes[order[end]].Count() <= m_MaximumPointsPerBatch))
    {
      batchPoints += boxes[order[end]].Count();
      ++end;
    }
    const std::size_t batch = end - next;
    accepted.assign(batch, {});
    tested.assign(batch, 0);

    parallel(batch, [&](std::size_t b) {
      const Section & s = sections[order[next + b]];
      const LatticeBox & box = boxes[s.order];
      const float mu = static_cast<float>(scene.Cylinders()[s.cylinder].Mu());
      std::vector<Droplet> & out = accepted[b];
      std::uint64_t n = 0;
      Eigen::Vector3d x;
      for (std::int64_t k = box.lo[2]; k <= box.hi[2]; ++k)
      {
        x.z() = static_cast<double>(k) * m_Delta;
        for (std::int64_t j = box.lo[1]; j <= box.hi[1]; ++j)
        {
          x.y() = static_cast<double>(j) * m_Delta;
          for (std::int64_t i = box.lo[0]; i <= box.hi[0]; ++i)
          {
            x.x() = static_cast<double>(i) * m_Delta;
            ++n;
            if (s.Contains(x) && membership.Accept(s, x))
            {
              out.push_back({ static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), static_cast<std::int32_t>(k), mu });
            }
          }
        }
      }
      tested[b] = n;
    });

    std::uint64_t batchAccepted = 0;
    for (std::size_t b = 0; b < batch; ++b)
    {
      m_Statistics.samplesTested += tested[b];
      batchAccepted += accepted[b].size();
    }
    m_Statistics.samplesAccepted += batchAccepted;
    m_Statistics.peakWorkingBytes =
      std::max<std::uint64_t>(m_Statistics.peakWorkingBytes, batchAccepted * sizeof(Droplet));

    // Splat the batch into every view (METHOD.md §7, several views in one pass).
    parallel(views * bandsPerView, [&](std::size_t task) {
      const std::size_t v = task / bandsPerView;
      const unsigned band = static_cast<unsigned>(task % bandsPerView);
      const unsigned rowBegin = static_cast<unsigned>(static_cast<std::uint64_t>(rows) * band / bandsPerView);
      const unsigned rowEnd = static_cast<unsigned>(static_cast<std::uint64_t>(rows) * (band + 1) / bandsPerView);
      float * image = target.lineIntegrals + v * splatter.PixelsPerView();
      for (std::size_t b = 0; b < batch; ++b)
      {
        for (const Droplet & d : accepted[b])
        {
          const Eigen::Vector3d x(d.i * m_Delta, d.j * m_Delta, d.k * m_Delta);
          splatter.Splat(v, x, d.mu, image, rowBegin, rowEnd);
        }
      }
    });

    pointsDone += batchPoints;
    next = end;
    if (target.progress)
    {
      target.progress(totalPoints ? static_cast<double>(pointsDone) / static_cast<double>(totalPoints) : 1.0);
    }
  }
  m_Statistics.peakWorkingBytes += index.NumberOfEntries() * sizeof(int) + index.NumberOfCells() * sizeof(std::uint32_t) +
                                   sections.size() * (sizeof(Section) + sizeof(LatticeBox));
}

void
PointSamplingProjector::PrintSelf(std::ostream & os, itk::Indent indent) const
{
  Superclass::PrintSelf(os, indent);
  os << indent << "Delta: " << m_Delta << " mm\n";
  os << indent << "DropletRadius: " << m_DropletRadius << " mm (effective " << GetEffectiveDropletRadius() << ")\n";
  os << indent << "Exclusion: " << (m_Exclusion ? "On" : "Off") << '\n';
  os << indent << "MaximumPointsPerBatch: " << m_MaximumPointsPerBatch << '\n';
}

} // namespace vdrr
