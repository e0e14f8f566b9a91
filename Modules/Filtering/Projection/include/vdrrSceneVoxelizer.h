#ifndef vdrrSceneVoxelizer_h
#define vdrrSceneVoxelizer_h

#include "vdrrGeneralizedCylinder.h"

#include "itkImage.h"
#include "itkMultiThreaderBase.h"

#include <array>
#include <cstdint>
#include <functional>

namespace vdrr
{

using VoxelImageType = itk::Image<float, 3>;

/** The axis-aligned grid a scene is voxelised on: cubic voxels of edge h whose centres lie on the
 * global lattice h·(i, j, k), the same lattice the point sampler uses for δ = h, covering the
 * bounds of the rendered sections plus one empty voxel on every side (ITK's ray caster
 * interpolates between neighbouring voxels, and the outer layer gives it zeros to reach). */
struct VoxelGrid
{
  double spacing = 1;                   ///< h, mm
  std::array<std::int64_t, 3> first {}; ///< lattice index of voxel 0; its centre is h·first
  std::array<std::uint64_t, 3> size {}; ///< voxels along x, y, z

  std::uint64_t NumberOfVoxels() const { return size[0] * size[1] * size[2]; }
  /** Centre of voxel (i, j, k) of the grid. */
  Eigen::Vector3d Centre(std::uint64_t i, std::uint64_t j, std::uint64_t k) const
  {
    return spacing * Eigen::Vector3d(static_cast<double>(first[0] + static_cast<std::int64_t>(i)),
                                     static_cast<double>(first[1] + static_cast<std::int64_t>(j)),
                                     static_cast<double>(first[2] + static_cast<std::int64_t>(k)));
  }
  /** The region the voxels fill (outer faces, not centres). */
  Eigen::AlignedBox3d Box() const;
};

/** The grid VoxelizeScene() uses for this scene and voxel size, computed without voxelising (to
 * price a request before allocating it). A scene with nothing rendered gets a 3×3×3 grid of zeros
 * about the origin. Throws std::invalid_argument unless voxelSize is positive and finite and the
 * grid's indices fit in 32 bits. */
VoxelGrid MakeVoxelGrid(const CompiledScene & scene, double voxelSize);

/** What VoxelizeScene() did. */
struct VoxelizationStatistics
{
  std::uint64_t voxels = 0;          ///< voxels in the grid
  std::uint64_t candidateVoxels = 0; ///< voxels overlapping some section box, the only ones sampled
  std::uint64_t occupiedVoxels = 0;  ///< voxels with μ > 0
  std::uint64_t membershipTests = 0; ///< MuAt() queries: candidateVoxels × supersampling³
  std::uint64_t workingBytes = 0;    ///< besides the image: section index, footprints, slice masks
};

/** Voxelise a compiled scene into an image of μ (mm⁻¹) per voxel, on MakeVoxelGrid()'s grid
 * (origin = the centre of voxel 0, spacing h, identity direction).
 *
 * Partial volume: each voxel holds the mean of SceneMembership::MuAt() over s×s×s sub-samples at the
 * centres of its s³ sub-cells, so a voxel cut by a vessel wall holds μ times (approximately) the
 * fraction of it that lies inside, and overlapping cylinders count once (Documentation/Method.md §6). Only voxels
 * overlapping a rendered section's box are sampled; all others are empty by construction.
 *
 * The work is split over z slices with threader->ParallelizeArray (serial when threader is null);
 * every voxel is computed independently, so the image does not depend on the number of threads.
 * `progress`, if given, is called from the calling thread with the fraction done.
 * Throws std::invalid_argument for a non-positive voxel size or supersampling outside [1, 16]. */
VoxelImageType::Pointer VoxelizeScene(const CompiledScene & scene,
                                      double voxelSize,
                                      unsigned supersampling,
                                      itk::MultiThreaderBase * threader,
                                      VoxelizationStatistics * statistics = nullptr,
                                      const std::function<void(double)> & progress = {});

} // namespace vdrr

#endif
