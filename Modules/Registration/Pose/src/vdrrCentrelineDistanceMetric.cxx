#include "vdrrCentrelineDistanceMetric.h"

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace vdrr
{

void
CentrelineDistanceMetric::SetPoints(std::vector<Eigen::Vector3d> points, std::vector<double> weights)
{
  if (points.size() != weights.size())
  {
    throw std::invalid_argument("CentrelineDistanceMetric: " + std::to_string(points.size()) + " points but " +
                                std::to_string(weights.size()) + " weights");
  }
  m_Points = std::move(points);
  m_Weights = std::move(weights);
  this->Modified();
}

void
CentrelineDistanceMetric::AddView(const Matrix34d & projection, std::shared_ptr<const VesselDistanceMap> map)
{
  m_Views.push_back(View { projection, std::move(map) });
  this->Modified();
}

void
CentrelineDistanceMetric::Initialize()
{
  InitializeTransform();
  if (m_Points.empty() || m_Views.empty())
  {
    itkExceptionMacro("no points or no views");
  }
  if (!(m_RobustWidth > 0))
  {
    itkExceptionMacro("the robust width must be > 0, got " << m_RobustWidth);
  }
}

CentrelineDistanceMetric::MeasureType
CentrelineDistanceMetric::Evaluate(DerivativeType * derivative) const
{
  const unsigned n = m_Transform->GetNumberOfParameters();
  if (derivative != nullptr)
  {
    derivative->SetSize(n);
    derivative->Fill(0.0);
  }
  const double c2 = m_RobustWidth * m_RobustWidth;
  TransformType::JacobianType jacobian(3, n);
  double sum = 0;
  for (std::size_t i = 0; i < m_Points.size(); ++i)
  {
    const TransformType::InputPointType p { { m_Points[i].x(), m_Points[i].y(), m_Points[i].z() } };
    const TransformType::OutputPointType q = m_Transform->TransformPoint(p);
    const Eigen::Vector4d x(q[0], q[1], q[2], 1.0);
    bool haveJacobian = false;
    for (const View & view : m_Views)
    {
      const Eigen::Vector3d h = view.projection * x;
      const double u = h.x() / h.z();
      const double v = h.y() / h.z();
      if (!(h.z() > 0) || !view.map->Covers(u, v))
      {
        // Unseen: as far from every vessel as a point can be, and no pull.
        sum += m_Weights[i];
        continue;
      }
      double gu = 0;
      double gv = 0;
      const double d =
        view.map->Sample(u, v, derivative != nullptr ? &gu : nullptr, derivative != nullptr ? &gv : nullptr);
      const double d2 = d * d;
      sum += m_Weights[i] * d2 / (d2 + c2);
      if (derivative == nullptr)
      {
        continue;
      }
      const double dRho = 2 * d * c2 / ((d2 + c2) * (d2 + c2));
      // d(u, v)/dx of the perspective division, then the chain to the distance.
      const Eigen::RowVector3d du = (view.projection.row(0).head<3>() - u * view.projection.row(2).head<3>()) / h.z();
      const Eigen::RowVector3d dv = (view.projection.row(1).head<3>() - v * view.projection.row(2).head<3>()) / h.z();
      const Eigen::RowVector3d dx = m_Weights[i] * dRho * (gu * du + gv * dv);
      if (!haveJacobian)
      {
        m_Transform->ComputeJacobianWithRespectToParameters(p, jacobian);
        haveJacobian = true;
      }
      for (unsigned k = 0; k < n; ++k)
      {
        (*derivative)[k] -= dx(0) * jacobian(0, k) + dx(1) * jacobian(1, k) + dx(2) * jacobian(2, k);
      }
    }
  }
  const double total = std::accumulate(m_Weights.begin(), m_Weights.end(), 0.0) * static_cast<double>(m_Views.size());
  if (derivative != nullptr)
  {
    *derivative /= total;
    ToOptimizerDerivative(*derivative);
  }
  return sum / total;
}

CentrelineDistanceMetric::MeasureType
CentrelineDistanceMetric::GetValue() const
{
  m_Value = Evaluate(nullptr);
  return m_Value;
}

void
CentrelineDistanceMetric::GetDerivative(DerivativeType & derivative) const
{
  m_Value = Evaluate(&derivative);
}

void
CentrelineDistanceMetric::GetValueAndDerivative(MeasureType & value, DerivativeType & derivative) const
{
  m_Value = Evaluate(&derivative);
  value = m_Value;
}

} // namespace vdrr
