#include "vdrrPoseMetricBase.h"

#include "itkMatrixOffsetTransformBase.h"

#include <cmath>
#include <stdexcept>

namespace vdrr
{

void
PoseMetricBase::SetTransform(TransformType * transform)
{
  m_Transform = transform;
  this->Modified();
}

void
PoseMetricBase::SetParameterUnits(std::vector<double> units, bool versor)
{
  for (const double u : units)
  {
    if (!(u > 0) || !std::isfinite(u))
    {
      throw std::invalid_argument(std::string(GetNameOfClass()) + ": parameter units must be finite and > 0");
    }
  }
  m_Units = std::move(units);
  m_Versor = versor;
  this->Modified();
}

void
PoseMetricBase::InitializeTransform()
{
  if (m_Transform.IsNull())
  {
    itkExceptionMacro("no transform");
  }
  if (m_Units.empty())
  {
    m_Units.assign(m_Transform->GetNumberOfParameters(), 1.0);
  }
  if (m_Units.size() != m_Transform->GetNumberOfParameters())
  {
    itkExceptionMacro("" << m_Units.size() << " parameter units for " << m_Transform->GetNumberOfParameters()
                         << " parameters");
  }
}

Eigen::Matrix4d
PoseMetricBase::TransformMatrix() const
{
  const auto * affine = dynamic_cast<const itk::MatrixOffsetTransformBase<double, 3, 3> *>(m_Transform.GetPointer());
  if (affine == nullptr)
  {
    throw std::logic_error(std::string(GetNameOfClass()) + ": the transform has no matrix");
  }
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      m(r, c) = affine->GetMatrix()(r, c);
    }
    m(r, 3) = affine->GetOffset()[r];
  }
  return m;
}

PoseMetricBase::NumberOfParametersType
PoseMetricBase::GetNumberOfParameters() const
{
  return m_Transform->GetNumberOfParameters();
}

void
PoseMetricBase::SetParameters(ParametersType & parameters)
{
  ParametersType p = parameters;
  for (unsigned k = 0; k < p.Size() && k < m_Units.size(); ++k)
  {
    p[k] /= m_Units[k];
  }
  m_Transform->SetParameters(p);
}

const PoseMetricBase::ParametersType &
PoseMetricBase::GetParameters() const
{
  m_OptimizerParameters = m_Transform->GetParameters();
  for (unsigned k = 0; k < m_OptimizerParameters.Size() && k < m_Units.size(); ++k)
  {
    m_OptimizerParameters[k] *= m_Units[k];
  }
  return m_OptimizerParameters;
}

void
PoseMetricBase::UpdateTransformParameters(const DerivativeType & derivative, ParametersValueType factor)
{
  DerivativeType update = derivative;
  for (unsigned k = 0; k < update.Size() && k < m_Units.size(); ++k)
  {
    update[k] /= m_Units[k];
  }
  if (m_Versor)
  {
    // A versor component's increment δ turns by about 2δ; the transform takes the angle.
    for (unsigned k = 0; k < 3 && k < update.Size(); ++k)
    {
      update[k] *= 2;
    }
  }
  m_Transform->UpdateTransformParameters(update, factor);
}

} // namespace vdrr
