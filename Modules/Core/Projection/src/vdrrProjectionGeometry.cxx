#include "vdrrProjectionGeometry.h"

#include "vdrrEigen.h"
#include "vdrrNumberText.h"
#include "vdrrValueRange.h"
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace vdrr
{

namespace
{

constexpr double axisTolerance = 1e-6;
constexpr double planeTolerance = 1e-6; // mm
constexpr double pi = 3.14159265358979323846;

double
Radians(double degrees)
{
  return degrees * (pi / 180.0);
}

double
Degrees(double radians)
{
  return radians * (180.0 / pi);
}

/** An angle in [0, 360), the range RTK stores its angles in. */
double
NormalisedDegrees(double degrees)
{
  double a = degrees - 360.0 * std::floor(degrees / 360.0);
  if (a >= 360.0) // a tiny negative angle rounds up to 360
  {
    a = 0.0;
  }
  return a;
}

/** Offset from the centre of pixel (0, 0) to the centre of the pixel grid, along u and v. */
Eigen::Vector2d
HalfExtent(const DetectorSpec & detector)
{
  return { 0.5 * (static_cast<double>(detector.size[0]) - 1.0) * detector.spacing[0],
           0.5 * (static_cast<double>(detector.size[1]) - 1.0) * detector.spacing[1] };
}

/** RTK's rotation from world to rotated-frame coordinates: itk::Euler3DTransform in its ZXY order,
 * Rz·Rx·Ry, with the negated angles RTK passes to it. */
Eigen::Matrix3d
RtkWorldToFrame(const RtkParameters & p)
{
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(-Radians(p.inPlaneDeg), Vector3d::UnitZ()) *
          AngleAxisd(-Radians(p.outOfPlaneDeg), Vector3d::UnitX()) *
          AngleAxisd(-Radians(p.gantryDeg), Vector3d::UnitY()))
    .toRotationMatrix();
}

/** The angles (a, b, c) with worldToFrame = Rz(a)·Rx(b)·Ry(c), b in [−90°, 90°]. The last row
 * fixes b and c; a is then read from what is left, Rz(a) = worldToFrame·(Rx(b)·Ry(c))ᵀ, so that the
 * three stay consistent even at gimbal lock (b = ±90°, where only a + c or a − c is determined). */
Eigen::Vector3d
ZxyAngles(const Eigen::Matrix3d & worldToFrame)
{
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const Eigen::Matrix3d & m = worldToFrame;
  const double b = std::atan2(m(2, 1), std::hypot(m(2, 0), m(2, 2)));
  const double c = std::atan2(-m(2, 0), m(2, 2));
  const Eigen::Matrix3d xy = (AngleAxisd(b, Vector3d::UnitX()) * AngleAxisd(c, Vector3d::UnitY())).toRotationMatrix();
  const Eigen::Matrix3d z = m * xy.transpose();
  const double a = std::atan2(z(1, 0), z(0, 0));
  return { a, b, c };
}

std::string
Format(const Eigen::Vector3d & v)
{
  return '[' + ExactNumberText(v[0]) + ", " + ExactNumberText(v[1]) + ", " + ExactNumberText(v[2]) + ']';
}

} // namespace

ProjectionView
ProjectionView::FromRotatedFrame(std::string name,
                                 const Eigen::Matrix3d & toWorld,
                                 const Eigen::Vector3d & sourceInFrame,
                                 const Eigen::Vector3d & detectorCentreInFrame,
                                 const Eigen::Vector3d & uAxisInFrame,
                                 const Eigen::Vector3d & vAxisInFrame,
                                 const DetectorSpec & detector)
{
  ProjectionView view;
  view.m_Name = std::move(name);
  view.m_Source = toWorld * sourceInFrame;
  view.m_UAxis = toWorld * uAxisInFrame;
  view.m_VAxis = toWorld * vAxisInFrame;
  view.m_Detector = detector;
  const Eigen::Vector2d half = HalfExtent(detector);
  view.m_DetectorOrigin = toWorld * detectorCentreInFrame - half[0] * view.m_UAxis - half[1] * view.m_VAxis;
  return view;
}

ProjectionView
ProjectionView::FromExplicit(std::string name,
                             const Eigen::Vector3d & source,
                             const Eigen::Vector3d & detectorOrigin,
                             const Eigen::Vector3d & uAxis,
                             const Eigen::Vector3d & vAxis,
                             const DetectorSpec & detector)
{
  ProjectionView view;
  view.m_Name = std::move(name);
  view.m_Source = source;
  view.m_DetectorOrigin = detectorOrigin;
  view.m_UAxis = uAxis;
  view.m_VAxis = vAxis;
  view.m_Detector = detector;
  view.m_Specification = Specification::Explicit;
  return view;
}

ProjectionView
ProjectionView::FromCArm(std::string name, const CArmAngles & angles, const DetectorSpec & detector)
{
  RequireInRange("primary_deg", angles.primaryDeg, ValueRange::Finite(), "an angle", "degrees");
  RequireInRange("secondary_deg", angles.secondaryDeg, ValueRange::Finite(), "an angle", "degrees");
  RequireInRange("sod", angles.sod, ValueRange::Above(0), "a distance", "mm");
  // The isocentre must lie between the source and the detector.
  RequireInRange("sid", angles.sid, ValueRange::Above(angles.sod), "a distance", "mm");

  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  // Documentation/Conventions.md "C-arm angles": the primary turns the PA frame about the patient's z axis (LAO takes
  // the detector, on −y at PA, towards +x); the secondary then turns it about the rotated u axis, with
  // the sign that takes the detector towards the head (+z) for cranial angles.
  const Eigen::Matrix3d toWorld = (AngleAxisd(Radians(angles.primaryDeg), Vector3d::UnitZ()) *
                                   AngleAxisd(-Radians(angles.secondaryDeg), Vector3d::UnitX()))
                                    .toRotationMatrix();
  ProjectionView view = FromRotatedFrame(std::move(name),
                                         toWorld,
                                         Vector3d(0, angles.sod, 0),
                                         Vector3d(0, angles.sod - angles.sid, 0),
                                         Vector3d::UnitX(),
                                         -Vector3d::UnitZ(),
                                         detector);
  view.m_Specification = Specification::CArm;
  view.m_CArm = angles;
  return view;
}

ProjectionView
ProjectionView::FromRtk(std::string name, const RtkParameters & parameters, const DetectorSpec & detector)
{
  const RtkParameters & p = parameters;
  const ValueRange finite = ValueRange::Finite();
  RequireInRange("sid", p.sid, finite, "a distance", "mm");
  RequireInRange("sdd", p.sdd, ValueRange::AtLeast(0), "a distance (0 for parallel beams)", "mm");
  RequireInRange("gantry_deg", p.gantryDeg, finite, "an angle", "degrees");
  RequireInRange("out_of_plane_deg", p.outOfPlaneDeg, finite, "an angle", "degrees");
  RequireInRange("in_plane_deg", p.inPlaneDeg, finite, "an angle", "degrees");
  RequireEachInRange("proj_offset", p.projOffset, finite, "an offset", "mm");
  RequireEachInRange("source_offset", p.sourceOffset, finite, "an offset", "mm");

  using Eigen::Vector3d;
  // With sdd = 0 the detector plane is z = sid; the source point is kept out of reach (Source()).
  ProjectionView view = FromRotatedFrame(std::move(name),
                                         RtkWorldToFrame(p).transpose(),
                                         Vector3d(p.sourceOffset[0], p.sourceOffset[1], p.sid),
                                         Vector3d(p.projOffset[0], p.projOffset[1], p.sid - p.sdd),
                                         Vector3d::UnitX(),
                                         Vector3d::UnitY(),
                                         detector);
  view.m_Specification = Specification::Rtk;
  view.m_Parallel = p.sdd == 0;
  view.m_Rtk = parameters;
  return view;
}

const Eigen::Vector3d &
ProjectionView::Source() const
{
  if (m_Parallel)
  {
    throw std::logic_error("view \"" + m_Name + "\" is parallel-beam: it has no source point");
  }
  return m_Source;
}

Eigen::Vector3d
ProjectionView::RayDirection() const
{
  if (!m_Parallel)
  {
    throw std::logic_error("view \"" + m_Name + "\" has a point source: its rays have no one direction");
  }
  return -DetectorNormal();
}

Eigen::Vector3d
ProjectionView::DetectorNormal() const
{
  return m_UAxis.cross(m_VAxis).normalized();
}

Eigen::Vector3d
ProjectionView::DetectorCentre() const
{
  const Eigen::Vector2d half = HalfExtent(m_Detector);
  return m_DetectorOrigin + half[0] * m_UAxis + half[1] * m_VAxis;
}

Eigen::Vector3d
ProjectionView::PixelCentre(double i, double j) const
{
  return m_DetectorOrigin + (i * m_Detector.spacing[0]) * m_UAxis + (j * m_Detector.spacing[1]) * m_VAxis;
}

double
ProjectionView::SourceToDetectorDistance() const
{
  return m_Parallel ? 0.0 : std::abs(DetectorNormal().dot(m_Source - m_DetectorOrigin));
}

Matrix34d
ProjectionView::ProjectionMatrix() const
{
  if (m_Parallel)
  {
    // Orthographic: the pixel index is the offset from pixel (0, 0) along u and v.
    const Eigen::Vector3d rowU = m_UAxis / m_Detector.spacing[0];
    const Eigen::Vector3d rowV = m_VAxis / m_Detector.spacing[1];
    Matrix34d p;
    p.row(0) << rowU.transpose(), -rowU.dot(m_DetectorOrigin);
    p.row(1) << rowV.transpose(), -rowV.dot(m_DetectorOrigin);
    p.row(2) << 0, 0, 0, 1;
    return p;
  }
  // A point x is seen along the ray from the source S; with d = x − S, its depth is w = −n·d and the
  // ray meets the plane at h = S + (f / w)·d, f = n·(S − O). Then w·u·(h − O) = (f·u − (u·(S − O))·n)·d,
  // linear in x, and likewise for v: dividing by the spacing gives the pixel index.
  const Eigen::Vector3d n = DetectorNormal();
  const Eigen::Vector3d toSource = m_Source - m_DetectorOrigin;
  const double f = n.dot(toSource);
  const Eigen::Vector3d rowU = (f * m_UAxis - m_UAxis.dot(toSource) * n) / m_Detector.spacing[0];
  const Eigen::Vector3d rowV = (f * m_VAxis - m_VAxis.dot(toSource) * n) / m_Detector.spacing[1];
  Matrix34d p;
  p.row(0) << rowU.transpose(), -rowU.dot(m_Source);
  p.row(1) << rowV.transpose(), -rowV.dot(m_Source);
  p.row(2) << -n.transpose(), n.dot(m_Source);
  return p;
}

RtkParameters
ProjectionView::ToRtk() const
{
  if (m_Rtk)
  {
    return *m_Rtk;
  }
  Validate();
  const Eigen::Vector3d n = DetectorNormal();
  if (!(n.dot(m_Source - m_DetectorOrigin) > 0))
  {
    throw std::invalid_argument("view \"" + m_Name +
                                "\": u_axis × v_axis points away from the source, which RTK's geometry cannot express");
  }
  // RTK's rotated frame has its axes along u, v and the normal, so its world-to-frame rotation has
  // them as rows; AddProjection negates the angles it hands to the ZXY rotation.
  Eigen::Matrix3d worldToFrame;
  worldToFrame.row(0) = m_UAxis.transpose();
  worldToFrame.row(1) = m_VAxis.transpose();
  worldToFrame.row(2) = n.transpose();
  const Eigen::Vector3d zxy = ZxyAngles(worldToFrame);
  const Eigen::Vector3d sourceInFrame = worldToFrame * m_Source;
  // The pixel grid is centred on the detector-frame origin (see FromRtk).
  const Eigen::Vector3d centreInFrame = worldToFrame * DetectorCentre();

  RtkParameters p;
  p.inPlaneDeg = NormalisedDegrees(-Degrees(zxy[0]));
  p.outOfPlaneDeg = NormalisedDegrees(-Degrees(zxy[1]));
  p.gantryDeg = NormalisedDegrees(-Degrees(zxy[2]));
  p.sid = sourceInFrame[2];
  p.sdd = sourceInFrame[2] - centreInFrame[2];
  p.sourceOffset = sourceInFrame.head<2>();
  p.projOffset = centreInFrame.head<2>();
  return p;
}

std::optional<ViewProblem>
ProjectionView::FindProblem() const
{
  const auto problem = [](std::string field, std::string text) {
    return std::optional<ViewProblem>(ViewProblem { std::move(field), std::move(text) });
  };
  if (m_Detector.size[0] == 0 || m_Detector.size[1] == 0)
  {
    return problem("detector.size",
                   "expected positive sizes, got [" + std::to_string(m_Detector.size[0]) + ", " +
                     std::to_string(m_Detector.size[1]) + "]");
  }
  if (!(m_Detector.spacing[0] > 0) || !(m_Detector.spacing[1] > 0) || !m_Detector.spacing.allFinite())
  {
    return problem("detector.spacing",
                   "expected positive finite spacings, got [" + ExactNumberText(m_Detector.spacing[0]) + ", " +
                     ExactNumberText(m_Detector.spacing[1]) + "]");
  }
  const std::pair<const char *, const Eigen::Vector3d *> vectors[] = {
    { "source", &m_Source }, { "detector_origin", &m_DetectorOrigin }, { "u_axis", &m_UAxis }, { "v_axis", &m_VAxis }
  };
  for (const auto & [field, vector] : vectors)
  {
    if (!vector->allFinite())
    {
      return problem(field, "expected finite numbers, got " + Format(*vector));
    }
  }
  if (std::abs(m_UAxis.norm() - 1.0) > axisTolerance)
  {
    return problem("u_axis",
                   "expected a unit vector, got " + Format(m_UAxis) + " of length " + ExactNumberText(m_UAxis.norm()));
  }
  if (std::abs(m_VAxis.norm() - 1.0) > axisTolerance)
  {
    return problem("v_axis",
                   "expected a unit vector, got " + Format(m_VAxis) + " of length " + ExactNumberText(m_VAxis.norm()));
  }
  if (std::abs(m_UAxis.dot(m_VAxis)) > axisTolerance)
  {
    return problem("v_axis",
                   "expected a vector orthogonal to u_axis, got " + Format(m_VAxis) +
                     " (u·v = " + ExactNumberText(m_UAxis.dot(m_VAxis)) + ")");
  }
  const double distance = DetectorNormal().dot(m_Source - m_DetectorOrigin);
  if (!m_Parallel && std::abs(distance) <= planeTolerance)
  {
    return problem(
      "source", "lies on the detector plane (distance " + ExactNumberText(distance) + " mm), got " + Format(m_Source));
  }
  return std::nullopt;
}

void
ProjectionView::Validate() const
{
  if (const auto p = FindProblem())
  {
    throw std::invalid_argument("view \"" + m_Name + "\": " + p->field + ": " + p->problem);
  }
}

ProjectionGeometry::ProjectionGeometry(std::vector<ProjectionView> views)
{
  m_Views.reserve(views.size());
  for (ProjectionView & view : views)
  {
    AddView(std::move(view));
  }
}

void
ProjectionGeometry::AddView(ProjectionView view)
{
  if (!m_Views.empty())
  {
    const DetectorSpec & a = view.Detector();
    const DetectorSpec & b = m_Views.front().Detector();
    if (a.size != b.size || a.spacing != b.spacing)
    {
      throw std::invalid_argument("view " + std::to_string(m_Views.size()) +
                                  "'s detector differs from views[0]'s: all views must share one detector size and "
                                  "spacing to form one projection stack");
    }
  }
  m_Views.push_back(std::move(view));
}

const DetectorSpec &
ProjectionGeometry::Detector() const
{
  if (m_Views.empty())
  {
    throw std::logic_error("ProjectionGeometry::Detector: the geometry has no view");
  }
  return m_Views.front().Detector();
}

void
ProjectionGeometry::Validate() const
{
  for (std::size_t i = 0; i < m_Views.size(); ++i)
  {
    if (const auto p = m_Views[i].FindProblem())
    {
      throw std::invalid_argument("views[" + std::to_string(i) + "] (\"" + m_Views[i].Name() + "\"): " + p->field +
                                  ": " + p->problem);
    }
  }
}

bool
ProjectionGeometry::HasParallelViews() const
{
  for (const ProjectionView & view : m_Views)
  {
    if (view.IsParallel())
    {
      return true;
    }
  }
  return false;
}

void
ProjectionGeometry::RefusePointSourceOnly(const std::string & who) const
{
  for (std::size_t i = 0; i < m_Views.size(); ++i)
  {
    if (m_Views[i].IsParallel())
    {
      throw std::invalid_argument("views[" + std::to_string(i) + "] (\"" + m_Views[i].Name() +
                                  "\"): parallel-beam geometry (RTK's sdd = 0): " + who +
                                  " needs a point source; only the exact projector renders parallel beams");
    }
  }
}

std::string
DefaultViewName(std::size_t index)
{
  char name[32];
  std::snprintf(name, sizeof name, "view-%03zu", index);
  return name;
}

std::string
CArmViewName(const CArmAngles & angles)
{
  char name[64];
  std::snprintf(name,
                sizeof(name),
                "%s%.0f_%s%.0f",
                angles.primaryDeg >= 0 ? "LAO" : "RAO",
                std::abs(angles.primaryDeg),
                angles.secondaryDeg >= 0 ? "CRA" : "CAU",
                std::abs(angles.secondaryDeg));
  return name;
}

Matrix34d
RtkProjectionMatrix(const RtkParameters & parameters)
{
  const RtkParameters & p = parameters;
  if (p.sdd == 0)
  {
    // RTK's parallel magnification keeps the frame's x and y; the source offset cancels between its
    // translations, leaving the projection offset.
    Matrix34d parallel;
    const Eigen::Matrix3d m = RtkWorldToFrame(p);
    parallel << m.row(0), -p.projOffset[0], m.row(1), -p.projOffset[1], 0, 0, 0, 1;
    return parallel;
  }
  // rtk::ThreeDCircularProjectionGeometry composes projection-offset translation · magnification ·
  // source-offset translation · rotation; multiplied out that is K·[M | −s] with s the source in the
  // rotated frame and K the intrinsic matrix below.
  const Eigen::Matrix3d m = RtkWorldToFrame(p);
  const Eigen::Vector3d sourceInFrame(p.sourceOffset[0], p.sourceOffset[1], p.sid);
  Eigen::Matrix3d k;
  k << -p.sdd, 0, p.sourceOffset[0] - p.projOffset[0], //
    0, -p.sdd, p.sourceOffset[1] - p.projOffset[1],    //
    0, 0, 1;
  Matrix34d extrinsic;
  extrinsic << m, -sourceInFrame;
  return k * extrinsic;
}

} // namespace vdrr
