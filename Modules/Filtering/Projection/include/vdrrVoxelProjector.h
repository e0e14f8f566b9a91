#ifndef vdrrVoxelProjector_h
#define vdrrVoxelProjector_h

#include "vdrrProjector.h"
#include "vdrrProjectorParameters.h"
#include "vdrrSceneVoxelizer.h"

#include "itkMacro.h"

namespace vdrr
{

/** \class VoxelProjector
 * \brief The voxel baseline, built the way ITK users build DRRs: voxelise the scene, then cast
 * rays through the volume with itk::RayCastInterpolateImageFunction driven by
 * itk::ResampleImageFilter (as in ITK's example DigitallyReconstructedRadiograph1).
 *
 * Project() first voxelises the scene (VoxelizeScene(): μ per voxel, partial volume by s³
 * sub-samples, exactly-once by SceneMembership), then for each view resamples the volume onto the
 * detector: the output image is the detector plane as a 3-D image of [columns, rows, 1] pixels
 * whose origin is the view's detector origin, whose direction columns are (u, v, u × v) and whose
 * spacing is (su, sv, 1), so that its pixel (i, j) is the view's PixelCentre(i, j); the caster's
 * focal point is the view's source, and both transforms are the identity, so the volume stays
 * where the scene is.
 *
 * The caster takes one sample per voxel plane along the axis the ray is closest to, bilinearly
 * interpolated in that plane, and returns the sum of the samples above the threshold (0 here)
 * times the distance between samples: Σ μ(sample)·Δs, already the line integral p = Σ μ·L in μ's
 * units times mm, so no calibration factor is applied (the tests check it against closed forms).
 * It integrates along the whole line through the volume, not just between source and pixel, so
 * Project() refuses views whose source or detector plane cuts the volume's box.
 *
 * It makes neither labels nor per-material stacks (CanComputeMaterialStacks() is false): its volume
 * keeps one μ per voxel, mixed by partial volume, not which material gave it, and one volume per
 * material would multiply its memory by the number of materials.
 *
 * Each detector pixel is computed independently, by the filter's threads, and the voxelisation
 * likewise: the result does not depend on the number of threads. Memory is the volume itself,
 * 4 bytes per voxel, which grows like (extent/h)³: that is the point of the comparison.
 */
class VoxelProjector : public Projector
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(VoxelProjector);
  using Self = VoxelProjector;
  using Superclass = Projector;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self) itkTypeMacro(VoxelProjector, Projector);

  /** ProjectorFactory's creator ("voxel"): reads "voxel_size" (double) and "voxel_supersampling"
   * (unsigned), each defaulting to this class's default. */
  static Projector::Pointer Create(const ProjectorParameters & parameters);

  /** Voxel edge h in mm. */
  itkSetMacro(VoxelSize, double);
  itkGetConstMacro(VoxelSize, double);

  /** Sub-samples per voxel along each axis, s (s³ per voxel) for partial volume; 1 samples only
   * the voxel centre. */
  itkSetMacro(Supersampling, unsigned);
  itkGetConstMacro(Supersampling, unsigned);

  /** Bytes the volume of this scene would take at this voxel size, without building it (for
   * refusing absurd requests up front). */
  std::uint64_t EstimateVolumeBytes(const CompiledScene & scene) const;

  /** Work items: the voxels of the volume; working bytes: EstimateVolumeBytes(scene). */
  ProjectorCost EstimateCost(const CompiledScene & scene, const ProjectionGeometry & geometry) const override;

  void Project(const CompiledScene & scene,
               const ProjectionGeometry & geometry,
               const ProjectionTarget & target) override;

  /** Of the last Project(): wall-clock seconds spent voxelising and casting rays. */
  double GetVoxelizationSeconds() const { return m_VoxelizationSeconds; }
  double GetProjectionSeconds() const { return m_ProjectionSeconds; }
  /** Of the last Project(): the voxelisation's own counts. */
  const VoxelizationStatistics & GetVoxelizationStatistics() const { return m_VoxelizationStatistics; }
  /** Of the last Project(): ray samples, estimated as the number of voxel planes each ray's chord
   * through the volume crosses along its dominant axis, which is how many samples the caster takes
   * (to within one or two at the ends; the caster itself does not report it). */
  std::uint64_t GetRaySamples() const { return m_RaySamples; }
  /** Of the last Project(): bytes of the volume. */
  std::uint64_t GetVolumeBytes() const { return m_VolumeBytes; }

protected:
  VoxelProjector() = default;
  ~VoxelProjector() override = default;
  void PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_VoxelSize = 0.2;
  unsigned m_Supersampling = 3;
  double m_VoxelizationSeconds = 0;
  double m_ProjectionSeconds = 0;
  VoxelizationStatistics m_VoxelizationStatistics;
  std::uint64_t m_RaySamples = 0;
  std::uint64_t m_VolumeBytes = 0;
};

} // namespace vdrr

#endif
