#ifndef vdrrProjectionGeometry_h
#define vdrrProjectionGeometry_h

#include "vdrrEigen.h"
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace vdrr
{

using Matrix34d = Eigen::Matrix<double, 3, 4>;

/** A flat detector's pixel grid (Documentation/Formats.md `detector`). */
struct DetectorSpec
{
  std::array<unsigned, 2> size { { 1024, 1024 } }; ///< columns (u), rows (v)
  Eigen::Vector2d spacing { 0.2, 0.2 };            ///< mm along u and v
};

/** C-arm angles as in Documentation/Formats.md (LPS patient coordinates, isocentre at the origin). */
struct CArmAngles
{
  double primaryDeg = 0;   ///< > 0 LAO, < 0 RAO
  double secondaryDeg = 0; ///< > 0 cranial, < 0 caudal
  double sid = 1200;       ///< source to image (detector) distance, mm
  double sod = 800;        ///< source to isocentre distance, mm
};

/** RTK's nine parameters of one projection (rtk::ThreeDCircularProjectionGeometry). Note RTK's
 * naming: `sid` is source-to-isocentre and `sdd` source-to-detector. */
struct RtkParameters
{
  double sid = 1000;
  double sdd = 1536;
  double gantryDeg = 0;
  double outOfPlaneDeg = 0;
  double inPlaneDeg = 0;
  Eigen::Vector2d projOffset = Eigen::Vector2d::Zero();
  Eigen::Vector2d sourceOffset = Eigen::Vector2d::Zero();
};

/** Why a view is impossible: the field, named as in the views JSON (`source`, `detector_origin`,
 * `u_axis`, `v_axis`, `detector.size`, `detector.spacing`), and what is wrong with it. */
struct ViewProblem
{
  std::string field;
  std::string problem;
};

/** \class ProjectionView
 * \brief One point source and one flat detector: what a single projection sees; or, for RTK's
 * parallel geometry, one flat detector seen along parallel rays.
 *
 * `detectorOrigin` is the centre of pixel (0, 0); `uAxis` runs along image columns (pixel index 0),
 * `vAxis` along rows (index 1); both are unit vectors and orthogonal. How the view was specified
 * (C-arm angles, RTK parameters or explicit vectors) is kept so that files round-trip.
 *
 * A parallel-beam view (IsParallel(), from RTK parameters with sdd = 0) has no source point: every
 * pixel's ray is the whole line through its centre along RayDirection(), as RTK integrates it.
 * Source() throws for it, so that no code written for a point source uses it by mistake; a
 * projector or pipeline that needs a point source refuses such views by RefusePointSourceOnly().
 */
class ProjectionView
{
public:
  enum class Specification
  {
    Explicit,
    CArm,
    Rtk
  };

  ProjectionView() = default;

  /** The vectors as given; Validate() says whether they make a view. */
  static ProjectionView FromExplicit(std::string name,
                                     const Eigen::Vector3d & source,
                                     const Eigen::Vector3d & detectorOrigin,
                                     const Eigen::Vector3d & uAxis,
                                     const Eigen::Vector3d & vAxis,
                                     const DetectorSpec & detector);
  /** A C-arm view (Documentation/Conventions.md "C-arm angles"): the PA frame (source on +y, u = +x, v = −z) turned by
   * R = Rz(primary)·Rx(−secondary), i.e. the primary about the patient's z axis, then the secondary
   * about the rotated u axis. The pixel grid is centred on the detector centre. Throws
   * vdrr::InputError naming the parameter (RequireInRange) unless 0 < sod < sid and the angles are
   * finite. */
  static ProjectionView FromCArm(std::string name, const CArmAngles & angles, const DetectorSpec & detector);
  /** A view from RTK's parameters, as rtk::ThreeDCircularProjectionGeometry::AddProjection defines
   * them: in the rotated frame, whose axes in world coordinates are the columns of
   * Ry(gantry)·Rx(outOfPlane)·Rz(inPlane), the source is at (sourceOffset, sid) and the detector
   * plane at z = sid − sdd with u along the frame's x and v along its y. RTK's detector coordinates
   * have their origin at (projOffset, sid − sdd); RTK leaves the pixel grid to the projection stack,
   * and here it is centred on that origin, as RTK's own tools centre their stacks. Throws
   * vdrr::InputError naming the parameter (RequireInRange) unless every parameter is finite and
   * sdd >= 0. sdd = 0 is RTK's parallel geometry: rays along the frame's −z through every pixel,
   * the pixel grid centred on (projOffset) in the frame's x and y, in the plane z = sid (depths
   * are measured from there); the source offset then plays no part, as in RTK's matrix. */
  static ProjectionView FromRtk(std::string name, const RtkParameters & parameters, const DetectorSpec & detector);

  const std::string & Name() const { return m_Name; }
  /** The point source. Throws std::logic_error for a parallel-beam view, which has none. */
  const Eigen::Vector3d & Source() const;
  /** Whether the view is parallel-beam (see the class notes). */
  bool IsParallel() const { return m_Parallel; }
  /** The unit direction of every ray of a parallel-beam view, −DetectorNormal(); throws
   * std::logic_error for a point-source view, whose rays fan out from Source(). */
  Eigen::Vector3d RayDirection() const;
  const Eigen::Vector3d & DetectorOrigin() const { return m_DetectorOrigin; }
  const Eigen::Vector3d & UAxis() const { return m_UAxis; }
  const Eigen::Vector3d & VAxis() const { return m_VAxis; }
  const DetectorSpec & Detector() const { return m_Detector; }
  Specification GetSpecification() const { return m_Specification; }
  const std::optional<CArmAngles> & CArm() const { return m_CArm; }
  const std::optional<RtkParameters> & Rtk() const { return m_Rtk; }

  /** Unit normal of the detector plane, uAxis × vAxis. */
  Eigen::Vector3d DetectorNormal() const;
  /** Centre of the detector's pixel grid. */
  Eigen::Vector3d DetectorCentre() const;
  /** World position of the centre of pixel (i, j) (i along u, j along v; fractional allowed). */
  Eigen::Vector3d PixelCentre(double i, double j) const;
  /** Distance from the source to the detector plane, along its normal (never negative); 0 for a
   * parallel-beam view. */
  double SourceToDetectorDistance() const;

  /** 3×4 matrix P with P·[x;1] ∝ [i; j; 1], the continuous pixel index of the projection of x. The
   * third component is the depth of x in mm from the source along the viewing direction (towards
   * the detector), so it is positive for points in front of the source. For a parallel-beam view P
   * is affine, its last row [0 0 0 1]: the orthographic projection onto the pixel grid. */
  Matrix34d ProjectionMatrix() const;

  /** RTK's nine parameters describing this view, when it can be expressed in them (the detector's
   * u × v must point towards the source); throws std::invalid_argument otherwise. A view made from
   * RTK parameters gives them back as they were; any other view gets angles in [0°, 360°), as RTK
   * stores them, recovered from RTK's ZXY decomposition, and FromRtk() of the result reproduces
   * the source, the detector origin and the axes. */
  RtkParameters ToRtk() const;

  /** Throws std::invalid_argument with a message naming the view and the field when the view is
   * impossible: non-finite numbers, non-positive sizes or spacings, axes not unit and orthogonal
   * (within 1e-6), the source on (within 1e-6 mm of) the detector plane (a parallel-beam view has
   * no source to check). */
  void Validate() const;

  /** The first problem Validate() would report, or nothing when the view is possible. Readers use it
   * to name the offending field in their own terms. */
  std::optional<ViewProblem> FindProblem() const;

private:
  /** The one place a view is assembled from a rotated frame: `toWorld` maps frame coordinates to
   * world coordinates; the source, the detector centre and the image axes are given in the frame. */
  static ProjectionView FromRotatedFrame(std::string name,
                                         const Eigen::Matrix3d & toWorld,
                                         const Eigen::Vector3d & sourceInFrame,
                                         const Eigen::Vector3d & detectorCentreInFrame,
                                         const Eigen::Vector3d & uAxisInFrame,
                                         const Eigen::Vector3d & vAxisInFrame,
                                         const DetectorSpec & detector);

  std::string m_Name;
  Eigen::Vector3d m_Source = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_DetectorOrigin = Eigen::Vector3d::Zero();
  Eigen::Vector3d m_UAxis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d m_VAxis = Eigen::Vector3d::UnitY();
  DetectorSpec m_Detector;
  Specification m_Specification = Specification::Explicit;
  bool m_Parallel = false;
  std::optional<CArmAngles> m_CArm;
  std::optional<RtkParameters> m_Rtk;
};

/** \class ProjectionGeometry
 * \brief Any number of views, shared by every projector (the RTK idea: geometry as data), on one
 * detector.
 *
 * The views form one projection stack (a 3-D image whose third index is the view), so they share
 * one detector size and spacing; the type holds that rule, so that no projector, filter or reader
 * has to check it again: AddView refuses a view whose detector differs from the first view's. */
class ProjectionGeometry
{
public:
  ProjectionGeometry() = default;
  /** The views in order; throws std::invalid_argument as AddView does. */
  explicit ProjectionGeometry(std::vector<ProjectionView> views);

  /** Adds a view. Throws std::invalid_argument ("view 2's detector differs from views[0]'s: ...")
   * when its detector size or spacing differs from the first view's. */
  void AddView(ProjectionView view);
  std::size_t NumberOfViews() const { return m_Views.size(); }
  const ProjectionView & View(std::size_t i) const { return m_Views.at(i); }
  const std::vector<ProjectionView> & Views() const { return m_Views; }

  /** The detector every view shares. Throws std::logic_error when there is no view. */
  const DetectorSpec & Detector() const;

  /** ProjectionView::Validate() for every view; the message names the view as `views[3] ("LAO30")`. */
  void Validate() const;

  /** Whether any view is parallel-beam. */
  bool HasParallelViews() const;

  /** For the projectors and pipelines that need a point source (point sampling, the voxel baseline,
   * the thorax phantom, the angiogram's labels): throws std::invalid_argument naming the first
   * parallel-beam view and `who` ("views[2] ("view-002"): parallel-beam geometry (RTK's sdd = 0):
   * the point-sampling projector needs a point source; only the exact projector renders parallel
   * beams"). */
  void RefusePointSourceOnly(const std::string & who) const;

private:
  std::vector<ProjectionView> m_Views;
};

/** The name of view `index` when nothing names it (`view-000`, `view-001`, ...): the readers of views
 * files and RTK XML, vdrr-views and the Python module all number views this way. */
std::string DefaultViewName(std::size_t index);

/** A C-arm view's clinical name from its angles, rounded to whole degrees: `LAO30_CRA20`,
 * `RAO28_CAU18` (0° counts as LAO and CRA). Random dataset views and registration cases are named
 * this way. */
std::string CArmViewName(const CArmAngles & angles);

/** RTK's own 3×4 matrix for these parameters, as rtk::ThreeDCircularProjectionGeometry builds it and
 * its XML files store it (`<Matrix>`): it maps world points to detector coordinates in mm, with the
 * origin of those coordinates at the detector-frame origin and RTK's signs (the homogeneous coordinate
 * is negative in front of the source). For sdd = 0 (parallel) it is RTK's affine form, the frame's
 * x and y less the projection offset. Readers compare it with the file's matrix. */
Matrix34d RtkProjectionMatrix(const RtkParameters & parameters);

} // namespace vdrr

#endif
