#ifndef vdrrCentrelineDistanceMetric_h
#define vdrrCentrelineDistanceMetric_h

// The metric that captures the pose in 2-D/3-D vessel registration. Why this one and not an image
// similarity of rendered and observed frames: the tree's centrelines are exactly known, while the
// frame's grey levels depend on anatomy, noise, display and contrast filling that a rendered tree
// does not share; and a distance map gives a basin that grows linearly with the offset (a blurred
// image's basin is only as wide as the blur). (Once the pose is close, one view's depth needs more
// than detected centrelines tell: VesselImageMetric compares the rendered tree with the frame.) So the tree's
// centreline points are moved by the transform, projected through every view and scored by the distance, in pixels,
// from where they land to the nearest centreline of the frame's vessels (VesselDistanceMap). The Geman–McClure kernel
// ρ(d) = d² / (d² + c²) makes the score robust: points of vessels the frame does not show (unfilled, too thin,
// foreshortened) and frame vessels the tree does not hold (a catheter, another tree) cost at most 1 instead of pulling
// the pose. Its width c is what the pyramid narrows, coarse to fine.

#include "vdrrProjectionGeometry.h"
#include "vdrrVesselDistanceMap.h"

#include "vdrrPoseMetricBase.h"

#include <memory>
#include <vector>

namespace vdrr
{

/** \class CentrelineDistanceMetric
 * \brief ITK v4 metric: the weighted mean of ρ(distance) over a tree's centreline points as every
 * view sees them, in [0, 1].
 *
 * Its derivative is analytic (the transform's Jacobian, the perspective projection's and the
 * distance map's bilinear gradient). As every ITK v4 metric, GetDerivative() returns the direction
 * that lowers the value (the negative gradient), which the v4 optimisers add to the parameters.
 * A point behind a view's source or outside the field its map covers costs 1 (the most a point
 * can cost) and does not pull: trees run off the frame, and pulling them in would bias the pose.
 */
class CentrelineDistanceMetric : public PoseMetricBase
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(CentrelineDistanceMetric);

  using Self = CentrelineDistanceMetric;
  using Superclass = PoseMetricBase;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;

  itkNewMacro(Self) itkTypeMacro(CentrelineDistanceMetric, PoseMetricBase);

  /** The tree's centreline points (world mm, before the transform) and their weights (> 0). */
  void SetPoints(std::vector<Eigen::Vector3d> points, std::vector<double> weights);
  /** One view: its projection matrix (ProjectionView::ProjectionMatrix) and the frame's map. */
  void AddView(const Matrix34d & projection, std::shared_ptr<const VesselDistanceMap> map);
  void ClearViews() { m_Views.clear(); }
  /** The kernel's width c, in full-resolution pixels. */
  void SetRobustWidth(double pixels) { m_RobustWidth = pixels; }
  double GetRobustWidth() const { return m_RobustWidth; }

  void Initialize() override;
  MeasureType GetValue() const override;
  void GetDerivative(DerivativeType & derivative) const override;
  void GetValueAndDerivative(MeasureType & value, DerivativeType & derivative) const override;

protected:
  CentrelineDistanceMetric() = default;
  ~CentrelineDistanceMetric() override = default;

private:
  struct View
  {
    Matrix34d projection;
    std::shared_ptr<const VesselDistanceMap> map;
  };
  MeasureType Evaluate(DerivativeType * derivative) const;

  std::vector<Eigen::Vector3d> m_Points;
  std::vector<double> m_Weights;
  std::vector<View> m_Views;
  double m_RobustWidth = 8;
};

} // namespace vdrr

#endif
