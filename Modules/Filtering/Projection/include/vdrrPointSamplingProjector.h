#ifndef vdrrPointSamplingProjector_h
#define vdrrPointSamplingProjector_h

#include "vdrrProjector.h"
#include "vdrrProjectorParameters.h"

#include "itkMacro.h"

namespace vdrr
{

/** \class PointSamplingProjector
 * \brief The seed method (Documentation/Method.md §5–7): implicit volume rendering by point sampling.
 *
 * Every rendered section scans the points δ·(i, j, k) of the one global lattice inside its snapped
 * box. A point is rendered when it is inside the section and the object's CSG expression, and not
 * inside anything rendered before it (the exclusion rule of §6, tested against a SectionIndex
 * rather than linear lists). Each rendered point is a droplet of radius ρ whose chord
 * s(b) = 2√(ρ² − b²), weighted by δ³ / ((4/3)πρ³), is added to every pixel whose ray passes within
 * ρ of it, in every view in the same pass (§7).
 *
 * Work is done in batches of sections: the membership tests run in parallel over the sections of a
 * batch, each section keeping its accepted points in scan order; the splats then run in parallel
 * over (view, band of detector rows), each task visiting the batch's points in section order. So
 * every pixel sums the same contributions in the same order whatever the number of threads, and the
 * result is bit-identical across thread counts. Memory is O(sections) plus one batch of points plus
 * the images; nothing grows like (extent/δ)³.
 */
class PointSamplingProjector : public Projector
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PointSamplingProjector);
  using Self = PointSamplingProjector;
  using Superclass = Projector;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  itkNewMacro(Self) itkTypeMacro(PointSamplingProjector, Projector);

  /** ProjectorFactory's creator ("point"): reads "delta", "droplet_radius" (double) and "exclusion"
   * (bool), each defaulting to this class's default. */
  static Projector::Pointer Create(const ProjectorParameters & parameters);

  /** Lattice step δ in mm. */
  itkSetMacro(Delta, double);
  itkGetConstMacro(Delta, double);

  /** Droplet radius ρ in mm; 0 (the default) means √3·δ, the long diagonal of a lattice cell. */
  itkSetMacro(DropletRadius, double);
  itkGetConstMacro(DropletRadius, double);
  double GetEffectiveDropletRadius() const;

  /** The exclusion rule of Documentation/Method.md §6. Switching it off is a debugging option: every section then
   * renders all its interior points, so overlaps are counted once per section that contains them. */
  itkSetMacro(Exclusion, bool);
  itkGetConstMacro(Exclusion, bool);
  itkBooleanMacro(Exclusion);

  /** Upper bound on the lattice points scanned per batch (memory of one batch ≤ 16 bytes each). */
  itkSetMacro(MaximumPointsPerBatch, std::uint64_t);
  itkGetConstMacro(MaximumPointsPerBatch, std::uint64_t);

  /** Number of lattice points the section boxes of the scene hold: the membership tests this δ
   * would cost, computed without doing them (for refusing absurd requests up front). */
  std::uint64_t EstimateSamples(const CompiledScene & scene) const;

  /** Work items: EstimateSamples(scene); the working memory is one batch of points (bounded by
   * MaximumPointsPerBatch) and is not counted. */
  ProjectorCost EstimateCost(const CompiledScene & scene, const ProjectionGeometry & geometry) const override;

  /** Fills the per-material stacks: every droplet of a section is claimed by that section, whose
   * cylinder's material's stack receives the same splat too (the no-material render does not
   * change). */
  bool CanComputeMaterialStacks() const override { return true; }

  void Project(const CompiledScene & scene,
               const ProjectionGeometry & geometry,
               const ProjectionTarget & target) override;

protected:
  PointSamplingProjector() = default;
  ~PointSamplingProjector() override = default;
  void PrintSelf(std::ostream & os, itk::Indent indent) const override;

private:
  double m_Delta = 0.05;
  double m_DropletRadius = 0;
  bool m_Exclusion = true;
  std::uint64_t m_MaximumPointsPerBatch = 1'000'000;
};

} // namespace vdrr

#endif
