#include "vdrrIntensity.h"

#include "itkUnaryGeneratorImageFilter.h"

#include <cmath>
#include <stdexcept>

namespace vdrr
{

namespace
{
ProjectionStackType::Pointer
Intensity(const ProjectionStackType * lineIntegrals, double i0, unsigned numberOfWorkUnits, bool inPlace)
{
  if (!(i0 > 0) || !std::isfinite(i0))
  {
    throw std::invalid_argument("I0 must be a positive number");
  }
  // One pass in float: ExpNegativeImageFilter followed by a multiplication took two passes over
  // the stack in double, as long as the exact projector itself on 8 views of 1024². Most pixels of
  // a vessel tree's projection see no vessel (p = 0), and those skip the exponential.
  const auto scale = static_cast<float>(i0);
  auto filter = itk::UnaryGeneratorImageFilter<ProjectionStackType, ProjectionStackType>::New();
  filter->SetInput(lineIntegrals);
  filter->SetInPlace(inPlace);
  filter->SetFunctor([scale](float p) { return p == 0 ? scale : scale * std::exp(-p); });
  if (numberOfWorkUnits > 0)
  {
    filter->SetNumberOfWorkUnits(numberOfWorkUnits);
  }
  filter->Update();
  ProjectionStackType::Pointer result = filter->GetOutput();
  result->DisconnectPipeline();
  return result;
}
} // namespace

ProjectionStackType::Pointer
ComputeIntensity(const ProjectionStackType * lineIntegrals, double i0, unsigned numberOfWorkUnits)
{
  return Intensity(lineIntegrals, i0, numberOfWorkUnits, false);
}

ProjectionStackType::Pointer
ComputeIntensityInPlace(ProjectionStackType * lineIntegrals, double i0, unsigned numberOfWorkUnits)
{
  return Intensity(lineIntegrals, i0, numberOfWorkUnits, true);
}

} // namespace vdrr
