#ifndef vdrrSection_h
#define vdrrSection_h

#include "vdrrSectionSolid.h"

namespace vdrr
{

/** \class Section
 * \brief One section of a compiled scene: its solid (SectionSolid) and what renders it, the
 * cylinder and object it belongs to, its priority and the μ scale of the cylinder there. The
 * projectors, the section index and the exactly-once rule read both; geometry-only code takes the
 * SectionSolid.
 */
struct Section : SectionSolid
{
  /** Multiplier of the cylinder's μ in this section: the cylinder's muScale profile at the
   * section's mid-distance, so piecewise constant per section of length d (a bolus front is
   * resolved to d, 0.5 mm by default). */
  double muScale = 1;
  int cylinder = -1;    ///< index of the cylinder in the compiled scene
  int object = -1;      ///< index of the object in the scene
  int order = -1;       ///< global rendering order (priority), 0 first
  bool rendered = true; ///< false for cylinders that are only ever subtracted
};

} // namespace vdrr

#endif
