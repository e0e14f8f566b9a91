#include "vdrrSceneVoxelizer.h"

#include "vdrrSceneMembership.h"
#include "vdrrSectionIndex.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdrr
{

namespace
{
/** Voxel index ranges (inclusive, clipped to the grid) that a section's box overlaps. */
struct Footprint
{
  std::int64_t lo[3];
  std::int64_t hi[3];
};

Eigen::AlignedBox3d
RenderedBounds(const CompiledScene & scene)
{
  Eigen::AlignedBox3d box;
  box.setEmpty();
  for (const Section & s : scene.Sections())
  {
    if (s.rendered)
    {
      box.extend(s.Bounds());
    }
  }
  return box;
}

void
CheckVoxelSize(double voxelSize)
{
  if (!(voxelSize > 0) || !std::isfinite(voxelSize))
  {
    throw std::invalid_argument("voxel size must be a positive number of mm, got " + std::to_string(voxelSize));
  }
}
} // namespace

Eigen::AlignedBox3d
VoxelGrid::Box() const
{
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * spacing);
  return { Centre(0, 0, 0) - half, Centre(size[0] - 1, size[1] - 1, size[2] - 1) + half };
}

VoxelGrid
MakeVoxelGrid(const CompiledScene & scene, double voxelSize)
{
  CheckVoxelSize(voxelSize);
  VoxelGrid grid;
  grid.spacing = voxelSize;
  const Eigen::AlignedBox3d box = RenderedBounds(scene);
  if (box.isEmpty())
  {
    grid.first = { -1, -1, -1 };
    grid.size = { 3, 3, 3 };
    return grid;
  }
  for (int a = 0; a < 3; ++a)
  {
    // Voxel lo spans up to h·(⌊min/h⌋ − ½) < min, voxel hi starts at h·(⌈max/h⌉ + ½) > max: one
    // empty voxel beyond the bounds on each side.
    const double lo = std::floor(box.min()[a] / voxelSize) - 1;
    const double hi = std::ceil(box.max()[a] / voxelSize) + 1;
    if (!(lo > -2.0e9 && hi < 2.0e9))
    {
      throw std::invalid_argument("the scene extends beyond the voxel indices that a voxel size of " +
                                  std::to_string(voxelSize) + " mm allows");
    }
    grid.first[a] = static_cast<std::int64_t>(lo);
    grid.size[a] = static_cast<std::uint64_t>(hi - lo) + 1;
  }
  return grid;
}

VoxelImageType::Pointer
VoxelizeScene(const CompiledScene & scene,
              double voxelSize,
              unsigned supersampling,
              itk::MultiThreaderBase * threader,
              VoxelizationStatistics * statistics,
              const std::function<void(double)> & progress)
{
  if (supersampling < 1 || supersampling > 16)
  {
    throw std::invalid_argument("supersampling must be between 1 and 16, got " + std::to_string(supersampling));
  }
  const VoxelGrid grid = MakeVoxelGrid(scene, voxelSize);
  const double h = grid.spacing;
  const std::uint64_t nx = grid.size[0], ny = grid.size[1], nz = grid.size[2];

  VoxelImageType::Pointer image = VoxelImageType::New();
  VoxelImageType::RegionType region;
  VoxelImageType::SizeType size;
  VoxelImageType::PointType origin;
  VoxelImageType::SpacingType spacing;
  for (unsigned a = 0; a < 3; ++a)
  {
    size[a] = grid.size[a];
    origin[a] = h * static_cast<double>(grid.first[a]);
    spacing[a] = h;
  }
  region.SetSize(size);
  image->SetRegions(region);
  image->SetOrigin(origin);
  image->SetSpacing(spacing);
  // ITK's ray caster ignores the direction: the volume must be axis-aligned.
  VoxelImageType::DirectionType direction;
  direction.SetIdentity();
  image->SetDirection(direction);
  image->Allocate(false); // every voxel is written below, slice by slice, in parallel
  float * buffer = image->GetBufferPointer();

  // Voxels overlapping a rendered section's box are the only ones that can hold μ.
  std::vector<Footprint> footprints;
  for (const Section & s : scene.Sections())
  {
    if (!s.rendered)
    {
      continue;
    }
    const Eigen::AlignedBox3d b = s.Bounds();
    Footprint f;
    bool inside = true;
    for (int a = 0; a < 3; ++a)
    {
      // Voxel i covers [h·(first + i) − h/2, h·(first + i) + h/2].
      f.lo[a] = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor(b.min()[a] / h - 0.5)) - grid.first[a]);
      f.hi[a] = std::min<std::int64_t>(static_cast<std::int64_t>(grid.size[a]) - 1,
                                       static_cast<std::int64_t>(std::ceil(b.max()[a] / h + 0.5)) - grid.first[a]);
      inside = inside && f.lo[a] <= f.hi[a];
    }
    if (inside)
    {
      footprints.push_back(f);
    }
  }
  std::sort(
    footprints.begin(), footprints.end(), [](const Footprint & a, const Footprint & b) { return a.lo[2] < b.lo[2]; });

  const SectionIndex index(scene.Sections());
  const SceneMembership membership(scene, index, true);
  // Sub-sample offsets from the voxel centre: the centres of s equal sub-cells along each axis.
  std::vector<double> offsets(supersampling);
  for (unsigned a = 0; a < supersampling; ++a)
  {
    offsets[a] = h * ((a + 0.5) / supersampling - 0.5);
  }
  const double inverseCount = 1.0 / (static_cast<double>(supersampling) * supersampling * supersampling);

  std::vector<std::uint64_t> candidates(nz, 0), occupied(nz, 0);
  const auto voxelizeSlice = [&](std::uint64_t k)
  {
    std::vector<std::uint8_t> mask(nx * ny, 0);
    const auto beyond = std::upper_bound(footprints.begin(),
                                         footprints.end(),
                                         static_cast<std::int64_t>(k),
                                         [](std::int64_t z, const Footprint & f) { return z < f.lo[2]; });
    for (auto f = footprints.begin(); f != beyond; ++f)
    {
      if (f->hi[2] < static_cast<std::int64_t>(k))
      {
        continue;
      }
      for (std::int64_t j = f->lo[1]; j <= f->hi[1]; ++j)
      {
        std::fill(mask.begin() + j * nx + f->lo[0], mask.begin() + j * nx + f->hi[0] + 1, std::uint8_t(1));
      }
    }
    float * slice = buffer + k * nx * ny;
    std::uint64_t sampled = 0, filled = 0;
    for (std::uint64_t j = 0; j < ny; ++j)
    {
      for (std::uint64_t i = 0; i < nx; ++i)
      {
        const std::uint64_t n = j * nx + i;
        if (!mask[n])
        {
          slice[n] = 0;
          continue;
        }
        ++sampled;
        const Eigen::Vector3d centre = grid.Centre(i, j, k);
        double sum = 0;
        for (double dz : offsets)
          for (double dy : offsets)
            for (double dx : offsets)
              sum += membership.MuAt(centre + Eigen::Vector3d(dx, dy, dz));
        slice[n] = static_cast<float>(sum * inverseCount);
        filled += slice[n] > 0 ? 1 : 0;
      }
    }
    candidates[k] = sampled;
    occupied[k] = filled;
  };

  // Chunks of neighbouring slices, so that progress can be reported between them; inside a chunk
  // the slices are shared among the work units.
  const std::uint64_t workUnits = threader ? std::max(1u, threader->GetNumberOfWorkUnits()) : 1u;
  const std::uint64_t chunks = std::clamp<std::uint64_t>(nz / (4 * workUnits), 1, 64);
  for (std::uint64_t c = 0; c < chunks; ++c)
  {
    const std::uint64_t begin = nz * c / chunks, end = nz * (c + 1) / chunks;
    if (threader)
    {
      threader->ParallelizeArray(
        begin, end, [&](itk::SizeValueType k) { voxelizeSlice(k); }, nullptr);
    }
    else
    {
      for (std::uint64_t k = begin; k < end; ++k)
        voxelizeSlice(k);
    }
    if (progress)
    {
      progress(static_cast<double>(end) / static_cast<double>(nz));
    }
  }

  if (statistics)
  {
    *statistics = VoxelizationStatistics {};
    statistics->voxels = grid.NumberOfVoxels();
    for (std::uint64_t k = 0; k < nz; ++k)
    {
      statistics->candidateVoxels += candidates[k];
      statistics->occupiedVoxels += occupied[k];
    }
    statistics->membershipTests =
      statistics->candidateVoxels * supersampling * supersampling * static_cast<std::uint64_t>(supersampling);
    statistics->workingBytes = index.NumberOfEntries() * sizeof(int) + index.NumberOfCells() * sizeof(std::uint32_t) +
                               footprints.size() * sizeof(Footprint) + workUnits * nx * ny;
  }
  return image;
}

} // namespace vdrr
