#ifndef vdrrAngiogramSequenceRenderer_h
#define vdrrAngiogramSequenceRenderer_h

#include "vdrrAngiogramOptions.h"
#include "vdrrAngiogramRenderer.h"
#include "vdrrCentrelineProjection.h"

#include "itkImage.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace vdrr
{

/** One view's labels, as a training set wants them: each image the detector's size, each pixel
 * about the first vessel point its ray meets. */
struct AngiogramViewLabels
{
  itk::Image<unsigned char, 2>::Pointer mask; ///< 255 where a ray meets a vessel (devices or not), 0 elsewhere
  /** Cylinder index + 1 of the first point (at most 65535), 0 off vessels and devices; devices'
   * cylinders are numbered after the vessels', in the order guidewire, its tip, catheter lumen,
   * catheter wall (those present). */
  itk::Image<unsigned short, 2>::Pointer labels;
  /** The same pixels by named coronary segment: vdrr::CoronarySegmentId of that cylinder's segment
   * (1–255), 0 off vessels, on devices and on cylinders that name no segment. */
  itk::Image<unsigned char, 2>::Pointer segments;
  itk::Image<float, 2>::Pointer depth;          ///< mm from the source to that point; 0 off vessels
  std::vector<ProjectedCentreline> centrelines; ///< the scene's centrelines as the view sees them
  std::vector<ProjectedLesion> lesions;         ///< the scene's lesions as the view sees them
};

/** What one frame renders: the vessels (with any object of a material the scene itself holds,
 * after them in priority) and the devices laid over them (AngiogramRenderer::Render). */
struct AngiogramFrameScene
{
  CompiledScene vessels;
  std::optional<CompiledScene> devices; ///< the catheter and the guidewire; none without devices
  std::optional<CompiledScene> reflux;  ///< the aortic root's contrast (AorticReflux); none without it
};

/** One frame of an angiogram: the still frame, or frame f of a run. */
struct AngiogramSequenceFrame
{
  double time = 0;        ///< s since the run's clock started (SequenceParameters::startTime + f / rate)
  double contraction = 0; ///< cardiac contraction in [0, 1] at that time (0 without motion)
  /** The iodine (g/cm²) and transmission stacks, columns × rows × views. The first-hit depth and
   * cylinder stacks are released once split into `labels`. */
  AngiogramRenderer::Frame rendered;
  std::vector<double> iodineSum;                        ///< per view, Σ iodine mass thickness over pixels, g/cm²
  std::vector<AngiogramRenderer::DisplayedView> images; ///< per view, as displayed
  std::vector<AngiogramViewLabels> labels;              ///< per view; empty when labels are off
};

/** What a run gives: its frames and, per view, the exposure and window held through it. */
struct AngiogramSequence
{
  bool still = true; ///< one still frame (SequenceParameters::frames == 0), not a run
  std::vector<AngiogramSequenceFrame> frames;
  /** Per view: photons per pixel (from the first frame) and display window (from the frame with
   * the most iodine in that view) applied to every frame; for a still frame, those it was shown with. */
  std::vector<AngiogramDisplaySettings> held;
};

/** \class AngiogramSequenceRenderer
 * \brief The angiogram chain as one in-memory pipeline: a vessel scene in, displayed frames, labels
 * and the held exposure and window out; no files (AngiogramOutputs writes them).
 *
 * Why a class of its own: the command line (RunAngiogram), the dataset runner and a scripting
 * binding all need the same chain with the same seeds and the same held settings, and none of them
 * should re-implement the timing of a run. It holds an AngiogramRenderer (the thorax is projected
 * once, when it is made) and adds what happens between frames:
 * - a still frame: the tree full of contrast at settings.concentration (FillWithContrast);
 * - a run: frame f at t = startTime + f / frameRate, the bolus along the tree at t (ApplyBolus),
 *   the heart contracted (DeformScene) when motion is on. The exposure of every frame of a view is
 *   that of the first frame and its window that of the frame holding most iodine, as a C-arm holds
 *   them: arriving contrast darkens the vessels instead of re-windowing the image.
 * The noise of frame f, view v is drawn from settings.seed + 1000·f + v, so a run reproduces
 * bit for bit from its settings.
 */
class AngiogramSequenceRenderer
{
public:
  /** Progress of Render, a fraction in [0, 1]. */
  using Progress = std::function<void(double)>;

  /** Checks the settings (vdrr::InputError naming the field) and the views (one shared detector),
   * and projects the anatomy. `projector` renders the vessels and the bones and must compute labels
   * when the settings ask for them (default: the factory's "exact" at the settings' supersampling;
   * see AngiogramRenderer). */
  AngiogramSequenceRenderer(const AngiogramSettings & settings,
                            const ProjectionGeometry & geometry,
                            Projector::Pointer projector = nullptr);

  const AngiogramSettings & Settings() const { return m_Settings; }
  const ProjectionGeometry & Geometry() const { return m_Renderer.Geometry(); }

  /** The still frame's scene: `vessels` full of contrast at settings.concentration and the devices
   * the settings ask for, compiled at the settings' section length. Throws std::invalid_argument
   * for a tree that cannot be built. */
  AngiogramFrameScene FilledVessels(const Scene & vessels) const;

  /** Render compiled vessels (μ in iodine g/cm² per mm) through every view: the physics, the
   * per-view iodine sums and, when settings.labels, the labels. `images` is left empty: a frame is
   * displayed (Display) once its exposure and window are known. */
  AngiogramSequenceFrame RenderFrame(const AngiogramFrameScene & scene, double time = 0, double contraction = 0) const;

  /** One view of a frame through the detector and the display; `seed` draws its noise; `held`
   * fixes the exposure and the window (default: exposure control and percentiles). */
  AngiogramRenderer::DisplayedView Display(const AngiogramSequenceFrame & frame,
                                           unsigned view,
                                           std::uint32_t seed,
                                           const AngiogramDisplaySettings & held = {}) const;

  /** The renderer's Expose and Display of an exposed view, for many noise draws of one view. */
  AngiogramRenderer::ExposedView Expose(const AngiogramSequenceFrame & frame,
                                        unsigned view,
                                        const AngiogramDisplaySettings & held = {}) const
  {
    return m_Renderer.Expose(frame.rendered, view, held);
  }
  AngiogramRenderer::DisplayedView Display(const AngiogramRenderer::ExposedView & exposed,
                                           std::uint32_t seed,
                                           const AngiogramDisplaySettings & held = {}) const
  {
    return m_Renderer.Display(exposed, seed, held);
  }

  /** The still frame or the run the settings ask for, displayed, with labels. μ in `vessels` is
   * ignored: the contrast sets it. */
  AngiogramSequence Render(const Scene & vessels, const Progress & progress = {}) const;

  /** A finished frame, handed over in order: its index and the frame, displayed, with labels. */
  using FrameSink = std::function<void(unsigned frame, AngiogramSequenceFrame && finished)>;

  /** Render() for long runs: each frame goes to `sink` as soon as it is displayed and is not kept,
   * so memory is a few frames' whatever the run's length, and the frames are Render()'s bit for
   * bit. The held window needs the frame of most iodine first: every frame's iodine is projected
   * once beforehand (IodineSums, no physics), that frame and the first (whose exposure is held) are
   * rendered and kept until their turn, the others rendered in turn. Returns the sequence without
   * its frames' images, labels and stacks: times, contractions, iodine sums and the held settings
   * (what frames.csv needs). */
  AngiogramSequence RenderStreaming(const Scene & vessels,
                                    const FrameSink & sink,
                                    const Progress & progress = {}) const;

private:
  /** Frame f of a run: the bolus at its time, the heart contracted when motion is on. */
  AngiogramFrameScene RunFrameScene(unsigned f,
                                    const Scene & filled,
                                    const Scene & vessels,
                                    const VesselTree & tree,
                                    double & time,
                                    double & contraction) const;

  AngiogramSettings m_Settings;
  AngiogramRenderer m_Renderer;
};

} // namespace vdrr

#endif
