#ifndef vdrrArcLengthTable_h
#define vdrrArcLengthTable_h

#include "vdrrTrajectory.h"

#include <cstddef>
#include <vector>

namespace vdrr
{

/** \class ArcLengthTable
 * \brief The slicing of a trajectory into chords of length d, and the table (u_i, z_i) that maps
 * distance along the curve to parameter (Documentation/Method.md §2).
 *
 * u_{i+1} is the *first* parameter after u_i whose chord from t(u_i) is d: the crossing is
 * bracketed by marching in small parameter steps and refined by bisection, so a curve that bends
 * back cannot make it jump to a later crossing. z_{i+1} = z_i + d_i; the last entry is u = 1 at
 * z_n = z_{n-1} + |t(1) - t(u_{n-1})|. d_i = d except at tight bends [beyond the method]: where a
 * chord of d would leave either end's tangent 45° or more from the chord, it is halved until
 * neither is (at most to d/256), so that real centrelines with kinks are sliced, not refused.
 */
class ArcLengthTable
{
public:
  ArcLengthTable(const Trajectory & trajectory, double chordLength);

  std::size_t NumberOfEntries() const { return m_U.size(); }
  const std::vector<double> & U() const { return m_U; }
  const std::vector<double> & Z() const { return m_Z; }
  double ChordLength() const { return m_ChordLength; }
  /** Sections shortened at tight bends, and the shortest chord (d when none was). */
  std::size_t ShortenedSections() const { return m_ShortenedSections; }
  double ShortestChord() const { return m_ShortestChord; }

  /** Length along the slicing polyline, z_n. */
  double Length() const { return m_Z.back(); }

  /** u(z) by linear interpolation in the table; z is clamped to [0, Length()]. */
  double ParameterAtDistance(double z) const;

  /** z(u) by linear interpolation in the table; u is clamped to [0, 1]. */
  double DistanceAtParameter(double u) const;

private:
  std::vector<double> m_U;
  std::vector<double> m_Z;
  double m_ChordLength;
  std::size_t m_ShortenedSections = 0;
  double m_ShortestChord;
};

} // namespace vdrr

#endif
