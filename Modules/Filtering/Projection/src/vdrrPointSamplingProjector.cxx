#include "vdrrPointSamplingProjector.h"

#include "vdrrSceneMembership.h"
#include "vdrrSectionIndex.h"
#include "vdrrSplatter.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vdrr
{

namespace
{
/** A rendered lattice point: its integer lattice coordinates and μ. */
/** A droplet the sampling accepted: its lattice point and μ (what the splatter reads). */
using Droplet = Splatter::LatticeDroplet;

struct LatticeBox
{
  std::int64_t lo[3];
  std::int64_t hi[3];

  std::uint64_t Count() const
  {
    std::uint64_t n = 1;
    for (int a = 0; a < 3; ++a)
    {
      n *= static_cast<std::uint64_t>(hi[a] - lo[a] + 1);
    }
    return n;
  }
};

/** Documentation/Method.md §5: snap outward to the global lattice, lo = δ⌊lo/δ⌋, hi = δ⌈hi/δ⌉ (as indices). */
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
struct RowRange
{
  std::int64_t first, last;
};

/** The lattice indices i of the row (y, z) that can lie in the section: those inside both end
 * planes' half-spaces and within `offsetBound` of the chord axis, necessary conditions of
 * Section::Contains. The range is widened by one lattice step on each side against round-off, so
 * it never drops a point that Contains would accept; Contains still decides every point in it. */
RowRange
ClipRow(const Section & s, double offsetBound, double y, double z, double delta, std::int64_t lo, std::int64_t hi)
{
  double xMin = -std::numeric_limits<double>::infinity();
  double xMax = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d q(-s.p1.x(), y - s.p1.y(), z - s.p1.z()); // x − p1 at X = 0
  // (x − p1)·n1 ≥ 0 and (x − p2)·n2 < 0 are linear in X.
  const auto halfSpace = [&](double slope, double value) { // slope·X + value ≥ 0
    if (slope > 1e-12)
      xMin = std::max(xMin, -value / slope);
    else if (slope < -1e-12)
      xMax = std::min(xMax, -value / slope);
    else if (value < -1e-9)
      xMax = -std::numeric_limits<double>::infinity();
  };
  halfSpace(s.n1.x(), q.dot(s.n1));
  halfSpace(-s.n2.x(), -(q + s.p1 - s.p2).dot(s.n2));
  // |offset from the axis|² ≤ bound² is quadratic in X.
  const Eigen::Vector3d e = Eigen::Vector3d::UnitX() - s.axis.x() * s.axis;
  const Eigen::Vector3d f = q - q.dot(s.axis) * s.axis;
  const double a = e.squaredNorm();
  const double b = 2 * e.dot(f);
  const double c = f.squaredNorm() - offsetBound * offsetBound;
  if (a < 1e-12)
  {
    if (c > 1e-9)
      xMax = -std::numeric_limits<double>::infinity();
  }
  else
  {
    const double discriminant = b * b - 4 * a * c;
    if (discriminant < 0)
    {
      xMax = -std::numeric_limits<double>::infinity();
    }
    else
    {
      const double root = std::sqrt(discriminant);
      xMin = std::max(xMin, (-b - root) / (2 * a));
      xMax = std::min(xMax, (-b + root) / (2 * a));
    }
  }
  RowRange r { lo, hi };
  if (!(xMin <= xMax))
  {
    return { lo, lo - 1 };
  }
  if (std::isfinite(xMin))
    r.first = std::max(lo, static_cast<std::int64_t>(std::floor(xMin / delta)) - 1);
  if (std::isfinite(xMax))
    r.last = std::min(hi, static_cast<std::int64_t>(std::ceil(xMax / delta)) + 1);
  return r;
}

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

Projector::Pointer
PointSamplingProjector::Create(const ProjectorParameters & parameters)
{
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(parameters.Get("delta", projector->GetDelta()));
  projector->SetDropletRadius(parameters.Get("droplet_radius", projector->GetDropletRadius()));
  projector->SetExclusion(parameters.Get("exclusion", projector->GetExclusion()));
  return projector.GetPointer();
}

ProjectorCost
PointSamplingProjector::EstimateCost(const CompiledScene & scene, const ProjectionGeometry & geometry) const
{
  geometry.RefusePointSourceOnly("the point-sampling projector");
  ProjectorCost cost;
  cost.workItems = EstimateSamples(scene);
  return cost;
}

void
PointSamplingProjector::Project(const CompiledScene & scene,
                                const ProjectionGeometry & geometry,
                                const ProjectionTarget & target)
{
  RefuseLabels(target, "point-sampling projector");
  CheckMaterialStacks(target, scene);
  geometry.RefusePointSourceOnly("the point-sampling projector");
  if (!(m_Delta > 0) || !std::isfinite(m_Delta))
  {
    throw std::invalid_argument("delta must be a positive number");
  }
  const double rho = GetEffectiveDropletRadius();
  if (!(rho > 0) || !std::isfinite(rho))
  {
    throw std::invalid_argument("droplet radius must be a positive number");
  }
  m_Statistics = ProjectorStatistics {};
  const std::vector<Section> & sections = scene.Sections();
  m_Statistics.sections = sections.size();
  const SectionIndex index(sections);
  const SceneMembership membership(scene, index, m_Exclusion);
  // Documentation/Method.md §7: each droplet stands for a cell of volume δ³ while ∫ s(b) dA = (4/3)πρ³.
  const double weight = m_Delta * m_Delta * m_Delta / (4.0 / 3.0 * M_PI * rho * rho * rho);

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
  const auto parallel = [threader](std::size_t n, const std::function<void(std::size_t)> & body)
  {
    if (threader)
    {
      threader->ParallelizeArray(
        0, n, [&body](itk::SizeValueType i) { body(i); }, nullptr);
    }
    else
    {
      for (std::size_t i = 0; i < n; ++i)
        body(i);
    }
  };
  const Splatter splatter(geometry, rho, weight);
  const unsigned threads =
    threader ? std::max(1u, std::min(threader->GetNumberOfWorkUnits(), threader->GetMaximumNumberOfThreads())) : 1u;
  const std::size_t views = geometry.NumberOfViews();
  const unsigned rows = views ? geometry.View(0).Detector().size[1] : 0;
  // About two (view, band) tasks per thread, for balance; every task visits every droplet of the
  // batch (rejecting those outside its band early), so more bands would only add that visit. The
  // bands do not change the result: each pixel belongs to one task.
  const unsigned bandsPerView =
    std::max(1u, std::min(rows, static_cast<unsigned>((2 * threads + views - 1) / std::max<std::size_t>(views, 1))));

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

    parallel(
      batch,
      [&](std::size_t b)
      {
        const Section & s = sections[order[next + b]];
        const LatticeBox & box = boxes[s.order];
        // The section that claims a point gives it its μ, bolus included (Section::muScale).
        const float mu = static_cast<float>(scene.Cylinders()[s.cylinder].Mu() * s.muScale);
        std::vector<Droplet> & out = accepted[b];
        std::uint64_t n = 0;
        const double offsetBound = s.AxisOffsetBound();
        Eigen::Vector3d x;
        for (std::int64_t k = box.lo[2]; k <= box.hi[2]; ++k)
        {
          x.z() = static_cast<double>(k) * m_Delta;
          for (std::int64_t j = box.lo[1]; j <= box.hi[1]; ++j)
          {
            x.y() = static_cast<double>(j) * m_Delta;
            const RowRange range = ClipRow(s, offsetBound, x.y(), x.z(), m_Delta, box.lo[0], box.hi[0]);
            for (std::int64_t i = range.first; i <= range.last; ++i)
            {
              x.x() = static_cast<double>(i) * m_Delta;
              ++n;
              if (s.Contains(x) && membership.Accept(s, x))
              {
                out.push_back(
                  { static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), static_cast<std::int32_t>(k), mu });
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

    // Splat the batch into every view (Documentation/Method.md §7, several views in one pass).
    parallel(views * bandsPerView,
             [&](std::size_t task)
             {
               const std::size_t v = task / bandsPerView;
               const unsigned band = static_cast<unsigned>(task % bandsPerView);
               const unsigned rowBegin = static_cast<unsigned>(static_cast<std::uint64_t>(rows) * band / bandsPerView);
               const unsigned rowEnd =
                 static_cast<unsigned>(static_cast<std::uint64_t>(rows) * (band + 1) / bandsPerView);
               float * image = target.lineIntegrals + v * splatter.PixelsPerView();
               for (std::size_t b = 0; b < batch; ++b)
               {
                 const std::vector<Droplet> & droplets = accepted[b];
                 // The section's droplets are all its own (it claimed them), so all of its material.
                 const int material = target.materialLineIntegrals.empty()
                                        ? -1
                                        : scene.CylinderMaterial()[sections[order[next + b]].cylinder];
                 float * materialImage =
                   material >= 0 ? target.materialLineIntegrals[material] + v * splatter.PixelsPerView() : nullptr;
                 splatter.SplatLattice(v, droplets.data(), droplets.size(), m_Delta, image, rowBegin, rowEnd);
                 if (materialImage != nullptr)
                 {
                   splatter.SplatLattice(v, droplets.data(), droplets.size(), m_Delta, materialImage, rowBegin, rowEnd);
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
  m_Statistics.peakWorkingBytes += index.NumberOfEntries() * sizeof(int) +
                                   index.NumberOfCells() * sizeof(std::uint32_t) +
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
