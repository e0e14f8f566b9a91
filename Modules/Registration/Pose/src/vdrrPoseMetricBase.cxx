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

void
PoseMetricBase::SetBasis(const ParametersType & origin,
                         const Eigen::MatrixXd & basis,
                         const std::vector<double> & bounds)
{
  if (basis.size() > 0 && (m_Versor || static_cast<Eigen::Index>(origin.Size()) != basis.rows()))
  {
    throw std::invalid_argument(std::string(GetNameOfClass()) +
                                ": a basis needs additive parameters and a row per parameter");
  }
  m_Origin = origin;
  m_Basis = basis;
  m_Bounds = bounds;
  m_Coordinates.SetSize(static_cast<unsigned>(basis.cols()));
  m_Coordinates.Fill(0.0);
  if (basis.size() > 0)
  {
    m_Transform->SetParameters(m_Origin);
  }
  this->Modified();
}

bool
PoseMetricBase::WithinBounds() const
{
  for (std::size_t k = 0; HasBasis() && k < m_Bounds.size() && k < m_Coordinates.Size(); ++k)
  {
    if (!(std::abs(m_Coordinates[static_cast<unsigned>(k)]) <= m_Bounds[k]))
    {
      return false;
    }
  }
  return true;
}

void
PoseMetricBase::ToOptimizerDerivative(DerivativeType & derivative) const
{
  if (HasBasis())
  {
    // dV/dq = Bᵀ·dV/dp.
    DerivativeType along(static_cast<unsigned>(m_Basis.cols()));
    for (Eigen::Index c = 0; c < m_Basis.cols(); ++c)
    {
      double sum = 0;
      for (Eigen::Index r = 0; r < m_Basis.rows(); ++r)
      {
        sum += m_Basis(r, c) * derivative[static_cast<unsigned>(r)];
      }
      along[static_cast<unsigned>(c)] = sum;
    }
    derivative = along;
    return;
  }
  // d/dq = d/dp / units: the optimisers' parameters are q = p · units.
  for (unsigned k = 0; k < derivative.Size() && k < m_Units.size(); ++k)
  {
    derivative[k] /= m_Units[k];
  }
}

PoseMetricBase::NumberOfParametersType
PoseMetricBase::GetNumberOfParameters() const
{
  return HasBasis() ? static_cast<NumberOfParametersType>(m_Basis.cols()) : m_Transform->GetNumberOfParameters();
}

void
PoseMetricBase::SetParameters(ParametersType & parameters)
{
  if (HasBasis())
  {
    m_Coordinates = parameters;
    ParametersType p = m_Origin;
    for (Eigen::Index r = 0; r < m_Basis.rows(); ++r)
    {
      for (Eigen::Index c = 0; c < m_Basis.cols(); ++c)
      {
        p[static_cast<unsigned>(r)] += m_Basis(r, c) * parameters[static_cast<unsigned>(c)];
      }
    }
    m_Transform->SetParameters(p);
    return;
  }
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
  if (HasBasis())
  {
    return m_Coordinates;
  }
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
  if (HasBasis())
  {
    ParametersType q = m_Coordinates;
    for (unsigned k = 0; k < q.Size() && k < derivative.Size(); ++k)
    {
      q[k] += factor * derivative[k];
    }
    SetParameters(q);
    return;
  }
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
