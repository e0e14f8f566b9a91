#ifndef vdrrIntensity_h
#define vdrrIntensity_h

#include "itkImage.h"

namespace vdrr
{

using ProjectionStackType = itk::Image<float, 3>;

/** The transmitted intensity I = I0·exp(−p) of a line-integral stack, in one multithreaded pass of
 * ITK's UnaryGeneratorImageFilter (geometry information is kept). Throws std::invalid_argument
 * unless I0 is positive and finite. */
ProjectionStackType::Pointer ComputeIntensity(const ProjectionStackType * lineIntegrals,
                                              double i0,
                                              unsigned numberOfWorkUnits = 0);

/** ComputeIntensity() over the line integrals' own buffer, which the returned image takes over:
 * `lineIntegrals` is left empty. For a caller done with the line integrals: a fresh 32 MiB stack's
 * first touch (its page faults) took twice as long as the exponentials themselves. */
ProjectionStackType::Pointer ComputeIntensityInPlace(ProjectionStackType * lineIntegrals,
                                                     double i0,
                                                     unsigned numberOfWorkUnits = 0);

} // namespace vdrr

#endif
