#include "vdrrIntensity.h"

#include "itkExpNegativeImageFilter.h"
#include "itkMultiplyImageFilter.h"

#include <cmath>
#include <stdexcept>

namespace vdrr
{

ProjectionStackType::Pointer
ComputeIntensity(const ProjectionStackType * lineIntegrals, double i0, unsigned numberOfWorkUnits)
{
  if (!(i0 > 0) || !std::isfinite(i0))
  {
    throw std::invalid_argument("I0 must be a positive number");
  }
  using ExpType = itk::ExpNegativeImageFilter<ProjectionStackType, ProjectionStackType>;
  using MultiplyType = itk::MultiplyImageFilter<ProjectionStackType, ProjectionStackType, ProjectionStackType>;
  auto exp = ExpType::New();
  exp->SetInput(lineIntegrals);
  auto multiply = MultiplyType::New();
  multiply->SetInput(exp->GetOutput());
  multiply->SetConstant(static_cast<float>(i0));
  if (numberOfWorkUnits > 0)
  {
    exp->SetNumberOfWorkUnits(numberOfWorkUnits);
    multiply->SetNumberOfWorkUnits(numberOfWorkUnits);
  }
  multiply->Update();
  ProjectionStackType::Pointer result = multiply->GetOutput();
  result->DisconnectPipeline();
  return result;
}

} // namespace vdrr
