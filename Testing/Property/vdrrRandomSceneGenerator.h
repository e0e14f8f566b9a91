#ifndef vdrrRandomSceneGenerator_h
#define vdrrRandomSceneGenerator_h

// Random but valid scenes and views for the property-based tests (issue 5, criterion 4).
//
// Every case is generated from its own std::mt19937_64 seeded with (suite seed, case index), so a
// failing case is reproduced from the two numbers alone, whatever ran before it.
#include "vdrrGeneralizedCylinder.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjector.h"
#include "vdrrScene.h"

#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace vdrr::property
{

/** One generated case: the scene, how it is sliced, the views, and the exact projector's rays per pixel. */
struct RandomCase
{
  Scene scene;
  SceneGeometryOptions options;
  ProjectionGeometry geometry;
  unsigned supersampling = 1;
};

class RandomCaseGenerator
{
public:
  /** Detectors get between minimumPixels and maximumPixels columns and rows. */
  RandomCaseGenerator(std::uint64_t seed, std::uint64_t index, int minimumPixels = 8, int maximumPixels = 24)
    : m_MinimumPixels(minimumPixels)
    , m_MaximumPixels(maximumPixels)
  {
    std::seed_seq sequence { static_cast<std::uint32_t>(seed),
                             static_cast<std::uint32_t>(seed >> 32),
                             static_cast<std::uint32_t>(index),
                             static_cast<std::uint32_t>(index >> 32) };
    m_Random.seed(sequence);
  }

  RandomCase Generate()
  {
    RandomCase c;
    const double sectionLengths[] = { 0.25, 0.5, 0.5, 1.0 };
    c.options.sectionLength = sectionLengths[Integer(0, 3)];
    m_Centre = Eigen::Vector3d(Uniform(-10, 10), Uniform(-10, 10), Uniform(-10, 10));
    m_Extent = Uniform(5, 40);
    const int objects = Integer(1, 3);
    for (int o = 0; o < objects; ++o)
    {
      c.scene.objects.push_back(MakeObject(o, c.options.sectionLength));
    }
    c.geometry = MakeGeometry();
    c.supersampling = Chance(0.15) ? 2 : 1;
    return c;
  }

  std::mt19937_64 & Engine() { return m_Random; }

private:
  double Uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(m_Random); }
  int Integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(m_Random); }
  bool Chance(double p) { return Uniform(0, 1) < p; }
  Eigen::Vector3d UnitVector()
  {
    std::normal_distribution<double> g;
    Eigen::Vector3d v;
    do
    {
      v = Eigen::Vector3d(g(m_Random), g(m_Random), g(m_Random));
    } while (v.norm() < 1e-3);
    return v.normalized();
  }
  /** A unit vector within `maxAngle` radians of the unit vector `d`. */
  Eigen::Vector3d Deviate(const Eigen::Vector3d & d, double maxAngle)
  {
    Eigen::Vector3d p = UnitVector();
    p = (p - p.dot(d) * d);
    if (p.norm() < 1e-6)
    {
      return d;
    }
    p.normalize();
    const double angle = Uniform(0, maxAngle);
    return (std::cos(angle) * d + std::sin(angle) * p).normalized();
  }
  double Mu() { return Chance(0.1) ? 0.0 : Uniform(0, 0.08); }

  RadiusProfile MakeRadius()
  {
    const ProfileParameter along = Chance(0.5) ? ProfileParameter::Distance : ProfileParameter::Parameter;
    const double r = Uniform(0.2, 4.0);
    switch (Integer(0, 2))
    {
      case 0:
        return RadiusProfile({ { 0.0, r }, { 1.0, r } }, along);
      case 1:
        return RadiusProfile({ { 0.0, r }, { 1.0, r * Uniform(0.3, 1.0) } }, along);
      default:
      {
        // A few knots at increasing s, not necessarily at the ends (constant beyond them).
        const int knots = Integer(3, 5);
        std::vector<double> s;
        for (int k = 0; k < knots; ++k)
        {
          s.push_back(Uniform(0, 1));
        }
        std::sort(s.begin(), s.end());
        std::vector<std::pair<double, double>> profile;
        for (double si : s)
        {
          // Knots closer than this make a radius step that no section could bound.
          if (profile.empty() || si > profile.back().first + 0.02)
          {
            profile.emplace_back(si, Uniform(0.3, r + 0.3));
          }
        }
        return RadiusProfile(profile, along);
      }
    }
  }

  CylinderSpec MakeCylinder(const std::string & name, double sectionLength, bool muRequired)
  {
    CylinderSpec c;
    c.name = name;
    if (muRequired || Chance(0.5))
    {
      c.mu = Mu();
    }
    const Eigen::Vector3d start =
      m_Centre + 0.5 * m_Extent * Eigen::Vector3d(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1));
    const Eigen::Vector3d direction = UnitVector();
    // Curves that bend but stay valid: no piece shorter than a few sections, end tangents within
    // ~57° of the chord (centreline turns within ~63° per point), so that no section bends by 90°.
    // What the geometry still refuses are the rare sections whose steep taper and tilt leave the end
    // face unbounded (FaceExtent in vdrrSection.cxx): genuine, and counted by the test.
    const double minimumLength = std::max(1.5, 4 * sectionLength);
    if (Chance(0.5))
    {
      c.trajectory.type = TrajectorySpec::Type::Hermite;
      const double length = Uniform(minimumLength, minimumLength + m_Extent);
      c.trajectory.p0 = start;
      c.trajectory.p1 = start + length * direction;
      c.trajectory.t0 = length * Uniform(0.3, 2.0) * Deviate(direction, 1.0);
      c.trajectory.t1 = length * Uniform(0.3, 2.0) * Deviate(direction, 1.0);
    }
    else
    {
      c.trajectory.type = TrajectorySpec::Type::Centreline;
      const int points = Integer(2, 8);
      Eigen::Vector3d p = start;
      Eigen::Vector3d d = direction;
      c.trajectory.points.push_back(p);
      for (int k = 1; k < points; ++k)
      {
        d = Deviate(d, 1.1);
        p += Uniform(minimumLength / 2, minimumLength / 2 + m_Extent / 3) * d;
        c.trajectory.points.push_back(p);
      }
      if (Chance(0.3))
      {
        for (int k = 0; k < points; ++k)
        {
          c.trajectory.pointRadii.push_back(Uniform(0.3, 2.5));
        }
        c.radiusFromPoints = true;
      }
    }
    if (!c.radiusFromPoints)
    {
      c.radius = MakeRadius();
    }
    if (Chance(0.4))
    {
      c.section.shape = CrossSectionSpec::Shape::Ellipse;
      c.section.ratio = Uniform(0.2, 1.0);
      c.section.angleDeg = Uniform(-180, 180);
    }
    return c;
  }

  CsgExpression MakeExpression(const std::vector<std::string> & names, int depth)
  {
    if (depth >= 3 || Chance(depth == 0 ? 0.1 : 0.4))
    {
      return CsgExpression::Leaf(names[Integer(0, static_cast<int>(names.size()) - 1)]);
    }
    const CsgExpression::Op ops[] = { CsgExpression::Op::Union,
                                      CsgExpression::Op::Intersection,
                                      CsgExpression::Op::Difference };
    const CsgExpression::Op op = ops[Integer(0, 2)];
    std::vector<CsgExpression> args;
    // The scene format wants a minuend and at least one subtrahend; union and intersection take one.
    const int n = Integer(op == CsgExpression::Op::Difference ? 2 : 1, 3);
    for (int i = 0; i < n; ++i)
    {
      args.push_back(MakeExpression(names, depth + 1));
    }
    return CsgExpression::Make(op, std::move(args));
  }

  SceneObject MakeObject(int index, double sectionLength)
  {
    SceneObject object;
    object.name = "object-" + std::to_string(index);
    if (Chance(0.5))
    {
      object.mu = Mu();
    }
    const int cylinders = Integer(1, 4);
    std::vector<std::string> names;
    for (int k = 0; k < cylinders; ++k)
    {
      names.push_back("o" + std::to_string(index) + "c" + std::to_string(k));
      object.cylinders.push_back(MakeCylinder(names.back(), sectionLength, !object.mu));
    }
    if (Chance(0.6))
    {
      object.expression = MakeExpression(names, 0);
    }
    return object;
  }

  ProjectionView MakeView(const std::string & name, const DetectorSpec & detector)
  {
    switch (Integer(0, 2))
    {
      case 0:
      {
        CArmAngles a;
        a.primaryDeg = Uniform(-120, 120);
        a.secondaryDeg = Uniform(-45, 45);
        a.sid = Uniform(900, 1300);
        a.sod = a.sid * Uniform(0.55, 0.8);
        return ProjectionView::FromCArm(name, a, detector);
      }
      case 1:
      {
        RtkParameters p;
        p.sid = Uniform(600, 1000);
        p.sdd = p.sid + Uniform(200, 600);
        p.gantryDeg = Uniform(0, 360);
        p.outOfPlaneDeg = Uniform(-30, 30);
        p.inPlaneDeg = Uniform(-30, 30);
        p.projOffset = Eigen::Vector2d(Uniform(-20, 20), Uniform(-20, 20));
        p.sourceOffset = Eigen::Vector2d(Uniform(-20, 20), Uniform(-20, 20));
        return ProjectionView::FromRtk(name, p, detector);
      }
      default:
      {
        // Source on one side of the scene, a detector (tilted up to ~30°) on the other; u and v
        // orthonormal, in either handedness.
        const Eigen::Vector3d toSource = UnitVector();
        const Eigen::Vector3d source = m_Centre + Uniform(400, 1000) * toSource;
        const Eigen::Vector3d normal = Deviate(toSource, 0.5);
        Eigen::Vector3d u;
        do
        {
          u = normal.cross(UnitVector());
        } while (u.norm() < 1e-3);
        u.normalize();
        const Eigen::Vector3d v = Chance(0.5) ? Eigen::Vector3d(normal.cross(u)) : Eigen::Vector3d(u.cross(normal));
        const Eigen::Vector3d centre = m_Centre - Uniform(200, 500) * toSource;
        const Eigen::Vector3d origin = centre - 0.5 * (detector.size[0] - 1) * detector.spacing[0] * u -
                                       0.5 * (detector.size[1] - 1) * detector.spacing[1] * v;
        return ProjectionView::FromExplicit(name, source, origin, u, v, detector);
      }
    }
  }

  ProjectionGeometry MakeGeometry()
  {
    DetectorSpec detector;
    detector.size = { static_cast<unsigned>(Integer(m_MinimumPixels, m_MaximumPixels)),
                      static_cast<unsigned>(Integer(m_MinimumPixels, m_MaximumPixels)) };
    // About the projected size of the scene's core (magnification ~1.5): most rays meet something,
    // some of the scene falls off the detector.
    const double span = (m_Centre.norm() + 1.2 * m_Extent) * 1.5 * Uniform(0.5, 1.1);
    detector.spacing = Eigen::Vector2d(span / detector.size[0] * Uniform(0.8, 1.25), span / detector.size[1]);
    ProjectionGeometry geometry;
    const int views = Integer(1, 2);
    for (int v = 0; v < views; ++v)
    {
      geometry.AddView(MakeView("view-" + std::to_string(v), detector));
    }
    return geometry;
  }

  int m_MinimumPixels;
  int m_MaximumPixels;
  std::mt19937_64 m_Random;
  Eigen::Vector3d m_Centre = Eigen::Vector3d::Zero();
  double m_Extent = 10;
};

/** Run a projector directly (no ITK pipeline) with the given number of work units. */
inline std::vector<float>
Render(Projector & projector, const CompiledScene & scene, const ProjectionGeometry & geometry, unsigned workUnits)
{
  const auto & d = geometry.View(0).Detector();
  std::vector<float> image(static_cast<std::size_t>(d.size[0]) * d.size[1] * geometry.NumberOfViews(), 0.0f);
  auto threader = itk::MultiThreaderBase::New();
  threader->SetMaximumNumberOfThreads(std::max(workUnits, threader->GetMaximumNumberOfThreads()));
  threader->SetNumberOfWorkUnits(workUnits);
  ProjectionTarget target;
  target.lineIntegrals = image.data();
  target.threader = threader;
  projector.Project(scene, geometry, target);
  return image;
}

} // namespace vdrr::property

#endif
