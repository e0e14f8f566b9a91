#ifndef vdrrHeartModel_h
#define vdrrHeartModel_h

#include "vdrrEigen.h"

#include <string>

namespace vdrr
{

/** \struct HeartModel
 * \brief The epicardium as an ellipsoid in patient LPS coordinates (x toward the patient's left, y
 * toward the back, z toward the head), centred at the C-arm isocentre by default.
 *
 * One definition for everything that needs the heart: the tree generator grows the coronaries on
 * its surface, the thorax phantom draws it as soft tissue that displaces lung, and cardiac motion
 * contracts the tree about its long axis. Before this model each of them had its own, and the
 * generator's and the phantom's disagreed (short axes about 30° apart, two semi-axes swapped), so
 * vessels did not lie on the heart shadow.
 *
 * The frame (Axes()) is derived from the long axis alone: column 0 is the long axis, base → apex;
 * column 1 the anterior direction (−y) made perpendicular to it; column 2 = column 1 × column 0,
 * toward the patient's left (the lateral wall of the left ventricle); in that order the three make
 * a left-handed triple (determinant −1), which an ellipsoid does not mind and which keeps the
 * generator's trees as they were grown before this model existed. The default long axis
 * normalize(0.55, −0.45, −0.70) points to the patient's left, anterior and inferior, and the
 * semi-axes 60 × 40 × 45 mm (long, anterior, lateral) are an average adult heart in diastole.
 */
struct HeartModel
{
  Eigen::Vector3d centre { 0, 0, 0 };              ///< mm
  Eigen::Vector3d longAxis { 0.55, -0.45, -0.70 }; ///< base → apex; any non-zero length
  Eigen::Vector3d semiAxes { 60, 40, 45 };         ///< mm along Axes() columns: long, anterior, lateral

  /** The orthonormal frame, columns long, anterior, lateral (see the class comment). */
  Eigen::Matrix3d Axes() const;

  /** Unit long axis, base → apex. */
  Eigen::Vector3d LongAxisDirection() const { return Axes().col(0); }

  /** The apex: centre + semiAxes[0] · long axis. */
  Eigen::Vector3d Apex() const { return centre + semiAxes[0] * LongAxisDirection(); }

  /** Throws vdrr::InputError naming `field` (e.g. "thorax.heart") and the member unless every value
   * is finite, the semi-axes positive and the long axis non-zero and not along the antero-posterior
   * direction (from which the frame could not be made). */
  void Validate(const std::string & field) const;
};

} // namespace vdrr

#endif
