#ifndef vdrrAngiogramRenderer_h
#define vdrrAngiogramRenderer_h

#include "vdrrAcquisitionField.h"
#include "vdrrDetectorImageFilter.h"
#include "vdrrExportMask.h"
#include "vdrrGeneralizedCylinder.h"
#include "vdrrPolychromaticModel.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"
#include "vdrrSpectrum.h"
#include "vdrrThoraxPhantom.h"

#include "itkImage.h"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace vdrr
{

/** Everything between a vessel tree and a displayed frame except the tree and the views. */
struct AngiogramParameters
{
  // Beam. energyKeV > 0 makes it monochromatic; otherwise a tungsten spectrum (Spectrum::Tungsten).
  double energyKeV = 0;
  double kVp = 80;
  double filtrationAlMm = 3.5;
  double filtrationCuMm = 0.2;
  double spectrumBinKeV = 2;
  DetectorResponse response = DetectorResponse::EnergyIntegrating;
  // Patient: the thorax phantom behind and around the heart, and/or a uniform water slab.
  bool anatomy = true;
  ThoraxOptions thorax;
  double waterSlabMm = 0;
  // Detector. Automatic exposure control, as a C-arm does it: photons per pixel without the
  // patient are chosen so that the median pixel of each view receives `detectorQuanta` quanta.
  // detector.photonsPerPixel is then ignored; 0 noise-free.
  double detectorQuanta = 200;
  // Clinical cardiac defaults (the DetectorParameters defaults are those of a bare panel): with a
  // grid a chest still gives a scatter fraction of 0.4-0.5, and the panel's and focal spot's blur
  // at the heart's magnification is about 0.35 mm. Fields: photonsPerPixel (ignored, see above),
  // scatterFraction, scatterSigmaMm, blurSigmaMm, electronicNoise, seed.
  DetectorParameters detector { 2000, 0.45, 40, 0.35, 0, 0 };
  bool noise = true;
  // The exposed field: collimator blades (or an image intensifier's round field) and vignetting.
  AcquisitionFieldParameters field;
  // Display (XADisplayImageFilter): log, window by percentiles, gamma, unsharp masking.
  double blackPercentile = 0.5;
  double whitePercentile = 99.5;
  double gamma = 1.2;
  double displayMinimum = 0.18; ///< grey level (fraction of full scale) shown for the black percentile
  double displayMaximum = 0.76; ///< and for the white one: clinical frames keep off both ends
  unsigned displayBits = 8;     ///< 8 or 16: the displayed frames' depth (XA exports use both)
  double edgeEnhancement = 4;   ///< the unsharp masking of cardiac systems' image processing
  double edgeEnhancementSigmaMm = 8;
  // The export's black mask on the displayed frame and on the label maps (ExportMask); none by
  // default.
  ExportMaskParameters exportMask;
  // Vessel rendering (ExactProjector).
  unsigned supersampling = 2;
  /** k × k rays per pixel for the thorax (soft tissue and, with the default projector, bone). One
   * is enough: a convex solid's chord shrinks to 0 at its silhouette, so the anatomy's mass
   * thickness is continuous across every edge and a pixel-centre ray differs from the pixel's mean
   * by a second-order term (measured in the README, "Cost"), where a vessel's thin edge needs k > 1. */
  unsigned anatomySupersampling = 1;
  double sectionLength = 0.5;
  unsigned workUnits = 0; ///< 0: ITK's default

  /** Throws vdrr::InputError naming the settings key and the value (`detector.quanta`) unless every
   * field is in its row of the settings table (AngiogramSettingsKeys(), the limits settings.json and
   * the command line meet) and the rules between them hold (CheckAngiogramSettingsTogether); then
   * checks the detector's and, with anatomy, the thorax's own parameters. */
  void Validate() const;
};

/** How a frame is exposed and windowed. A C-arm holds both during a run, so that the image does
 * not pump as the contrast comes and goes: a sequence takes them from one frame and fixes them. */
struct AngiogramDisplaySettings
{
  double photonsPerPixel = -1;                 ///< < 0: the exposure control's (PhotonsPerPixel)
  std::optional<std::array<double, 2>> window; ///< black and white levels in quanta; none: percentiles
};

/** \class AngiogramRenderer
 * \brief The imaging chain of a synthetic X-ray angiogram, from a vessel scene to displayed frames.
 *
 * 1. The vessels are a scene whose μ is iodine mass per mm (ContrastBolus: FillWithContrast or
 *    ApplyBolus), so the exact projector's line integral is the iodine mass thickness in g/cm².
 *    Objects that name a material (the guiding catheter's braid and contrast-filled lumen, any
 *    device a scene holds) have μ = 0.1·density: their stacks are mass thicknesses of that
 *    material, each one more input to the physics, looked up by name in the MaterialLibrary.
 *    The lumen's blood itself is counted as the soft tissue it lies in (blood and soft tissue
 *    attenuate within 2% of each other), so only the iodine is added.
 * 2. The thorax phantom gives soft-tissue and bone mass thickness per view; they do not change
 *    between frames and are projected once, when the renderer is made.
 * 3. The physics combine the three over the spectrum: T = Σ_E w(E) exp(−Σ_m (μ/ρ)_m(E) t_m)
 *    (PolychromaticTransmissionImageFilter, one input per material: iodine, ICRU soft tissue,
 *    ICRU cortical bone).
 * 4. Per view, the collimator's blades (or a round field) cut the beam (ApplyCollimation), the
 *    detector turns T into quanta (scatter, Poisson noise, blur; DetectorImageFilter), the
 *    vignetting lowers the gain toward the field's edge (ApplyVignetting), and the display turns
 *    that into an 8- or 16-bit frame (log, window, gamma, edge enhancement; XADisplayImageFilter).
 * Labels come from the same exact-projector pass as the iodine: first-hit depth and cylinder.
 */
class AngiogramRenderer
{
public:
  using StackType = itk::Image<float, 3>;
  using LabelStackType = itk::Image<std::int32_t, 3>;
  using DisplayImageType = itk::Image<unsigned char, 2>;
  using Display16ImageType = itk::Image<unsigned short, 2>;

  /** What one render of the vessels gives, every image columns × rows × views. */
  struct Frame
  {
    StackType::Pointer iodine;       ///< g/cm², the vessels' (objects without a material)
    StackType::Pointer transmission; ///< I/I0 through patient and vessels, before the detector
    StackType::Pointer depth;        ///< mm from the source to the first vessel or device point; 0 off both
    /** Cylinder index of that point, −1 off both: a vessel's, or a device's after them (number of
     * vessel cylinders + its index among the devices'). */
    LabelStackType::Pointer labels;
    LabelStackType::Pointer vesselLabels; ///< the vessels' first-hit cylinder alone, devices left out
  };

  /** `projector` renders the vessels and the thorax's bones; none: ProjectorFactory's "exact" with
   * parameters.supersampling for the vessels and another at parameters.anatomySupersampling for
   * the bones. Render() runs it, so one renderer renders one frame at a time. */
  AngiogramRenderer(const AngiogramParameters & parameters,
                    const ProjectionGeometry & geometry,
                    Projector::Pointer projector = nullptr);

  const AngiogramParameters & Parameters() const { return m_Parameters; }
  const ProjectionGeometry & Geometry() const { return m_Geometry; }
  /** The beam: monochromatic at energyKeV, or the tungsten spectrum of kVp and filtration. */
  const Spectrum & BeamSpectrum() const { return m_Spectrum; }
  /** Soft tissue and bone mass thickness (g/cm²); empty stacks of zeros without anatomy. */
  const std::vector<StackType::Pointer> & Anatomy() const { return m_Anatomy; }

  /** Render the vessels (μ in iodine g/cm² per mm) through every view; labels when asked.
   * `devices` (a catheter, a guidewire: every object of a material) are projected on their own and
   * laid over the vessels: their stacks are added to the physics, not taken out of the vessels by
   * priority (the blood a 0.36 mm wire displaces is left counted), and their first hits win the
   * label where they are nearer. `unlabelled` (contrast outside the vessels that no annotator
   * marks: the aortic root's reflux) is projected on its own too and added to the physics, and
   * takes no label: the labels, the depth and the vessel iodine stay what they were without it. */
  Frame Render(const CompiledScene & vessels,
               bool labels,
               const CompiledScene * devices = nullptr,
               const CompiledScene * unlabelled = nullptr) const;

  /** Photons per pixel without the patient that the exposure control gives view `view`. */
  double PhotonsPerPixel(const Frame & frame, unsigned view) const;

  /** Per view, Σ over its pixels of a stack (g/cm² of iodine for Frame::iodine). */
  static std::vector<double> SumPerView(const StackType * stack);
  /** SumPerView of the iodine Render() would give for `vessels`, without the physics, the labels
   * or the devices: what a run needs of every frame to find the one it holds its window from. */
  std::vector<double> IodineSums(const CompiledScene & vessels) const;

  using DisplaySettings = AngiogramDisplaySettings;

  /** The frame as displayed: `image` (8-bit) or, with displayBits 16, `image16`. */
  struct DisplayedView
  {
    DisplayImageType::Pointer image;
    Display16ImageType::Pointer image16;
    double photonsPerPixel = 0;
    std::array<double, 2> window { { 0, 0 } }; ///< the levels applied
  };

  /** What every displayed image of one view shares, whatever its noise: the transmission of the
   * view through the collimation with the scatter added (ExpectedDetectorSignal), the exposure,
   * and the vignetting gain (VignettingGain) that each detected frame is multiplied by. */
  struct ExposedView
  {
    itk::Image<float, 2>::Pointer signal;
    double photonsPerPixel = 0;
    std::vector<double> vignettingGain;
  };

  /** One view up to the noise; settings.photonsPerPixel < 0: the exposure control's. */
  ExposedView Expose(const Frame & frame, unsigned view, const DisplaySettings & settings = {}) const;

  /** An exposed view through the rest of the detector and the display; `seed` draws its noise. */
  DisplayedView Display(const ExposedView & exposed, std::uint32_t seed, const DisplaySettings & settings = {}) const;

  /** One view through the detector and the display: Display(Expose(frame, view, settings), seed,
   * settings). A caller that draws many images of a view exposes it once. */
  DisplayedView Display(const Frame & frame,
                        unsigned view,
                        std::uint32_t seed,
                        const DisplaySettings & settings = {}) const;

private:
  AngiogramParameters m_Parameters;
  ProjectionGeometry m_Geometry;
  Spectrum m_Spectrum;
  std::vector<StackType::Pointer> m_Anatomy;
  Projector::Pointer m_Projector;
};

/** One view of a stack as a 2-D image with the stack's in-plane origin and spacing. */
template<typename TPixel>
typename itk::Image<TPixel, 2>::Pointer ExtractView(const itk::Image<TPixel, 3> * stack, unsigned view);

} // namespace vdrr

#endif
