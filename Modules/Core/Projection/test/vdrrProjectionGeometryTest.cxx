#include "vdrrProjectionGeometry.h"

#include "vdrrEigen.h"
#include "vdrrInputError.h"
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace
{

using Eigen::Vector3d;
using vdrr::CArmAngles;
using vdrr::DetectorSpec;
using vdrr::ProjectionGeometry;
using vdrr::ProjectionView;
using vdrr::RtkParameters;

constexpr double pi = 3.14159265358979323846;
constexpr double sid = 1200;
constexpr double sod = 800;

::testing::AssertionResult
Near(const Eigen::Ref<const Eigen::MatrixXd> & actual,
     const Eigen::Ref<const Eigen::MatrixXd> & expected,
     double tolerance)
{
  const double error = (actual - expected).cwiseAbs().maxCoeff();
  if (error <= tolerance)
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "max |difference| " << error << " > " << tolerance << "\nactual\n"
                                       << actual << "\nexpected\n"
                                       << expected;
}

DetectorSpec
Detector(unsigned nu, unsigned nv, double su, double sv)
{
  DetectorSpec d;
  d.size = { { nu, nv } };
  d.spacing = { su, sv };
  return d;
}

ProjectionView
CArm(double primary, double secondary, const DetectorSpec & detector = Detector(640, 480, 0.3, 0.25))
{
  return ProjectionView::FromCArm("carm", CArmAngles { primary, secondary, sid, sod }, detector);
}

// Rotations written out as ITK's Euler3DTransform defines them, independently of the library.
Eigen::Matrix3d
ItkRx(double a)
{
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}
Eigen::Matrix3d
ItkRy(double a)
{
  Eigen::Matrix3d m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
Eigen::Matrix3d
ItkRz(double a)
{
  Eigen::Matrix3d m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}

double
Radians(double degrees)
{
  return degrees * pi / 180;
}

/** A random view whose u × v points towards the source, with its pixel grid anywhere on the plane. */
ProjectionView
RandomView(std::mt19937 & random, const DetectorSpec & detector)
{
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> position(-500, 500);
  std::uniform_real_distribution<double> distance(100, 2000);
  const Eigen::Quaterniond q(normal(random), normal(random), normal(random), normal(random));
  const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
  const Vector3d u = r.col(0);
  const Vector3d v = r.col(1);
  const Vector3d source(position(random), position(random), position(random));
  const Vector3d origin = source - distance(random) * u.cross(v) + position(random) * u + position(random) * v;
  return ProjectionView::FromExplicit("random", source, origin, u, v, detector);
}

/** Where the ray from the source through x meets the detector, as a continuous pixel index. */
Eigen::Vector2d
RayPlaneIndex(const ProjectionView & view, const Vector3d & x)
{
  const Vector3d n = view.DetectorNormal();
  const Vector3d d = x - view.Source();
  const double t = n.dot(view.DetectorOrigin() - view.Source()) / n.dot(d);
  const Vector3d h = view.Source() + t * d - view.DetectorOrigin();
  return { h.dot(view.UAxis()) / view.Detector().spacing[0], h.dot(view.VAxis()) / view.Detector().spacing[1] };
}

Eigen::Vector2d
Project(const vdrr::Matrix34d & p, const Vector3d & x)
{
  const Vector3d h = p * x.homogeneous();
  return h.hnormalized();
}

void
ExpectSameGeometry(const ProjectionView & actual, const ProjectionView & expected, double tolerance)
{
  EXPECT_TRUE(Near(actual.Source(), expected.Source(), tolerance));
  EXPECT_TRUE(Near(actual.DetectorOrigin(), expected.DetectorOrigin(), tolerance));
  EXPECT_TRUE(Near(actual.UAxis(), expected.UAxis(), tolerance));
  EXPECT_TRUE(Near(actual.VAxis(), expected.VAxis(), tolerance));
}

// ---------------------------------------------------------------------------------------------
// C-arm convention (Documentation/Conventions.md "C-arm angles"): pinned so that nobody's sign convention drifts.

TEST(CArmConvention, PosteriorAnterior)
{
  const ProjectionView view = CArm(0, 0);
  EXPECT_TRUE(Near(view.Source(), Vector3d(0, sod, 0), 1e-12));
  EXPECT_TRUE(Near(view.DetectorCentre(), Vector3d(0, sod - sid, 0), 1e-12));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(1, 0, 0), 1e-15));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(0, 0, -1), 1e-15));
  EXPECT_TRUE(Near(view.DetectorNormal(), Vector3d(0, 1, 0), 1e-15));
  EXPECT_EQ(view.GetSpecification(), ProjectionView::Specification::CArm);
  ASSERT_TRUE(view.CArm().has_value());
  EXPECT_EQ(view.CArm()->sid, sid);
}

TEST(CArmConvention, Lao90PutsTheDetectorOnThePatientsLeft)
{
  const ProjectionView view = CArm(90, 0);
  EXPECT_TRUE(Near(view.Source(), Vector3d(-sod, 0, 0), 1e-9));
  EXPECT_TRUE(Near(view.DetectorCentre(), Vector3d(sid - sod, 0, 0), 1e-9));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(0, 0, -1), 1e-12));
}

TEST(CArmConvention, Rao90PutsTheDetectorOnThePatientsRight)
{
  const ProjectionView view = CArm(-90, 0);
  EXPECT_TRUE(Near(view.Source(), Vector3d(sod, 0, 0), 1e-9));
  EXPECT_TRUE(Near(view.DetectorCentre(), Vector3d(sod - sid, 0, 0), 1e-9));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(0, -1, 0), 1e-12));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(0, 0, -1), 1e-12));
}

TEST(CArmConvention, Cranial90PutsTheDetectorTowardsTheHead)
{
  const ProjectionView view = CArm(0, 90);
  EXPECT_TRUE(Near(view.Source(), Vector3d(0, 0, -sod), 1e-9));
  EXPECT_TRUE(Near(view.DetectorCentre(), Vector3d(0, 0, sid - sod), 1e-9));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(0, -1, 0), 1e-12));
}

TEST(CArmConvention, Caudal90PutsTheDetectorTowardsTheFeet)
{
  const ProjectionView view = CArm(0, -90);
  EXPECT_TRUE(Near(view.Source(), Vector3d(0, 0, sod), 1e-9));
  EXPECT_TRUE(Near(view.DetectorCentre(), Vector3d(0, 0, sod - sid), 1e-9));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(0, 1, 0), 1e-12));
}

TEST(CArmConvention, ObliqueViewIsARigidCArm)
{
  const ProjectionView view = CArm(30, 20);
  const Vector3d s = view.Source();
  const Vector3d c = view.DetectorCentre();
  const Vector3d n = view.DetectorNormal();
  // Source, isocentre and detector centre on one line, the central ray along the normal.
  EXPECT_NEAR(s.cross(c).norm(), 0, 1e-9);
  EXPECT_TRUE(Near((s - c).normalized(), n, 1e-12));
  EXPECT_NEAR(s.norm(), sod, 1e-9);
  EXPECT_NEAR((s - c).norm(), sid, 1e-9);
  EXPECT_NEAR(view.SourceToDetectorDistance(), sid, 1e-9);
  EXPECT_NEAR(view.UAxis().norm(), 1, 1e-12);
  EXPECT_NEAR(view.VAxis().norm(), 1, 1e-12);
  EXPECT_NEAR(view.UAxis().dot(view.VAxis()), 0, 1e-12);
  EXPECT_NEAR(view.UAxis().dot(n), 0, 1e-12);
  EXPECT_NEAR(view.VAxis().dot(n), 0, 1e-12);
  EXPECT_GT(view.UAxis().cross(view.VAxis()).dot(s - c), 0);
  // LAO takes the detector to the left (+x), cranial towards the head (+z).
  EXPECT_GT(c.x(), 0);
  EXPECT_GT(c.z(), 0);
  EXPECT_NEAR(std::asin(c.normalized().z()), Radians(20), 1e-12);
  // The secondary turns about the rotated horizontal axis of the detector, which it leaves alone.
  EXPECT_TRUE(Near(view.UAxis(), CArm(30, 0).UAxis(), 1e-12));
  EXPECT_TRUE(Near(view.UAxis(), ItkRz(Radians(30)) * Vector3d::UnitX(), 1e-12));
}

TEST(CArmConvention, DetectorOriginIsTheCentreOfPixelZero)
{
  const DetectorSpec detector = Detector(640, 480, 0.3, 0.25);
  const ProjectionView view = CArm(-25, 35, detector);
  const Vector3d expected =
    view.DetectorCentre() - (639.0 / 2) * 0.3 * view.UAxis() - (479.0 / 2) * 0.25 * view.VAxis();
  EXPECT_TRUE(Near(view.DetectorOrigin(), expected, 1e-12));
  EXPECT_TRUE(Near(view.PixelCentre(0, 0), view.DetectorOrigin(), 0));
  EXPECT_TRUE(Near(view.PixelCentre(319.5, 239.5), view.DetectorCentre(), 1e-12));
  EXPECT_TRUE(Near(view.PixelCentre(2, 3), view.DetectorOrigin() + 0.6 * view.UAxis() + 0.75 * view.VAxis(), 1e-12));
  // The central ray goes through the isocentre to the middle of the grid.
  EXPECT_NEAR(view.Source().cross(view.DetectorCentre()).norm(), 0, 1e-9);
}

TEST(CArmConvention, RejectsImpossibleDistances)
{
  const DetectorSpec detector;
  EXPECT_THROW(ProjectionView::FromCArm("a", CArmAngles { 0, 0, 800, 800 }, detector), vdrr::InputError);
  EXPECT_THROW(ProjectionView::FromCArm("a", CArmAngles { 0, 0, 800, 1000 }, detector), vdrr::InputError);
  EXPECT_THROW(ProjectionView::FromCArm("a", CArmAngles { 0, 0, 1200, 0 }, detector), vdrr::InputError);
  EXPECT_THROW(ProjectionView::FromCArm("a", CArmAngles { 0, 0, -100, -300 }, detector), vdrr::InputError);
  EXPECT_THROW(ProjectionView::FromCArm("a", CArmAngles { std::nan(""), 0, 1200, 800 }, detector), vdrr::InputError);
  try
  {
    ProjectionView::FromCArm("a", CArmAngles { 0, 0, 700, 800 }, detector);
    FAIL() << "no exception";
  }
  catch (const vdrr::InputError & e)
  {
    EXPECT_NE(std::string(e.what()).find("sid"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// RTK's nine parameters (rtk::ThreeDCircularProjectionGeometry).

TEST(RtkConvention, ZeroAnglesPutTheSourceOnPlusZ)
{
  RtkParameters p;
  p.sid = 1000;
  p.sdd = 1536;
  p.sourceOffset = { 3, -4 };
  p.projOffset = { -7, 11 };
  const DetectorSpec detector = Detector(100, 80, 0.5, 0.4);
  const ProjectionView view = ProjectionView::FromRtk("rtk", p, detector);
  EXPECT_TRUE(Near(view.Source(), Vector3d(3, -4, 1000), 1e-12));
  EXPECT_TRUE(Near(view.DetectorCentre(), Vector3d(-7, 11, 1000 - 1536), 1e-12));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(1, 0, 0), 0));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(0, 1, 0), 0));
  EXPECT_TRUE(Near(view.DetectorOrigin(), Vector3d(-7 - 49.5 * 0.5, 11 - 39.5 * 0.4, -536), 1e-12));
  EXPECT_NEAR(view.SourceToDetectorDistance(), 1536, 1e-12);
  EXPECT_EQ(view.GetSpecification(), ProjectionView::Specification::Rtk);
}

TEST(RtkConvention, EachAngleTurnsAboutItsAxis)
{
  const DetectorSpec detector;
  RtkParameters gantry;
  gantry.gantryDeg = 90;
  ProjectionView view = ProjectionView::FromRtk("g", gantry, detector);
  EXPECT_TRUE(Near(view.Source(), Vector3d(gantry.sid, 0, 0), 1e-9));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(0, 0, -1), 1e-12));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(0, 1, 0), 1e-12));

  RtkParameters outOfPlane;
  outOfPlane.outOfPlaneDeg = 90;
  view = ProjectionView::FromRtk("o", outOfPlane, detector);
  EXPECT_TRUE(Near(view.Source(), Vector3d(0, -outOfPlane.sid, 0), 1e-9));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(1, 0, 0), 1e-12));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(0, 0, 1), 1e-12));

  RtkParameters inPlane;
  inPlane.inPlaneDeg = 90;
  view = ProjectionView::FromRtk("i", inPlane, detector);
  EXPECT_TRUE(Near(view.Source(), Vector3d(0, 0, inPlane.sid), 1e-9));
  EXPECT_TRUE(Near(view.UAxis(), Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(Near(view.VAxis(), Vector3d(-1, 0, 0), 1e-12));
}

TEST(RtkConvention, RotationOrderIsRtksZxy)
{
  // RTK rotates world points into its frame with Euler ZXY of the negated angles, Rz(−i)·Rx(−o)·Ry(−g);
  // the frame's axes in world coordinates are therefore the columns of its transpose.
  RtkParameters p;
  p.sid = 900;
  p.sdd = 1400;
  p.gantryDeg = 37;
  p.outOfPlaneDeg = -12;
  p.inPlaneDeg = 5.5;
  p.sourceOffset = { 8, -3 };
  p.projOffset = { -20, 14 };
  const DetectorSpec detector = Detector(32, 24, 1.0, 1.5);
  const ProjectionView view = ProjectionView::FromRtk("zxy", p, detector);
  const Eigen::Matrix3d worldToFrame =
    ItkRz(-Radians(p.inPlaneDeg)) * ItkRx(-Radians(p.outOfPlaneDeg)) * ItkRy(-Radians(p.gantryDeg));
  const Eigen::Matrix3d toWorld = worldToFrame.transpose();
  EXPECT_TRUE(Near(view.Source(), toWorld * Vector3d(8, -3, 900), 1e-9));
  EXPECT_TRUE(Near(view.DetectorCentre(), toWorld * Vector3d(-20, 14, 900 - 1400), 1e-9));
  EXPECT_TRUE(Near(view.UAxis(), toWorld.col(0), 1e-12));
  EXPECT_TRUE(Near(view.VAxis(), toWorld.col(1), 1e-12));
}

TEST(RtkConvention, RejectsNegativeDistancesAndNonFiniteParameters)
{
  const DetectorSpec detector;
  RtkParameters p;
  p.sdd = -10;
  EXPECT_THROW(ProjectionView::FromRtk("p", p, detector), vdrr::InputError);
  p.sdd = 1000;
  p.projOffset[1] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ProjectionView::FromRtk("p", p, detector), vdrr::InputError);
}

TEST(RtkProjectionMatrix, AtGantryZero)
{
  RtkParameters p;
  p.sid = 1000;
  p.sdd = 1536;
  vdrr::Matrix34d expected;
  expected << -1536, 0, 0, 0, //
    0, -1536, 0, 0,           //
    0, 0, 1, -1000;
  EXPECT_TRUE(Near(vdrr::RtkProjectionMatrix(p), expected, 0));
}

/** RTK parameters drawn as RTK's users meet them: any gantry angle, tilts within ±45°, offsets
 * within ±40 mm; `parallel` gives sdd = 0, else about 1300 mm. The draws are in a fixed order, so a
 * seed gives the same parameters as it did before the helper was shared. */
RtkParameters
RandomRtkParameters(std::mt19937 & random, bool parallel)
{
  std::uniform_real_distribution<double> angle(-180, 180);
  std::uniform_real_distribution<double> offset(-40, 40);
  RtkParameters p;
  p.sid = 700 + offset(random);
  p.sdd = parallel ? 0 : 1300 + offset(random);
  p.gantryDeg = angle(random);
  p.outOfPlaneDeg = angle(random) / 4;
  p.inPlaneDeg = angle(random) / 4;
  p.sourceOffset = { offset(random), offset(random) };
  p.projOffset = { offset(random), offset(random) };
  return p;
}

TEST(RtkProjectionMatrix, GivesDetectorMillimetresAboutTheGridCentre)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> point(-100, 100);
  const DetectorSpec detector = Detector(300, 200, 0.7, 0.9);
  for (int trial = 0; trial < 50; ++trial)
  {
    const RtkParameters p = RandomRtkParameters(random, false);
    const ProjectionView view = ProjectionView::FromRtk("m", p, detector);
    const vdrr::Matrix34d rtk = vdrr::RtkProjectionMatrix(p);
    for (int k = 0; k < 10; ++k)
    {
      const Vector3d x(point(random), point(random), point(random));
      const Eigen::Vector2d mm = Project(rtk, x);
      const Eigen::Vector2d index = RayPlaneIndex(view, x);
      EXPECT_NEAR(mm[0], (index[0] - 149.5) * 0.7, 1e-8);
      EXPECT_NEAR(mm[1], (index[1] - 99.5) * 0.9, 1e-8);
      // RTK's homogeneous coordinate is negative in front of the source.
      EXPECT_LT((rtk * x.homogeneous())[2], 0);
    }
  }
}

// RTK's parallel geometry (sdd = 0): rays along the frame's −z, the pixel grid centred on the
// projection offset, the source offset of no account; RTK's affine matrix gives detector mm about
// the grid centre, and the view's own matrix the pixel index of the orthographic projection.
TEST(RtkProjectionMatrix, ParallelGeometryIsOrthographic)
{
  std::mt19937 random(11);
  std::uniform_real_distribution<double> point(-100, 100);
  const DetectorSpec detector = Detector(300, 200, 0.7, 0.9);
  for (int trial = 0; trial < 50; ++trial)
  {
    const RtkParameters p = RandomRtkParameters(random, true);
    const ProjectionView view = ProjectionView::FromRtk("m", p, detector);
    ASSERT_TRUE(view.IsParallel());
    view.Validate();
    EXPECT_THROW(view.Source(), std::logic_error);
    EXPECT_LE((view.RayDirection() + view.DetectorNormal()).norm(), 1e-15);
    const vdrr::Matrix34d rtk = vdrr::RtkProjectionMatrix(p);
    const vdrr::Matrix34d own = view.ProjectionMatrix();
    EXPECT_EQ(rtk.row(2), Eigen::RowVector4d(0, 0, 0, 1));
    EXPECT_EQ(own.row(2), Eigen::RowVector4d(0, 0, 0, 1));
    RtkParameters moved = p;
    moved.sourceOffset = { 0, 0 };
    EXPECT_LE((vdrr::RtkProjectionMatrix(moved) - rtk).cwiseAbs().maxCoeff(), 1e-12);
    for (int k = 0; k < 10; ++k)
    {
      const Vector3d x(point(random), point(random), point(random));
      const Eigen::Vector2d mm = Project(rtk, x);
      const Eigen::Vector2d index = Project(own, x);
      EXPECT_NEAR(mm[0], (index[0] - 149.5) * 0.7, 1e-8);
      EXPECT_NEAR(mm[1], (index[1] - 99.5) * 0.9, 1e-8);
      // x lies on the ray through its pixel.
      const Vector3d toPixel = view.PixelCentre(index[0], index[1]) - x;
      EXPECT_LE(toPixel.cross(view.RayDirection()).norm(), 1e-9);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Projection matrix.

TEST(ProjectionMatrix, PointsAlongARayProjectToTheirPixel)
{
  std::mt19937 random(1);
  const DetectorSpec detector = Detector(256, 192, 0.4, 0.6);
  const ProjectionView views[] = { CArm(0, 0, detector),
                                   CArm(30, 20, detector),
                                   CArm(-110, -40, detector),
                                   RandomView(random, detector),
                                   RandomView(random, detector) };
  for (const ProjectionView & view : views)
  {
    const vdrr::Matrix34d p = view.ProjectionMatrix();
    for (const auto & [i, j] : { std::pair { 0.0, 0.0 }, { 255.0, 191.0 }, { 17.25, 150.5 }, { -30.0, 400.0 } })
    {
      const Vector3d pixel = view.PixelCentre(i, j);
      for (const double t : { 0.05, 0.3, 0.7, 1.0, 1.6 })
      {
        const Vector3d x = view.Source() + t * (pixel - view.Source());
        const Vector3d h = p * x.homogeneous();
        EXPECT_NEAR(h[0] / h[2], i, 1e-9);
        EXPECT_NEAR(h[1] / h[2], j, 1e-9);
        // The third component is the depth from the source in mm.
        EXPECT_NEAR(h[2], t * view.SourceToDetectorDistance(), 1e-9);
      }
    }
  }
}

TEST(ProjectionMatrix, EqualsRayPlaneIntersection)
{
  std::mt19937 random(2);
  std::uniform_real_distribution<double> point(-150, 150);
  const DetectorSpec detector = Detector(512, 512, 0.3, 0.3);
  for (int trial = 0; trial < 100; ++trial)
  {
    const ProjectionView view =
      trial % 2 ? RandomView(random, detector) : CArm(point(random), point(random) / 2, detector);
    const vdrr::Matrix34d p = view.ProjectionMatrix();
    for (int k = 0; k < 10; ++k)
    {
      const Vector3d x(point(random), point(random), point(random));
      EXPECT_TRUE(Near(Project(p, x), RayPlaneIndex(view, x), 1e-7));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// ToRtk.

TEST(ToRtk, InvertsFromRtkForRandomViews)
{
  std::mt19937 random(3);
  const DetectorSpec detector = Detector(400, 300, 0.25, 0.35);
  for (int trial = 0; trial < 2000; ++trial)
  {
    const ProjectionView view = RandomView(random, detector);
    const RtkParameters p = view.ToRtk();
    for (const double a : { p.gantryDeg, p.outOfPlaneDeg, p.inPlaneDeg })
    {
      EXPECT_GE(a, 0);
      EXPECT_LT(a, 360);
    }
    EXPECT_GT(p.sdd, 0);
    ExpectSameGeometry(ProjectionView::FromRtk("back", p, detector), view, 1e-9);
  }
}

TEST(ToRtk, InvertsFromRtkForCArmViews)
{
  const DetectorSpec detector = Detector(1024, 768, 0.2, 0.2);
  // PA and AP put RTK's out-of-plane angle at ±90°, its gimbal lock.
  for (const double primary : { -180.0, -135.0, -90.0, -30.0, 0.0, 1e-9, 30.0, 45.0, 90.0, 179.0 })
  {
    for (const double secondary : { -90.0, -45.0, -20.0, -1e-10, 0.0, 20.0, 60.0, 90.0 })
    {
      const ProjectionView view = CArm(primary, secondary, detector);
      const RtkParameters p = view.ToRtk();
      ExpectSameGeometry(ProjectionView::FromRtk("back", p, detector), view, 1e-9);
      // A C-arm's central ray goes through the isocentre, perpendicular to the detector.
      EXPECT_NEAR(p.sid, sod, 1e-9);
      EXPECT_NEAR(p.sdd, sid, 1e-9);
      EXPECT_NEAR(p.sourceOffset.norm(), 0, 1e-9);
      EXPECT_NEAR(p.projOffset.norm(), 0, 1e-9);
    }
  }
}

TEST(ToRtk, GivesRtkViewsTheirParametersBack)
{
  RtkParameters p;
  p.gantryDeg = -30;
  p.outOfPlaneDeg = 400;
  p.projOffset = { 1, 2 };
  const RtkParameters back = ProjectionView::FromRtk("r", p, DetectorSpec()).ToRtk();
  EXPECT_EQ(back.gantryDeg, -30);
  EXPECT_EQ(back.outOfPlaneDeg, 400);
  EXPECT_EQ(back.projOffset, p.projOffset);
}

TEST(ToRtk, RefusesADetectorFacingAwayFromTheSource)
{
  const ProjectionView pa = CArm(0, 0);
  const ProjectionView flipped =
    ProjectionView::FromExplicit("flipped", pa.Source(), pa.DetectorOrigin(), pa.VAxis(), pa.UAxis(), pa.Detector());
  EXPECT_NO_THROW(flipped.Validate());
  EXPECT_THROW(flipped.ToRtk(), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Validation.

std::string
ValidationMessage(const ProjectionView & view)
{
  try
  {
    view.Validate();
  }
  catch (const std::invalid_argument & e)
  {
    return e.what();
  }
  return "";
}

TEST(Validate, AcceptsGoodViews)
{
  std::mt19937 random(4);
  EXPECT_NO_THROW(CArm(10, 20).Validate());
  EXPECT_NO_THROW(RandomView(random, DetectorSpec()).Validate());
  EXPECT_NO_THROW(ProjectionView::FromRtk("r", RtkParameters(), DetectorSpec()).Validate());
}

TEST(Validate, NamesTheViewAndTheField)
{
  const DetectorSpec good;
  const Vector3d s(0, 800, 0);
  const Vector3d o(-100, -400, 100);
  const Vector3d u = Vector3d::UnitX();
  const Vector3d v = -Vector3d::UnitZ();
  struct Case
  {
    ProjectionView view;
    std::string field;
  };
  DetectorSpec noColumns = good;
  noColumns.size[0] = 0;
  DetectorSpec negativeSpacing = good;
  negativeSpacing.spacing[1] = -0.2;
  const Case cases[] = {
    { ProjectionView::FromExplicit("LAO30", s, o, 1.1 * u, v, good), "u_axis" },
    { ProjectionView::FromExplicit("LAO30", s, o, u, 0.5 * v, good), "v_axis" },
    { ProjectionView::FromExplicit("LAO30", s, o, u, (v + 0.01 * u).normalized(), good), "v_axis" },
    { ProjectionView::FromExplicit("LAO30", Vector3d(5, -400, 7), o, u, v, good), "source" },
    { ProjectionView::FromExplicit("LAO30", Vector3d(0, std::nan(""), 0), o, u, v, good), "source" },
    { ProjectionView::FromExplicit("LAO30", s, Vector3d(0, INFINITY, 0), u, v, good), "detector_origin" },
    { ProjectionView::FromExplicit("LAO30", s, o, u, v, noColumns), "detector.size" },
    { ProjectionView::FromExplicit("LAO30", s, o, u, v, negativeSpacing), "detector.spacing" },
  };
  for (const Case & c : cases)
  {
    const std::string message = ValidationMessage(c.view);
    EXPECT_NE(message.find("\"LAO30\""), std::string::npos) << message;
    EXPECT_NE(message.find(c.field + ":"), std::string::npos) << message;
    ASSERT_TRUE(c.view.FindProblem().has_value());
    EXPECT_EQ(c.view.FindProblem()->field, c.field);
  }
  EXPECT_NE(ValidationMessage(cases[3].view).find("detector plane"), std::string::npos);
}

TEST(Validate, GeometryNamesTheViewByIndex)
{
  ProjectionGeometry geometry;
  geometry.AddView(CArm(0, 0));
  const ProjectionView pa = CArm(0, 0);
  geometry.AddView(ProjectionView::FromExplicit(
    "LAO30", pa.DetectorCentre(), pa.DetectorOrigin(), pa.UAxis(), pa.VAxis(), pa.Detector()));
  try
  {
    geometry.Validate();
    FAIL() << "no exception";
  }
  catch (const std::invalid_argument & e)
  {
    EXPECT_EQ(std::string(e.what()).rfind("views[1] (\"LAO30\"): source: lies on the detector plane", 0), 0u)
      << e.what();
  }
}

TEST(ProjectionGeometry, OneDetectorForEveryView)
{
  ProjectionGeometry geometry;
  EXPECT_THROW(geometry.Detector(), std::logic_error);
  geometry.AddView(CArm(0, 0, Detector(10, 20, 0.5, 0.5)));
  geometry.AddView(CArm(30, 0, Detector(10, 20, 0.5, 0.5)));
  EXPECT_EQ(geometry.NumberOfViews(), 2u);
  EXPECT_EQ(geometry.Detector().size, (std::array<unsigned, 2> { { 10, 20 } }));
  try
  {
    geometry.AddView(CArm(60, 0, Detector(10, 20, 0.5, 0.6)));
    FAIL() << "no exception";
  }
  catch (const std::invalid_argument & e)
  {
    EXPECT_STREQ(e.what(),
                 "view 2's detector differs from views[0]'s: all views must share one detector size and spacing to "
                 "form one projection stack");
  }
  EXPECT_EQ(geometry.NumberOfViews(), 2u);
  EXPECT_THROW(ProjectionGeometry({ CArm(0, 0, Detector(10, 20, 0.5, 0.5)), CArm(0, 0, Detector(11, 20, 0.5, 0.5)) }),
               std::invalid_argument);
}

} // namespace

TEST(CArmViewName, NamesTheClinicalAnglesInWholeDegrees)
{
  EXPECT_EQ(vdrr::CArmViewName(vdrr::CArmAngles { 30.2, 19.6, 1000, 750 }), "LAO30_CRA20");
  EXPECT_EQ(vdrr::CArmViewName(vdrr::CArmAngles { -27.7, -18.1, 1009, 720 }), "RAO28_CAU18");
  EXPECT_EQ(vdrr::CArmViewName(vdrr::CArmAngles { 0, 0, 1200, 800 }), "LAO0_CRA0");
}
