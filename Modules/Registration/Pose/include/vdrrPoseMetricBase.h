#ifndef vdrrPoseMetricBase_h
#define vdrrPoseMetricBase_h

// What the metrics of 2-D/3-D registration share: the transform that moves the tree and the
// parameters as the optimisers see them, in mm of point motion, so that one step length, one
// simplex size and unit optimiser scales suit every parameter (CentrelineDistanceMetric,
// VesselImageMetric); or, instead, coordinates along a basis (a view's axes), in which what one view
// cannot see, its depth, is one coordinate that an optimiser can leave out or search on its own.

#include "itkObjectToObjectMetricBase.h"
#include "itkTransform.h"

#include <Eigen/Core>

#include <vector>

namespace vdrr
{

/** \class PoseMetricBase
 * \brief An ITK v4 metric of a tree's pose: the transform, and its parameters in mm of motion.
 */
class PoseMetricBase : public itk::ObjectToObjectMetricBase
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(PoseMetricBase);
  using Self = PoseMetricBase;
  using Superclass = itk::ObjectToObjectMetricBase;
  using Pointer = itk::SmartPointer<Self>;
  using ConstPointer = itk::SmartPointer<const Self>;
  using TransformType = itk::Transform<double, 3, 3>;

  itkTypeMacro(PoseMetricBase, ObjectToObjectMetricBase);

  /** The transform that moves the tree (an Euler3DTransform, a Similarity3DTransform). */
  void SetTransform(TransformType * transform);
  TransformType * GetTransform() const { return m_Transform.GetPointer(); }

  /** The parameters as the optimisers see them: transform parameter k times units[k], the mm of
   * point motion one unit makes (a rotation of θ moves points by about L·θ), so that one step
   * length and unit optimiser scales suit every parameter. `versor`: the first three are versor
   * components (VersorRigid3D, Similarity3D), whose increments the transform applies as rotation
   * angles, twice the component; UpdateTransformParameters converts. Default: all 1. */
  void SetParameterUnits(std::vector<double> units, bool versor);

  /** The parameters the optimisers see from now on: q, with the transform's parameters
   * origin + basis·q (a column per coordinate, the transform's parameter changes per unit of it),
   * each within ±bounds[k] where bounds are given (WithinBounds). For transforms whose parameters
   * add (Euler3DTransform), not versors. An empty basis returns to the parameters in units. */
  void SetBasis(const ParametersType & origin, const Eigen::MatrixXd & basis, const std::vector<double> & bounds = {});
  bool HasBasis() const { return m_Basis.size() > 0; }
  /** Whether the coordinates along the basis lie within its bounds (always, without a basis). */
  bool WithinBounds() const;

  /** The transform as a 4×4 matrix (it must be a MatrixOffsetTransformBase). */
  Eigen::Matrix4d TransformMatrix() const;

  NumberOfParametersType GetNumberOfParameters() const override;
  NumberOfParametersType GetNumberOfLocalParameters() const override { return GetNumberOfParameters(); }
  void SetParameters(ParametersType & parameters) override;
  const ParametersType & GetParameters() const override;
  bool HasLocalSupport() const override { return false; }
  void UpdateTransformParameters(const DerivativeType & derivative, ParametersValueType factor = 1.0) override;

protected:
  PoseMetricBase() = default;
  ~PoseMetricBase() override = default;

  /** What every Initialize() checks first: a transform, and units for each of its parameters. */
  void InitializeTransform();
  /** The mm of motion per unit of each transform parameter (SetParameterUnits). */
  const std::vector<double> & Units() const { return m_Units; }
  /** A derivative with respect to the transform's parameters, made one with respect to the
   * optimiser's (in units, or along the basis). */
  void ToOptimizerDerivative(DerivativeType & derivative) const;

  TransformType::Pointer m_Transform;

private:
  std::vector<double> m_Units;
  bool m_Versor = false;
  mutable ParametersType m_OptimizerParameters;
  ParametersType m_Origin;
  Eigen::MatrixXd m_Basis;
  std::vector<double> m_Bounds;
  ParametersType m_Coordinates;
};

} // namespace vdrr

#endif
