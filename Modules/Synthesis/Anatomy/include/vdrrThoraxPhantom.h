#ifndef vdrrThoraxPhantom_h
#define vdrrThoraxPhantom_h

#include "vdrrEigen.h"
#include "vdrrEllipsoid.h"
#include "vdrrEllipticCylinder.h"
#include "vdrrGeneralizedCylinder.h"
#include "vdrrHeartModel.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"
#include "vdrrScene.h"

#include "itkImage.h"

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vdrr
{

/** The materials a ThoraxPhantom renders, one mass-thickness image each (g/cm² = ∫ρ dl).
 *
 * - SoftTissue, id "soft_tissue": water-equivalent soft tissue (muscle, fat, blood, heart,
 *   mediastinum, liver) at ThoraxOptions::softTissueDensity, and the lungs as the same tissue at
 *   the low density ThoraxOptions::lungDensity (air spaces carry no mass).
 * - Bone, id "bone": cortical bone (ICRU cortical bone composition) at
 *   ThoraxOptions::corticalBoneDensity. Trabecular bone (vertebral bodies, rib marrow) and the
 *   vertebrae's posterior elements are not a material of their own: each is taken as a volume
 *   mixture of cortical bone and soft tissue with the given effective density ρ_eff, i.e. a bone
 *   volume fraction f = (ρ_eff − ρ_soft)/(ρ_cortical − ρ_soft). Along a ray of length L inside it
 *   the bone image gets f·ρ_cortical·L and the soft-tissue image (1 − f)·ρ_soft·L. This keeps the
 *   total mass right and the mineral's attenuation in the bone material's μ/ρ; it ignores that red
 *   marrow is a little denser than water and that the mineral fraction is not quite cortical bone.
 *
 * The physics module maps these ids to its attenuation tables. */
enum class ThoraxMaterial
{
  SoftTissue = 0,
  Bone = 1
};

/** "soft_tissue" or "bone". */
const char * MaterialId(ThoraxMaterial material);

/** An isotropic Gaussian bump of density, δρ·exp(−|p − c|²/(2σ²)): a smooth low-frequency
 * variation of soft-tissue thickness. Its integral along a whole line at distance d from c is
 * δρ·σ·√(2π)·exp(−d²/(2σ²)); along the source–pixel segment the phantom integrates it exactly
 * with erf. Bumps are centred inside the body but their tails are not clipped to it. */
struct DensityBump
{
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double sigma = 40;  ///< mm
  double density = 0; ///< g/cm³ at the centre, positive or negative
};

/** \struct ThoraxOptions
 * \brief The anatomy of a ThoraxPhantom: sizes in mm, densities in g/cm³, positions in patient
 * coordinates (LPS: x toward the patient's left, y toward the back, z toward the head) with the
 * heart centred at the origin (Documentation/Conventions.md "C-arm angles": the isocentre is the origin).
 *
 * Default values are an average adult: a 340 × 240 mm chest whose centre lies 25 mm to the right
 * of and 35 mm behind the heart's, twelve thoracic vertebrae and twelve pairs of ribs. `scale`
 * scales everything except the heart about the heart centre (the coronary tree lives on the heart,
 * so the heart is given exactly). `seed` draws the small anatomical variation (sizes and positions
 * jittered by a few per cent or millimetres, times `variation`) and the soft-tissue texture. */
struct ThoraxOptions
{
  std::uint64_t seed = 1;
  double scale = 1.0;     ///< patient size, > 0
  double variation = 1.0; ///< multiplies every random jitter, >= 0 (0: the mean anatomy, still textured)

  // Densities, g/cm³.
  double softTissueDensity = 1.0;
  double lungDensity = 0.30;
  double corticalBoneDensity = 1.92;
  double trabecularBoneDensity = 1.2;   ///< vertebral bodies and rib marrow (a bone/soft mixture)
  double posteriorElementDensity = 1.5; ///< pedicles, transverse and spinous processes (mixture)

  // Body: elliptic cylinder along z.
  Eigen::Vector3d bodyCentre { -25, 35, 0 }; ///< its z is the middle of the cylinder
  Eigen::Vector2d bodySemiAxes { 170, 120 }; ///< along x (width) and y (depth)
  double bodyHalfLength = 300;

  // Heart: soft tissue that displaces lung; not scaled by `scale`. The same model the tree generator
  // grows the coronaries on (vdrr::HeartModel), so that the vessels lie on the heart's shadow.
  HeartModel heart;

  // Lungs: two axis-aligned ellipsoids at lungDensity, either side of the mediastinum; the heart
  // and the diaphragm domes are cut out of them.
  double lungLateralOffset = 95;  ///< centre's |x| from the body centre
  double lungPosteriorOffset = 8; ///< centre's y from the body centre
  double lungCentreZ = 20;
  Eigen::Vector3d lungSemiAxes { 55, 88, 150 };

  // Diaphragm: two dome-shaped ellipsoids (the abdomen and the liver below the right dome, the
  // spleen and stomach below the left one, all soft tissue); their tops bound the lungs below.
  double rightDomeTopZ = -35;
  double leftDomeTopZ = -55;
  double domeLateralOffset = 70; ///< dome centre's |x| from the body centre
  Eigen::Vector3d domeSemiAxes { 115, 125, 90 };

  // Spine: thoracic vertebral bodies as short elliptic cylinders along z (cortical shell around a
  // trabecular core), with optional pedicles, transverse and spinous processes.
  unsigned vertebrae = 12;
  double vertebralRadius = 18;      ///< lateral semi-axis at mid-spine (T1 smaller, T12 larger)
  double vertebralDepthRatio = 0.8; ///< antero-posterior / lateral
  double vertebralHeight = 22;      ///< at mid-spine
  double intervertebralGap = 5;     ///< disc height (soft tissue)
  double corticalShell = 1.0;       ///< thickness of the cortical shell of bodies and ribs
  double spineY = 100;              ///< y of the vertebral bodies' centres at mid-spine
  double spineTopZ = 170;           ///< top of T1
  double kyphosis = 12;             ///< how far the ends of the thoracic spine come forward, mm
  bool posteriorElements = true;

  // Ribs: one pair per vertebra level (up to `vertebrae`), tubes of elliptical section.
  unsigned ribPairs = 12;
  double ribRadius = 5.5; ///< semi-axis across the rib (cranio-caudal)
  double ribRatio = 0.5;  ///< thickness / height of the section
  double ribInset = 22;   ///< how far inside the body wall the ribs run
  double ribSlope = 30;   ///< drop toward the front: ribSlope·Δφ^1.25 mm, Δφ (rad) from the back

  // Lung markings: the pulmonary vessels, blood-filled tubes branching from each hilum toward the
  // periphery of the lung, drawn as soft tissue in place of lung (what makes a chest film's lung
  // fields streaky rather than even, at the scale of the coronaries themselves).
  unsigned lungVesselTrunks = 8;    ///< per lung, from the hilum (0: no markings)
  double lungVesselRadius = 4.5;    ///< radius of the trunks, mm
  double lungVesselMinRadius = 0.5; ///< branches stop below this radius, mm
  double bloodDensity = 1.06;       ///< of the vessels, g/cm³ (they replace lung at lungDensity)

  // Soft-tissue texture: random Gaussian density bumps inside the body.
  unsigned textureBumps = 32;
  double textureDensity = 0.06;            ///< largest |δρ|, g/cm³
  Eigen::Vector2d textureSigma { 15, 50 }; ///< range of σ, mm

  /** Section length of the bone cylinders (SceneGeometryOptions::sectionLength), mm. */
  double boneSectionLength = 2.0;

  /** Throws vdrr::InputError naming the field (`thorax.body_semi_axes[1]`) and the value unless
   * every number is finite and every size, density and count is in range. */
  void Validate() const;
};

class ThoraxRandom;

/** \class ThoraxPhantom
 * \brief Background anatomy of a chest for synthetic angiograms, rendered as one mass-thickness
 * image per material (ThoraxMaterial).
 *
 * Soft tissue is made of analytic quadrics (the body's capped elliptic cylinder, the lungs, the
 * heart and the diaphragm domes as ellipsoids) whose chords along each ray are found in closed
 * form, plus Gaussian density bumps integrated in closed form. The skeleton is a vdrr::Scene of
 * generalised cylinders (BoneScene()) rendered by a Projector (SetBoneProjector; by default the
 * factory's "exact" one), with μ = 0.1·ρ per mm so
 * that the line integral Σ μ·L is the bone mass thickness in g/cm²; the soft tissue the bone
 * displaces is taken out of the soft-tissue image. The lungs' vessels (LungVesselScene()) go
 * through the same projector and add their mass to the soft-tissue image.
 *
 * Rays run from the view's source to each pixel centre (k×k sub-pixel rays with supersampling k,
 * from the SubPixelGrid that the exact projector samples too). Images are columns × rows × views with the layout,
 * origin and spacing of VesselProjectionImageFilter's output. Work is split by (view, row) and every pixel is computed
 * on its own, so the images do not depend on the number of work units.
 */
class ThoraxPhantom
{
public:
  using ImageType = itk::Image<float, 3>;

  /** Validates the options (InputError) and builds the anatomy, drawing its variation from the seed. */
  explicit ThoraxPhantom(const ThoraxOptions & options);

  const ThoraxOptions & Options() const { return m_Options; }

  /** Material ids in image order: {"soft_tissue", "bone"}. */
  std::vector<std::string> Materials() const;

  /** Mass-thickness images (g/cm²), one per material in Materials() order. All views must share one
   * detector (as every ProjectionGeometry's views do); supersampling >= 1. Throws
   * std::invalid_argument otherwise. */
  std::vector<ImageType::Pointer> Project(const ProjectionGeometry & geometry, unsigned supersampling = 1) const;

  /** Soft-tissue mass thickness (g/cm²) of the analytic part (body, lungs, heart, diaphragm,
   * texture) along the segment from `from` to `to`, bone displacement not subtracted. */
  double SoftTissueMassThickness(const Eigen::Vector3d & from, const Eigen::Vector3d & to) const;

  /** Project() evaluates the texture (the bumps) on a grid of every k-th pixel of a view and
   * interpolates bilinearly in between, once per pixel rather than per ray, while the organs,
   * whose edges are sharp, are traced ray by ray: the bumps cost three transcendental functions
   * each and are smooth. k is this: the grid spacing on the detector at most a quarter of the
   * narrowest bump's σ (finer still at the bump, which the magnification shrinks), so that the
   * interpolation error is below 1% of a bump's amplitude; at most 16 pixels. */
  unsigned TextureGridStep(const DetectorSpec & detector) const;

  /** The lung markings: one object of cylinders, μ per mm = 0.1 × (bloodDensity − lungDensity), so
   * that its line integral is the soft-tissue mass they add to the lungs, g/cm². */
  const Scene & LungVesselScene() const { return m_LungVesselScene; }

  /** The skeleton: objects in priority order (trabecular cores, posterior elements, cortical
   * bone), μ per mm = 0.1 × bone volume fraction × corticalBoneDensity. */
  const Scene & BoneScene() const { return m_BoneScene; }
  const CompiledScene & CompiledBoneScene() const { return *m_CompiledBoneScene; }

  const EllipticCylinder & Body() const { return m_Body; }
  const Ellipsoid & Heart() const { return m_Heart; }
  /** Right lung, then left lung. */
  const std::array<Ellipsoid, 2> & Lungs() const { return m_Lungs; }
  /** Right dome, then left dome. */
  const std::array<Ellipsoid, 2> & DiaphragmDomes() const { return m_Domes; }
  const std::vector<DensityBump> & TextureBumps() const { return m_Bumps; }
  /** Centre of each vertebral body, T1 first. */
  const std::vector<Eigen::Vector3d> & VertebralCentres() const { return m_VertebralCentres; }

  /** The projector of the skeleton (BoneScene()). None (the default): ProjectorFactory's "exact"
   * with Project()'s supersampling. A projector set here keeps its own parameters. */
  void SetBoneProjector(Projector::Pointer projector) { m_BoneProjector = std::move(projector); }
  const Projector * GetBoneProjector() const { return m_BoneProjector.GetPointer(); }

  /** Work units for the analytic part and the bone projector; 0 (the default) leaves ITK's default. */
  void SetNumberOfWorkUnits(unsigned n) { m_NumberOfWorkUnits = n; }
  unsigned GetNumberOfWorkUnits() const { return m_NumberOfWorkUnits; }

private:
  void BuildSkeleton(ThoraxRandom & random);
  void BuildLungVessels(ThoraxRandom & random);
  /** The organs' part of SoftTissueMassThickness, g/cm³·mm, along the unit direction `d`. */
  double OrganMass(const Eigen::Vector3d & from, const Eigen::Vector3d & d, double length) const;
  /** The texture's part, g/cm³·mm. */
  double TextureMass(const Eigen::Vector3d & from, const Eigen::Vector3d & d, double length) const;

  ThoraxOptions m_Options;
  EllipticCylinder m_Body;
  Ellipsoid m_Heart;
  std::array<Ellipsoid, 2> m_Lungs;
  std::array<Ellipsoid, 2> m_Domes;
  std::vector<DensityBump> m_Bumps;
  std::vector<Eigen::Vector3d> m_VertebralCentres;
  Scene m_BoneScene;
  std::shared_ptr<const CompiledScene> m_CompiledBoneScene;
  Scene m_LungVesselScene;
  std::shared_ptr<const CompiledScene> m_CompiledLungVesselScene;
  unsigned m_NumberOfWorkUnits = 0;
  Projector::Pointer m_BoneProjector;
};

} // namespace vdrr

#endif
