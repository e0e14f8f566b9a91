#ifndef vdrrIntensity_h
#define vdrrIntensity_h

#include "itkImage.h"

namespace vdrr
{

using ProjectionStackType = itk::Image<float, 3>;

/** The transmitted intensity I = I0·exp(−p) of a line-integral stack, through ITK's
 * ExpNegativeImageFilter and a multiplication by I0 (geometry information is kept). */
ProjectionStackType::Pointer ComputeIntensity(const ProjectionStackType * lineIntegrals,
                                              double i0,
                                              unsigned numberOfWorkUnits = 0);

} // namespace vdrr

#endif
