#include "vdrrThoraxPhantom.h"

#include "vdrrPortableRandom.h"
#include "vdrrProjectorFactory.h"
#include "vdrrRayInterval.h"
#include "vdrrSubPixelGrid.h"
#include "vdrrValueRange.h"
#include "vdrrVesselProjectionImageFilter.h"

#include "itkMultiThreaderBase.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace vdrr
{

const char *
MaterialId(ThoraxMaterial material)
{
  switch (material)
  {
    case ThoraxMaterial::SoftTissue:
      return "soft_tissue";
    case ThoraxMaterial::Bone:
      return "bone";
  }
  return "unknown";
}

namespace
{

constexpr double Pi = 3.14159265358979323846;

} // namespace

// ---------------------------------------------------------------------------------------------
// Options

namespace
{

std::string
Number(double value)
{
  std::ostringstream s;
  s << value;
  return s.str();
}

} // namespace

void
ThoraxOptions::Validate() const
{
  const ValueRange positive = ValueRange::Above(0);
  const ValueRange nonNegative = ValueRange::AtLeast(0);
  const ValueRange finite = ValueRange::Finite();
  const char * number = "a number";
  RequireInRange("thorax.scale", scale, positive, number);
  RequireInRange("thorax.variation", variation, nonNegative, number);
  RequireInRange("thorax.soft_tissue_density", softTissueDensity, positive, number);
  RequireInRange("thorax.lung_density", lungDensity, nonNegative, number);
  if (lungDensity > softTissueDensity)
  {
    throw InputError("",
                     "thorax.lung_density",
                     "expected at most soft_tissue_density (" + Number(softTissueDensity) + "), got " +
                       Number(lungDensity));
  }
  RequireInRange("thorax.cortical_bone_density", corticalBoneDensity, positive, number);
  if (!(corticalBoneDensity > softTissueDensity))
  {
    throw InputError("",
                     "thorax.cortical_bone_density",
                     "expected more than soft_tissue_density (" + Number(softTissueDensity) + "), got " +
                       Number(corticalBoneDensity));
  }
  const ValueRange mixture = ValueRange::Closed(softTissueDensity, corticalBoneDensity);
  const char * mixtureNoun = "a density between soft_tissue_density and cortical_bone_density";
  RequireInRange("thorax.trabecular_bone_density", trabecularBoneDensity, mixture, mixtureNoun);
  RequireInRange("thorax.posterior_element_density", posteriorElementDensity, mixture, mixtureNoun);

  RequireEachInRange("thorax.body_centre", bodyCentre, finite, number);
  RequireEachInRange("thorax.body_semi_axes", bodySemiAxes, positive, number);
  RequireInRange("thorax.body_half_length", bodyHalfLength, positive, number);
  heart.Validate("thorax.heart");
  RequireInRange("thorax.lung_lateral_offset", lungLateralOffset, nonNegative, number);
  RequireInRange("thorax.lung_posterior_offset", lungPosteriorOffset, finite, number);
  RequireInRange("thorax.lung_centre_z", lungCentreZ, finite, number);
  RequireEachInRange("thorax.lung_semi_axes", lungSemiAxes, positive, number);
  RequireInRange("thorax.right_dome_top_z", rightDomeTopZ, finite, number);
  RequireInRange("thorax.left_dome_top_z", leftDomeTopZ, finite, number);
  RequireInRange("thorax.dome_lateral_offset", domeLateralOffset, nonNegative, number);
  RequireEachInRange("thorax.dome_semi_axes", domeSemiAxes, positive, number);

  RequireInRange("thorax.vertebrae", vertebrae, ValueRange::Closed(1, 24).Integers(), "a number of vertebrae");
  RequireInRange("thorax.vertebral_radius", vertebralRadius, positive, number);
  RequireInRange("thorax.vertebral_depth_ratio", vertebralDepthRatio, ValueRange::LeftOpen(0, 1), "a ratio");
  RequireInRange("thorax.vertebral_height", vertebralHeight, positive, number);
  RequireInRange("thorax.intervertebral_gap", intervertebralGap, nonNegative, number);
  RequireInRange("thorax.cortical_shell", corticalShell, positive, number);
  // T1, the smallest body, is 0.85 of the mid-spine size; its core must keep a positive size.
  const double smallestBody = 0.8 * std::min(vertebralRadius * vertebralDepthRatio, 0.5 * vertebralHeight);
  if (!(corticalShell < smallestBody))
  {
    throw InputError("",
                     "thorax.cortical_shell",
                     "expected less than " + Number(smallestBody) + " mm (the smallest vertebral body), got " +
                       Number(corticalShell));
  }
  RequireInRange("thorax.spine_y", spineY, finite, number);
  RequireInRange("thorax.spine_top_z", spineTopZ, finite, number);
  RequireInRange("thorax.kyphosis", kyphosis, nonNegative, number);
  RequireInRange("thorax.rib_pairs",
                 ribPairs,
                 ValueRange::Closed(0, vertebrae).Integers(),
                 "a number of rib pairs (at most one per vertebra)");
  RequireInRange("thorax.rib_radius", ribRadius, positive, number);
  RequireInRange("thorax.rib_ratio", ribRatio, ValueRange::LeftOpen(0, 1), "a ratio");
  if (!(0.9 * ribRadius * ribRatio > corticalShell))
  {
    throw InputError("",
                     "thorax.cortical_shell",
                     "expected less than the ribs' half-thickness " + Number(0.9 * ribRadius * ribRatio) + " mm, got " +
                       Number(corticalShell));
  }
  RequireInRange("thorax.rib_inset",
                 ribInset,
                 ValueRange::RightOpen(0, 0.5 * std::min(bodySemiAxes.x(), bodySemiAxes.y())),
                 "an inset (less than half the smaller body semi-axis)");
  RequireInRange("thorax.rib_slope", ribSlope, nonNegative, number);
  RequireInRange(
    "thorax.lung_vessel_trunks", lungVesselTrunks, ValueRange::Closed(0, 20).Integers(), "a number of trunks");
  RequireInRange("thorax.lung_vessel_radius", lungVesselRadius, ValueRange::Closed(0.1, 20), "a radius", "mm");
  RequireInRange("thorax.lung_vessel_min_radius",
                 lungVesselMinRadius,
                 ValueRange::Closed(0.05, lungVesselRadius),
                 "a radius (at most lung_vessel_radius)",
                 "mm");
  RequireInRange("thorax.blood_density",
                 bloodDensity,
                 ValueRange::Closed(lungDensity, corticalBoneDensity),
                 "a density between lung_density and cortical_bone_density");
  RequireInRange("thorax.texture_density", textureDensity, nonNegative, number);
  RequireEachInRange("thorax.texture_sigma", textureSigma, positive, number);
  if (textureSigma[0] > textureSigma[1])
  {
    throw InputError("",
                     "thorax.texture_sigma",
                     "expected [smallest, largest], got [" + Number(textureSigma[0]) + ", " + Number(textureSigma[1]) +
                       "]");
  }
  RequireInRange("thorax.bone_section_length", boneSectionLength, positive, number);
}

// ---------------------------------------------------------------------------------------------
// Anatomy

/** The anatomy's variation, drawn from the seed's PortableRandom stream: jitters of a given
 * standard deviation times the options' variation, from normals clamped to ±2.5 so that no draw
 * makes a monster. */
class ThoraxRandom
{
public:
  ThoraxRandom(std::uint64_t seed, double variation)
    : m_Random(seed)
    , m_Variation(variation)
  {
  }

  double Uniform(double a, double b) { return m_Random.Uniform(a, b); }
  /** A jitter of standard deviation `sd`, times the options' variation. */
  double Jitter(double sd) { return m_Variation * sd * std::clamp(m_Random.Normal(), -2.5, 2.5); }
  /** 1 + a relative jitter. */
  double Factor(double relativeSd) { return 1 + Jitter(relativeSd); }

private:
  PortableRandom m_Random;
  double m_Variation;
};

namespace
{

/** The cross-section angle (CrossSectionSpec::angleDeg) that turns an ellipse's major axis toward
 * `desired` at the start of a cylinder whose first tangent is `tangent`: the rotation-minimising
 * frame starts from the coordinate axis least aligned with the tangent (RotationMinimizingNormals),
 * and the angle is measured from that normal about the tangent. */
double
SectionAngleToward(const Eigen::Vector3d & tangent, const Eigen::Vector3d & desired)
{
  const Eigen::Vector3d t = tangent.normalized();
  Eigen::Index least = 0;
  t.cwiseAbs().minCoeff(&least);
  Eigen::Vector3d n = Eigen::Vector3d::Unit(least);
  n = (n - n.dot(t) * t).normalized();
  const Eigen::Vector3d b = t.cross(n);
  return std::atan2(desired.dot(b), desired.dot(n)) * 180 / Pi;
}

/** A profile through `knots` (s, value), s = z/L. */
RadiusProfile
Profile(std::vector<std::pair<double, double>> knots)
{
  return RadiusProfile(std::move(knots), ProfileParameter::Distance);
}

CylinderSpec
StraightCylinder(std::string name,
                 const Eigen::Vector3d & p0,
                 const Eigen::Vector3d & p1,
                 RadiusProfile radius,
                 double ratio,
                 const Eigen::Vector3d & majorToward)
{
  CylinderSpec c;
  c.name = std::move(name);
  c.trajectory.type = TrajectorySpec::Type::Hermite;
  c.trajectory.p0 = p0;
  c.trajectory.p1 = p1;
  c.trajectory.t0 = p1 - p0;
  c.trajectory.t1 = p1 - p0;
  c.radius = std::move(radius);
  if (ratio < 1)
  {
    c.section.shape = CrossSectionSpec::Shape::Ellipse;
    c.section.ratio = ratio;
    c.section.angleDeg = SectionAngleToward(p1 - p0, majorToward);
  }
  return c;
}

CylinderSpec
CurvedCylinder(std::string name,
               std::vector<Eigen::Vector3d> points,
               RadiusProfile radius,
               double ratio,
               const Eigen::Vector3d & majorToward)
{
  CylinderSpec c;
  c.name = std::move(name);
  c.trajectory.type = TrajectorySpec::Type::Centreline;
  c.trajectory.points = std::move(points);
  c.radius = std::move(radius);
  if (ratio < 1)
  {
    const auto trajectory = MakeTrajectory(c.trajectory);
    c.section.shape = CrossSectionSpec::Shape::Ellipse;
    c.section.ratio = ratio;
    c.section.angleDeg = SectionAngleToward(trajectory->Derivative(0), majorToward);
  }
  return c;
}

/** The side of a vertebral body at height fraction s in [0, 1] of a body of height `height` and
 * radius `radius`, mm: waisted (narrowest at mid-height, as the concave sides of a real body are) and
 * with end plates whose rims are rounded over `rim` mm, so that the body's outline in projection has
 * no box corners. */
double
VertebralSide(double s, double height, double radius, double rim)
{
  constexpr double waist = 0.06;                // the mid-height narrowing, fraction of the radius
  const double z = std::min(s, 1 - s) * height; // distance from the nearer end plate
  double r = radius * (1 - waist * std::sin(Pi * s));
  if (z < rim)
  {
    const double u = 1 - z / rim; // 1 at the end plate, 0 where the rounding ends
    r -= rim * (1 - std::sqrt(std::max(0.0, 1 - u * u)));
  }
  return r;
}

/** A vertebral body's radius profile (VertebralSide), mm, sampled densely near the ends where the
 * rounding is. `inset` > 0 gives its trabecular core: every radius less that many mm (the cortical
 * shell), over the height less 2·inset. */
RadiusProfile
VertebralProfile(double height, double radius, double rim, double inset)
{
  static const double at[] = { 0, 0.01, 0.03, 0.06, 0.1, 0.15, 0.22, 0.35, 0.5 };
  std::vector<std::pair<double, double>> knots;
  const double inner = height - 2 * inset;
  for (const double s : at)
  {
    const double z = inset + s * inner; // in the body's own height
    knots.emplace_back(s, VertebralSide(z / height, height, radius, rim) - inset);
  }
  for (int k = static_cast<int>(std::size(at)) - 2; k >= 0; --k)
  {
    knots.emplace_back(1 - at[k], knots[static_cast<std::size_t>(k)].second);
  }
  return Profile(std::move(knots));
}

} // namespace

ThoraxPhantom::ThoraxPhantom(const ThoraxOptions & options)
  : m_Options(options)
{
  m_Options.Validate();
  const ThoraxOptions & o = m_Options;
  ThoraxRandom random(o.seed, o.variation);
  const double s = o.scale;
  const Eigen::Vector3d & h = o.heart.centre;
  // Positions are scaled about the heart centre; sizes by s.
  const auto place = [&](const Eigen::Vector3d & p) -> Eigen::Vector3d { return h + s * (p - h); };

  // Body.
  const Eigen::Vector3d bodyCentre = place(o.bodyCentre) + s * Eigen::Vector3d(random.Jitter(4), random.Jitter(4), 0);
  const Eigen::Vector2d bodySemi(s * o.bodySemiAxes.x() * random.Factor(0.03),
                                 s * o.bodySemiAxes.y() * random.Factor(0.03));
  m_Body = EllipticCylinder(
    bodyCentre.head<2>(), bodySemi, bodyCentre.z() - s * o.bodyHalfLength, bodyCentre.z() + s * o.bodyHalfLength);

  // Heart: given exactly.
  m_Heart = Ellipsoid(o.heart.centre, o.heart.Axes(), o.heart.semiAxes);

  // Lungs and diaphragm domes: index 0 is the right side (x < body centre), 1 the left.
  for (int side = 0; side < 2; ++side)
  {
    const double sign = side == 0 ? -1.0 : 1.0;
    const Eigen::Vector3d lungMean(
      o.bodyCentre.x() + sign * o.lungLateralOffset, o.bodyCentre.y() + o.lungPosteriorOffset, o.lungCentreZ);
    const Eigen::Vector3d lungCentre = place(lungMean) + (bodyCentre - place(o.bodyCentre)) +
                                       s * Eigen::Vector3d(random.Jitter(4), random.Jitter(4), random.Jitter(5));
    Eigen::Vector3d lungSemi = s * o.lungSemiAxes;
    for (int k = 0; k < 3; ++k)
    {
      lungSemi[k] *= random.Factor(0.04);
    }
    m_Lungs[side] = Ellipsoid(lungCentre, Eigen::Matrix3d::Identity(), lungSemi);

    const double top = side == 0 ? o.rightDomeTopZ : o.leftDomeTopZ;
    Eigen::Vector3d domeSemi = s * o.domeSemiAxes;
    for (int k = 0; k < 3; ++k)
    {
      domeSemi[k] *= random.Factor(0.04);
    }
    const double domeTop = place(Eigen::Vector3d(0, 0, top)).z() + s * random.Jitter(6);
    const Eigen::Vector3d domeCentre(
      bodyCentre.x() + sign * s * o.domeLateralOffset, bodyCentre.y(), domeTop - domeSemi.z());
    m_Domes[side] = Ellipsoid(domeCentre, Eigen::Matrix3d::Identity(), domeSemi);
  }

  BuildSkeleton(random);

  // Texture: drawn after the anatomy, and independent of `variation`.
  m_Bumps.clear();
  for (unsigned b = 0; b < o.textureBumps; ++b)
  {
    DensityBump bump;
    double x = 0, y = 0;
    do
    {
      x = random.Uniform(-1, 1);
      y = random.Uniform(-1, 1);
    } while (x * x + y * y > 1);
    bump.centre = Eigen::Vector3d(bodyCentre.x() + 0.75 * bodySemi.x() * x,
                                  bodyCentre.y() + 0.75 * bodySemi.y() * y,
                                  h.z() + s * random.Uniform(-150, 150));
    bump.sigma = s * random.Uniform(o.textureSigma[0], o.textureSigma[1]);
    bump.density = o.textureDensity * random.Uniform(-1, 1);
    m_Bumps.push_back(bump);
  }

  // Drawn last, so that the rest of the anatomy and the texture are what they were without them.
  BuildLungVessels(random);

  SceneGeometryOptions geometryOptions;
  geometryOptions.sectionLength = o.boneSectionLength;
  m_CompiledBoneScene = std::make_shared<const CompiledScene>(m_BoneScene, geometryOptions);
  if (!m_LungVesselScene.objects.empty())
  {
    m_CompiledLungVesselScene = std::make_shared<const CompiledScene>(m_LungVesselScene, geometryOptions);
  }
}

void
ThoraxPhantom::BuildLungVessels(ThoraxRandom & random)
{
  const ThoraxOptions & o = m_Options;
  m_LungVesselScene = Scene();
  m_CompiledLungVesselScene.reset();
  if (o.lungVesselTrunks == 0)
  {
    return;
  }
  SceneObject vessels { "lung_vessels", 0.1 * (o.bloodDensity - o.lungDensity), {}, std::nullopt, std::nullopt };
  const double s = o.scale;
  // Inside a lung (shrunk a little, so that no tube pokes through the pleura) and outside the
  // heart and the domes.
  const auto inLung = [&](const Ellipsoid & lung, const Eigen::Vector3d & p)
  {
    const Eigen::Vector3d q = (p - lung.Centre()).cwiseQuotient(0.92 * lung.SemiAxes());
    return q.squaredNorm() < 1 && !m_Heart.Contains(p) && !m_Domes[0].Contains(p) && !m_Domes[1].Contains(p);
  };
  // A random unit vector within `spread` radians of `axis`.
  const auto deviate = [&](const Eigen::Vector3d & axis, double spread)
  {
    const Eigen::Vector3d a = axis.normalized();
    const Eigen::Vector3d u = a.unitOrthogonal();
    const Eigen::Vector3d v = a.cross(u);
    const double phi = random.Uniform(0, 2 * Pi);
    const double theta = spread * std::sqrt(random.Uniform(0, 1));
    return (std::cos(theta) * a + std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * v)).normalized();
  };
  for (int side = 0; side < 2; ++side)
  {
    const Ellipsoid & lung = m_Lungs[side];
    const double sign = side == 0 ? -1.0 : 1.0;
    // The hilum: on the lung's medial face, a little above its middle and toward the back.
    const Eigen::Vector3d hilum =
      lung.Centre() +
      Eigen::Vector3d(-sign * 0.6 * lung.SemiAxes().x(), 0.15 * lung.SemiAxes().y(), 0.1 * lung.SemiAxes().z());
    struct Branch
    {
      Eigen::Vector3d start, direction;
      double radius;
    };
    std::vector<Branch> todo;
    for (unsigned k = 0; k < o.lungVesselTrunks; ++k)
    {
      // Trunks fan out over the lung: up, out and down from the hilum, spread evenly in elevation.
      const double elevation = Pi * (0.8 * (k + 0.5) / o.lungVesselTrunks - 0.4) + random.Jitter(0.1);
      const Eigen::Vector3d axis(sign * std::cos(elevation), random.Uniform(-0.3, 0.3), std::sin(elevation));
      todo.push_back({ hilum, axis.normalized(), s * o.lungVesselRadius * random.Factor(0.1) });
    }
    unsigned count = 0;
    while (!todo.empty() && count < 600)
    {
      const Branch b = todo.back();
      todo.pop_back();
      // About eight radii long, gently curved.
      const double length = b.radius * random.Uniform(6, 10);
      const Eigen::Vector3d bend = deviate(b.direction, 0.25);
      const Eigen::Vector3d mid = b.start + 0.5 * length * (0.5 * (b.direction + bend)).normalized();
      const Eigen::Vector3d end = mid + 0.5 * length * bend;
      if (!inLung(lung, mid) || !inLung(lung, end))
      {
        continue;
      }
      vessels.cylinders.push_back(CurvedCylinder("lung_vessel_" + std::to_string(side) + "_" + std::to_string(count++),
                                                 { b.start, mid, end },
                                                 Profile({ { 0, b.radius }, { 1, 0.85 * b.radius } }),
                                                 1.0,
                                                 Eigen::Vector3d::UnitZ()));
      // Two daughters of unequal size (a radius ratio near Murray's law), branching apart.
      const double r0 = 0.85 * b.radius * random.Uniform(0.78, 0.88);
      const double r1 = 0.85 * b.radius * random.Uniform(0.55, 0.72);
      for (const double r : { r0, r1 })
      {
        if (r >= s * o.lungVesselMinRadius)
        {
          todo.push_back({ end, deviate(bend, r == r0 ? 0.35 : 0.8), r });
        }
      }
    }
  }
  if (!vessels.cylinders.empty())
  {
    m_LungVesselScene.objects.push_back(std::move(vessels));
  }
}

void
ThoraxPhantom::BuildSkeleton(ThoraxRandom & random)
{
  const ThoraxOptions & o = m_Options;
  const double s = o.scale;
  const Eigen::Vector3d & h = o.heart.centre;
  const auto fraction = [&](double density)
  { return (density - o.softTissueDensity) / (o.corticalBoneDensity - o.softTissueDensity); };
  // μ per mm whose line integral over mm is the bone mass thickness in g/cm² (0.1 cm per mm).
  const auto mu = [&](double density) { return 0.1 * o.corticalBoneDensity * fraction(density); };

  SceneObject trabecular { "trabecular_bone", mu(o.trabecularBoneDensity), {}, std::nullopt, std::nullopt };
  SceneObject posterior { "posterior_elements", mu(o.posteriorElementDensity), {}, std::nullopt, std::nullopt };
  SceneObject cortical { "cortical_bone", mu(o.corticalBoneDensity), {}, std::nullopt, std::nullopt };

  const unsigned n = o.vertebrae;
  // The spine lies on the body's midline.
  const double spineX = m_Body.CentreXY().x() + s * random.Jitter(1.5);
  const double spineY = h.y() + s * (o.spineY - h.y()) + s * random.Jitter(3);
  const double shell = s * o.corticalShell;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ez = Eigen::Vector3d::UnitZ();

  // Vertebral bodies, stacked downward from the top of T1; the thoracic spine grows toward T12.
  struct Level
  {
    Eigen::Vector3d centre;
    double radius, depth, height;
  };
  std::vector<Level> levels;
  double top = h.z() + s * (o.spineTopZ - h.z());
  for (unsigned k = 0; k < n; ++k)
  {
    const double along = n > 1 ? static_cast<double>(k) / (n - 1) : 0.5;
    Level level;
    level.radius = s * o.vertebralRadius * (0.85 + 0.3 * along) * random.Factor(0.03);
    level.depth = level.radius * o.vertebralDepthRatio;
    level.height = s * o.vertebralHeight * (0.85 + 0.3 * along) * random.Factor(0.03);
    level.centre = Eigen::Vector3d(spineX + s * random.Jitter(1), spineY, top - 0.5 * level.height);
    levels.push_back(level);
    top -= level.height + s * o.intervertebralGap * random.Factor(0.1);
  }
  // Thoracic kyphosis: the ends of the spine come forward (toward −y).
  const double zMid = 0.5 * (levels.front().centre.z() + levels.back().centre.z());
  const double zHalf = std::max(1e-9, 0.5 * (levels.front().centre.z() - levels.back().centre.z()));
  for (Level & level : levels)
  {
    const double t = (level.centre.z() - zMid) / zHalf;
    level.centre.y() -= s * o.kyphosis * t * t;
  }
  m_VertebralCentres.clear();
  for (unsigned k = 0; k < n; ++k)
  {
    const Level & L = levels[k];
    m_VertebralCentres.push_back(L.centre);
    const std::string id = "T" + std::to_string(k + 1);
    const Eigen::Vector3d half = 0.5 * L.height * ez;
    // The end plates' rims are rounded over a sixth of the body's height (about 3.5 mm).
    const double rim = L.height / 6;
    cortical.cylinders.push_back(StraightCylinder(id + "_body",
                                                  L.centre - half,
                                                  L.centre + half,
                                                  VertebralProfile(L.height, L.radius, rim, 0),
                                                  o.vertebralDepthRatio,
                                                  ex));
    const Eigen::Vector3d coreHalf = (0.5 * L.height - shell) * ez;
    trabecular.cylinders.push_back(StraightCylinder(id + "_core",
                                                    L.centre - coreHalf,
                                                    L.centre + coreHalf,
                                                    VertebralProfile(L.height, L.radius, rim, shell),
                                                    (L.depth - shell) / (L.radius - shell),
                                                    ex));
    if (o.posteriorElements)
    {
      const double r = L.radius;
      const double back = L.centre.y() + L.depth;
      const double zp = L.centre.z() + 0.1 * L.height;
      for (const double sign : { -1.0, 1.0 })
      {
        const std::string sideName = sign < 0 ? "_right" : "_left";
        // Pedicles run backward from the body; seen end-on in a PA view they make the vertebra's "eyes".
        const Eigen::Vector3d pedicle0(L.centre.x() + sign * 0.55 * r, back - 0.3 * L.depth, zp);
        const Eigen::Vector3d pedicle1(L.centre.x() + sign * 0.6 * r, back + 0.6 * r, zp);
        // Each process narrows toward its free end (a radius profile), so that none ends in a disc.
        posterior.cylinders.push_back(StraightCylinder(id + "_pedicle" + sideName,
                                                       pedicle0,
                                                       pedicle1,
                                                       Profile({ { 0, 0.3 * r }, { 0.5, 0.26 * r }, { 1, 0.24 * r } }),
                                                       0.65,
                                                       ez));
        const Eigen::Vector3d transverse1(L.centre.x() + sign * 1.6 * r, back + 0.5 * r, zp + 0.05 * L.height);
        posterior.cylinders.push_back(StraightCylinder(id + "_transverse" + sideName,
                                                       pedicle1,
                                                       transverse1,
                                                       Profile({ { 0, 0.25 * r }, { 0.7, 0.18 * r }, { 1, 0.1 * r } }),
                                                       1.0,
                                                       ez));
      }
      const Eigen::Vector3d lamina0(L.centre.x() - 0.6 * r, back + 0.6 * r, zp);
      const Eigen::Vector3d lamina1(L.centre.x() + 0.6 * r, back + 0.6 * r, zp);
      posterior.cylinders.push_back(
        StraightCylinder(id + "_lamina", lamina0, lamina1, RadiusProfile(0.22 * r), 0.6, ez));
      const Eigen::Vector3d spinous0(L.centre.x(), back + 0.7 * r, zp);
      const Eigen::Vector3d spinous1(L.centre.x(), back + 1.6 * r, zp - 1.1 * L.height);
      posterior.cylinders.push_back(StraightCylinder(id + "_spinous",
                                                     spinous0,
                                                     spinous1,
                                                     Profile({ { 0, 0.22 * r }, { 0.7, 0.16 * r }, { 1, 0.08 * r } }),
                                                     1.0,
                                                     ez));
    }
  }

  // Ribs: from the side of the vertebral body through the tip of the transverse process, then
  // around the body wall (an ellipse ribInset inside it, narrower for the upper ribs), dropping
  // toward the front by ribSlope·Δφ^1.25 (Δφ in radians from the back).
  const Eigen::Vector2d bodyCentre = m_Body.CentreXY();
  const Eigen::Vector2d wall = m_Body.SemiAxes() - Eigen::Vector2d::Constant(s * o.ribInset);
  static const double widths[] = { 0.5, 0.7, 0.82, 0.9, 0.96 };
  for (unsigned k = 0; k < o.ribPairs; ++k)
  {
    const Level & L = levels[k];
    const double width = k < 5 ? widths[k] : (k >= 10 ? 0.97 : 1.0);
    // Where the bony rib ends toward the front: ribs 1–7 reach the costal cartilages, 8–12 stop
    // further back (the floating ribs 11 and 12 laterally).
    static const double endDeg[] = { -40, -50, -50, -50, -50, -50, -50, -35, -20, -5, 15, 35 };
    const double phiEnd = (k < 12 ? endDeg[k] : 35) * Pi / 180;
    const double phiStart = 70 * Pi / 180;
    for (const double sign : { -1.0, 1.0 })
    {
      const std::string name = "rib" + std::to_string(k + 1) + (sign < 0 ? "_right" : "_left");
      const double slope = s * o.ribSlope * random.Factor(0.08);
      const double z0 = L.centre.z() + s * random.Jitter(2);
      const double a = wall.x() * width * random.Factor(0.02);
      const double b = wall.y() * std::min(1.0, 0.35 + width) * random.Factor(0.02);
      // The ellipse's y centre moves back for the narrow upper ribs so that they still reach the spine.
      const double cy = bodyCentre.y() + (wall.y() - b);
      std::vector<Eigen::Vector3d> points;
      const double r = L.radius;
      points.emplace_back(L.centre.x() + sign * 0.9 * r, L.centre.y() + 0.2 * L.depth, z0);
      points.emplace_back(L.centre.x() + sign * 1.7 * r, L.centre.y() + L.depth + 0.55 * r, z0);
      const double step = 10 * Pi / 180;
      const int count = static_cast<int>(std::ceil((phiStart - phiEnd) / step));
      for (int i = 0; i <= count; ++i)
      {
        const double phi = phiStart - (phiStart - phiEnd) * i / count;
        const double x = bodyCentre.x() + sign * a * std::cos(phi);
        const double y = cy + b * std::sin(phi);
        // Keep the arc outside the neck: skip points that would fold back toward the spine.
        if (sign * (x - points.back().x()) <= 0 && i == 0)
        {
          continue;
        }
        const double dphi = phiStart - phi;
        points.emplace_back(x, y, z0 - slope * std::pow(dphi, 1.25));
      }
      // The flat of the rib faces the body wall: its section's long axis is (about) cranio-caudal.
      const double radius = s * o.ribRadius * random.Factor(0.05);
      // A rib is narrow at its neck beside the vertebra, full from its angle on, and its bone thins
      // toward the front, where it meets its costal cartilage (as dense as soft tissue): the
      // anterior rib fades instead of ending in a cut.
      const auto taper = [&](double r) {
        return Profile({ { 0, 0.7 * r }, { 0.08, 0.85 * r }, { 0.2, r }, { 0.85, r }, { 1, 0.8 * r } });
      };
      const RadiusProfile fade = Profile({ { 0, 1 }, { 0.55, 1 }, { 1, 0.25 } });
      CylinderSpec rib = CurvedCylinder(name, points, taper(radius), o.ribRatio, ez);
      CylinderSpec marrow = CurvedCylinder(
        name + "_marrow", points, taper(radius - shell), (radius * o.ribRatio - shell) / (radius - shell), ez);
      rib.muScale = fade;
      marrow.muScale = fade;
      cortical.cylinders.push_back(std::move(rib));
      trabecular.cylinders.push_back(std::move(marrow));
    }
  }

  m_BoneScene = Scene();
  m_BoneScene.objects.push_back(std::move(trabecular));
  if (!posterior.cylinders.empty())
  {
    m_BoneScene.objects.push_back(std::move(posterior));
  }
  m_BoneScene.objects.push_back(std::move(cortical));
}

std::vector<std::string>
ThoraxPhantom::Materials() const
{
  return { MaterialId(ThoraxMaterial::SoftTissue), MaterialId(ThoraxMaterial::Bone) };
}

double
ThoraxPhantom::OrganMass(const Eigen::Vector3d & from, const Eigen::Vector3d & d, double length) const
{
  const RayInterval body = m_Body.Intersect(from, d).Clipped(0, length);
  if (body.IsEmpty())
  {
    return 0;
  }
  // Lungs (inside the body) less the heart and what lies below the diaphragm.
  std::array<RayInterval, 2> lungs { m_Lungs[0].Intersect(from, d).Clipped(body.lo, body.hi),
                                     m_Lungs[1].Intersect(from, d).Clipped(body.lo, body.hi) };
  double lungLength = 0;
  if (!lungs[0].IsEmpty() || !lungs[1].IsEmpty())
  {
    std::array<RayInterval, 3> holes { m_Heart.Intersect(from, d),
                                       m_Domes[0].Intersect(from, d),
                                       m_Domes[1].Intersect(from, d) };
    lungLength = LengthOfDifference(lungs.data(), lungs.size(), holes.data(), holes.size());
  }
  return m_Options.softTissueDensity * body.Length() -
         (m_Options.softTissueDensity - m_Options.lungDensity) * lungLength;
}

double
ThoraxPhantom::TextureMass(const Eigen::Vector3d & from, const Eigen::Vector3d & d, double length) const
{
  // Gaussian bumps, integrated in closed form over the segment:
  // ∫₀ᴸ exp(−((t − t₀)² + δ²)/(2σ²)) dt = exp(−δ²/(2σ²))·σ·√(π/2)·[erf((L − t₀)/(σ√2)) + erf(t₀/(σ√2))].
  double mass = 0;
  for (const DensityBump & bump : m_Bumps)
  {
    const Eigen::Vector3d c = bump.centre - from;
    const double t0 = c.dot(d);
    const double distance2 = std::max(0.0, c.squaredNorm() - t0 * t0);
    const double inverse = 1 / (bump.sigma * std::sqrt(2.0));
    const double across = std::exp(-distance2 * inverse * inverse);
    if (across < 1e-12)
    {
      continue;
    }
    mass += bump.density * across * bump.sigma * std::sqrt(Pi / 2) *
            (std::erf((length - t0) * inverse) + std::erf(t0 * inverse));
  }
  return mass;
}

double
ThoraxPhantom::SoftTissueMassThickness(const Eigen::Vector3d & from, const Eigen::Vector3d & to) const
{
  const Eigen::Vector3d segment = to - from;
  const double length = segment.norm();
  if (!(length > 0))
  {
    return 0;
  }
  const Eigen::Vector3d d = segment / length;
  return std::max(0.0, 0.1 * (OrganMass(from, d, length) + TextureMass(from, d, length))); // mm → cm
}

unsigned
ThoraxPhantom::TextureGridStep(const DetectorSpec & detector) const
{
  double sigma = std::numeric_limits<double>::infinity();
  for (const DensityBump & bump : m_Bumps)
  {
    sigma = std::min(sigma, bump.sigma);
  }
  const double spacing = std::max(detector.spacing[0], detector.spacing[1]);
  const double step = std::floor(0.25 * sigma / spacing);
  return static_cast<unsigned>(std::clamp(std::isfinite(step) ? step : 16.0, 1.0, 16.0));
}

std::vector<ThoraxPhantom::ImageType::Pointer>
ThoraxPhantom::Project(const ProjectionGeometry & geometry, unsigned supersampling) const
{
  if (supersampling < 1)
  {
    throw std::invalid_argument("ThoraxPhantom::Project: supersampling must be at least 1, got 0");
  }
  if (geometry.NumberOfViews() == 0)
  {
    throw std::invalid_argument("ThoraxPhantom::Project: the projection geometry has no views");
  }
  geometry.Validate();
  geometry.RefusePointSourceOnly("the thorax phantom");

  // Bone through the projector (the exact one by default); its output fixes the stack's layout.
  const Projector::Pointer projector =
    m_BoneProjector ? m_BoneProjector
                    : ProjectorFactory::Create("exact", ProjectorParameters().Set("supersampling", supersampling));
  const auto project = [&](const std::shared_ptr<const CompiledScene> & scene)
  {
    auto filter = VesselProjectionImageFilter::New();
    filter->SetScene(scene);
    filter->SetGeometry(geometry);
    filter->SetProjector(projector);
    if (m_NumberOfWorkUnits > 0)
    {
      filter->SetNumberOfWorkUnits(m_NumberOfWorkUnits);
    }
    filter->Update();
    ImageType::Pointer image = filter->GetOutput();
    image->DisconnectPipeline();
    return image;
  };
  ImageType::Pointer bone = project(m_CompiledBoneScene);
  // The lungs' vessels through the same projector: soft-tissue mass, g/cm², added below.
  const ImageType::Pointer lungVessels = m_CompiledLungVesselScene ? project(m_CompiledLungVesselScene) : nullptr;
  const float * lungVesselBuffer = lungVessels ? lungVessels->GetBufferPointer() : nullptr;

  ImageType::Pointer soft = ImageType::New();
  soft->CopyInformation(bone);
  soft->SetRegions(bone->GetLargestPossibleRegion());
  soft->Allocate();

  const DetectorSpec & detector = geometry.View(0).Detector();
  const std::size_t columns = detector.size[0];
  const std::size_t rows = detector.size[1];
  const std::size_t views = geometry.NumberOfViews();
  const SubPixelGrid rays(supersampling);
  // Bone displaces soft tissue volume for volume: a bone mass thickness t_b is a bone volume
  // fraction times ρ_cortical along the ray, and takes ρ_soft·t_b/ρ_cortical out of the soft tissue.
  const double displaced = m_Options.softTissueDensity / m_Options.corticalBoneDensity;
  float * softBuffer = soft->GetBufferPointer();
  const float * boneBuffer = bone->GetBufferPointer();

  // The texture at every step-th pixel centre of each view (and at the last row and column),
  // interpolated bilinearly below (TextureGridStep).
  const std::size_t step = TextureGridStep(detector);
  const auto nodes = [&](std::size_t pixels) { return (pixels - 1 + step - 1) / step + 1; };
  const std::size_t nodeColumns = nodes(columns);
  const std::size_t nodeRows = nodes(rows);
  const auto nodePixel = [&](std::size_t node, std::size_t pixels) { return std::min(node * step, pixels - 1); };
  std::vector<double> texture(views * nodeRows * nodeColumns);
  const auto textureRow = [&](std::size_t task)
  {
    const std::size_t v = task / nodeRows;
    const std::size_t r = task % nodeRows;
    const ProjectionView & view = geometry.View(v);
    const Eigen::Vector3d source = view.Source();
    for (std::size_t c = 0; c < nodeColumns; ++c)
    {
      const Eigen::Vector3d segment =
        view.PixelCentre(double(nodePixel(c, columns)), double(nodePixel(r, rows))) - source;
      const double length = segment.norm();
      texture[(v * nodeRows + r) * nodeColumns + c] = TextureMass(source, segment / length, length);
    }
  };
  const auto textureAt = [&](std::size_t v, std::size_t i, std::size_t j)
  {
    const std::size_t c = std::min(i / step, nodeColumns - 2 + (nodeColumns == 1));
    const std::size_t r = std::min(j / step, nodeRows - 2 + (nodeRows == 1));
    const std::size_t c1 = std::min(c + 1, nodeColumns - 1);
    const std::size_t r1 = std::min(r + 1, nodeRows - 1);
    const double i0 = double(nodePixel(c, columns));
    const double j0 = double(nodePixel(r, rows));
    const double fi = c1 > c ? (double(i) - i0) / (double(nodePixel(c1, columns)) - i0) : 0;
    const double fj = r1 > r ? (double(j) - j0) / (double(nodePixel(r1, rows)) - j0) : 0;
    const double * t = texture.data() + v * nodeRows * nodeColumns;
    return (1 - fj) * ((1 - fi) * t[r * nodeColumns + c] + fi * t[r * nodeColumns + c1]) +
           fj * ((1 - fi) * t[r1 * nodeColumns + c] + fi * t[r1 * nodeColumns + c1]);
  };
  const auto traceRow = [&](std::size_t task)
  {
    const std::size_t v = task / rows;
    const std::size_t row = task % rows;
    const ProjectionView & view = geometry.View(v);
    const Eigen::Vector3d source = view.Source();
    for (std::size_t i = 0; i < columns; ++i)
    {
      const double pixelTexture = textureAt(v, i, row);
      double sum = 0;
      rays.ForEachRay(i,
                      row,
                      [&](double ii, double jj)
                      {
                        const Eigen::Vector3d segment = view.PixelCentre(ii, jj) - source;
                        const double length = segment.norm();
                        if (length > 0)
                        {
                          sum += std::max(0.0, 0.1 * (OrganMass(source, segment / length, length) + pixelTexture));
                        }
                      });
      const std::size_t index = (v * rows + row) * columns + i;
      const double value =
        sum * rays.Weight() - displaced * boneBuffer[index] + (lungVesselBuffer ? lungVesselBuffer[index] : 0.0);
      softBuffer[index] = static_cast<float>(std::max(0.0, value));
    }
  };
  itk::MultiThreaderBase::Pointer threader = itk::MultiThreaderBase::New();
  if (m_NumberOfWorkUnits > 0)
  {
    threader->SetNumberOfWorkUnits(m_NumberOfWorkUnits);
  }
  threader->ParallelizeArray(
    0, views * nodeRows, [&textureRow](itk::SizeValueType task) { textureRow(task); }, nullptr);
  threader->ParallelizeArray(
    0, views * rows, [&traceRow](itk::SizeValueType task) { traceRow(task); }, nullptr);

  return { soft, bone };
}

} // namespace vdrr
