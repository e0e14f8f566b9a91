#ifndef vdrrVesselImageMetric_h
#define vdrrVesselImageMetric_h

// The last stage of one-view 2-D/3-D vessel registration. The centreline metric
// (CentrelineDistanceMetric) captures the pose from afar, but it scores where the frame's detected
// centrelines are, and a detected centreline is off by a fraction of a pixel wherever vessels
// cross, branch, thin out or lie on anatomy: from one view that is as much as a change of depth of
// millimetres does (2 mm of depth scales a heart-sized tree's projection by about 0.3%). The frame
// holds that information in its vessels' edges, every pixel of them. So once the pose is close,
// this metric renders the tree itself with the exact projector (milliseconds a view) and compares
// it with the frame's vessels: the gradient correlation (the mean of the normalised
// cross-correlations of the derivatives along u and along v, as Penney et al. compared for 2-D/3-D
// registration in 1998) of a model of what the frame shows of the tree, (1 − e^(−k·∫μ))/k blurred
// by a Gaussian, with the frame's black top-hat (the vessels' darkening over the local background,
// which takes away anatomy larger than a vessel), over the frame less a band along its border
// (collimator blades, the field's edge, an export's mask). The correlation does not care about the
// contrast's strength or the display's window; the model's blur and response k are chosen once,
// where the centrelines put the tree (a model sharper than the frame would reward a larger
// magnification, which widens its vessels). Why gradients and not the signals themselves: what the
// tree does not hold but lies against it (the catheter in its ostium, anatomy's edges) pulled the
// signals' correlation towards a larger magnification: one view's depth came out 3.1 mm towards
// the source on average in the 10 held-out benchmark failures, 1.6 mm without the catheter, while
// the gradients' correlation, which answers to edges and not to how much dark lies near the tree,
// left them 0.5 mm off.

#include "vdrrGeneralizedCylinder.h"
#include "vdrrPoseMetricBase.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"

#include "itkMultiThreaderBase.h"

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <vector>

namespace vdrr
{

/** \class VesselImageMetric
 * \brief ITK v4 metric: 1 − the mean over views of the gradient correlation between the tree
 * rendered at the pose and the frame's vessel signal, in [0, 2]; derivative-free (for
 * AmoebaOptimizerv4, PowellOptimizerv4). Outside the bounds of a basis (PoseMetricBase::SetBasis)
 * the value is 2, the worst: a trust region, since far from the centrelines' pose the correlation
 * no longer tells poses apart.
 *
 * The tree is rendered by moving the views instead of the tree (the same image, without compiling
 * the tree again for every pose): the pose x ↦ M·x, M the transform after `initial`, seen by a view
 * is the tree as given seen by the view moved by M⁻¹.
 */
class VesselImageMetric : public PoseMetricBase
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(VesselImageMetric);
  using Self = VesselImageMetric;
  using Superclass = PoseMetricBase;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;

  itkNewMacro(Self) itkTypeMacro(VesselImageMetric, PoseMetricBase);

  /** The tree as given (it must outlive the metric) and the pose applied to it before the
   * transform (a similarity). */
  void SetTree(const CompiledScene * tree, const Eigen::Matrix4d & initial);
  /** One view and its frame (one channel, 8 or 16 bits, the view's detector size), compared at
   * 1/factor of the detector's resolution (at full resolution unless the factor divides the
   * detector's size). */
  void AddView(const ProjectionView & view, const cv::Mat & frame, unsigned factor);
  /** σ of the Gaussian blur (the comparison's pixels) that makes the rendered tree look as sharp as
   * the frames (they are blurred by the focal spot, the detector and the display). */
  void SetBlur(double pixels) { m_Blur = pixels; }
  /** k of the display's response the model takes, (1 − e^(−k·∫μ))/k (0: ∫μ itself). */
  void SetResponse(double k) { m_Response = k; }
  /** Threads for the renders (null: one). */
  void SetThreader(itk::MultiThreaderBase * threader) { m_Threader = threader; }

  /** The frame's vessel signal at 1/factor (CV_32F): its black top-hat, the vessels' darkening over
   * the background within `vesselPixels` (the widest vessel's width, in full-resolution pixels). */
  static cv::Mat VesselSignal(const cv::Mat & frame, unsigned factor, double vesselPixels);

  void Initialize() override;
  MeasureType GetValue() const override;
  void GetDerivative(DerivativeType & derivative) const override;
  void GetValueAndDerivative(MeasureType & value, DerivativeType & derivative) const override;

  /** The renders GetValue has made (one per pose: the same pose again reuses its render). */
  std::size_t GetNumberOfRenders() const { return m_Renders; }

protected:
  VesselImageMetric() = default;
  ~VesselImageMetric() override = default;

private:
  struct View
  {
    ProjectionView view; ///< at the comparison's resolution
    cv::Rect roi;        ///< the pixels compared (the frame less a band along its border)
    /** The vessel signal's derivatives along u and v (Sobel) in roi, each less its mean and
     * divided by its norm. */
    std::array<std::vector<float>, 2> gradients;
  };
  /** The correlation of a view's frame with the tree's line integrals there (the view's size). */
  static double Correlation(const View & view, const cv::Mat & lineIntegrals, double blur, double response);
  const CompiledScene * m_Tree = nullptr;
  Eigen::Matrix4d m_Initial = Eigen::Matrix4d::Identity();
  std::vector<View> m_Views;
  itk::MultiThreaderBase * m_Threader = nullptr;
  Projector::Pointer m_Projector;
  /** Render the tree at pose m (the transform after the initial pose) into m_Rendered. */
  void Render(const Eigen::Matrix4d & m) const;

  mutable std::vector<float> m_Rendered;
  mutable Eigen::Matrix4d m_RenderedPose = Eigen::Matrix4d::Identity(); ///< the pose m_Rendered shows
  double m_Blur = 0;     ///< σ of the model's Gaussian blur, in the comparison's pixels
  double m_Response = 1; ///< k of the model's response
  mutable std::size_t m_Renders = 0;
};

} // namespace vdrr

#endif
