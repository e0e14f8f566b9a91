#ifndef vdrrProjectionErrors_h
#define vdrrProjectionErrors_h

#include <cstddef>
#include <iosfwd>

namespace vdrr
{

/** How far a line-integral stack is from a reference stack (usually the exact projector's). */
struct ProjectionErrors
{
  double relativeL1 = 0;           ///< Σ|p − p_ref| / Σ|p_ref|
  double relativeL2 = 0;           ///< √(Σ(p − p_ref)²) / √(Σ p_ref²)
  double maximumAbsolute = 0;      ///< max |p − p_ref|
  double silhouetteRelativeL1 = 0; ///< relativeL1 over silhouette pixels only
  double intensityPsnr = 0;        ///< PSNR of I0·exp(−p) against I0·exp(−p_ref), peak I0, in dB
  std::size_t pixels = 0;
  std::size_t silhouettePixels = 0;
};

/** Compare two stacks of `views` images of `columns` × `rows` (column index fastest).
 *
 * Silhouette pixels are those of the reference's vessel mask (p_ref > threshold) with a 4-neighbour
 * outside it, or outside it with a 4-neighbour inside: the band where a vessel's edge falls, where
 * blur and partial volume show first. The threshold is 1e-6 of the reference maximum.
 * PSNR uses I0 = 1 (it does not depend on I0). */
ProjectionErrors CompareProjections(const float * test,
                                    const float * reference,
                                    std::size_t columns,
                                    std::size_t rows,
                                    std::size_t views);

std::ostream & operator<<(std::ostream & os, const ProjectionErrors & e);

} // namespace vdrr

#endif
