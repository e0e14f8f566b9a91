#include "vdrrGuidingCatheter.h"

#include "vdrrAngiogramSettingsKeys.h"
#include "vdrrContrastBolus.h"
#include "vdrrDeviceTube.h"
#include "vdrrMaterials.h"
#include "vdrrValueRange.h"

#include <cmath>
#include <stdexcept>

namespace vdrr
{

namespace
{

constexpr double Pi = 3.14159265358979323846;

/** Millimetres per French. */
constexpr double MmPerFrench = 1.0 / 3.0;

Eigen::Vector3d
Perpendicular(const Eigen::Vector3d & v, const Eigen::Vector3d & to)
{
  Eigen::Vector3d p = v - v.dot(to) * to;
  if (p.norm() < 1e-3)
  {
    p = to.unitOrthogonal();
  }
  return p.normalized();
}

} // namespace

void
CatheterParameters::Validate() const
{
  RequireAngiogramSetting("devices.catheter_french", french);
  RequireInRange("catheter.lumen_fraction", lumenFraction, ValueRange::LeftOpen(0, 1), "a fraction", "");
  RequireInRange("catheter.braid_fraction", braidFraction, ValueRange::Closed(0, 1), "a fraction", "");
  RequireInRange("catheter.engagement_mm", engagementMm, ValueRange::Closed(0, 20), "a length", "mm");
  RequireInRange("catheter.ascending_length_mm", ascendingLengthMm, ValueRange::Closed(60, 300), "a length", "mm");
  RequireInRange("catheter.descending_length_mm", descendingLengthMm, ValueRange::Closed(0, 600), "a length", "mm");
  RequireAngiogramSetting("devices.contrast_reflux", reflux);
}

AorticRootFrame
AorticRoot(const Eigen::Vector3d & ostium, const Eigen::Vector3d & direction)
{
  AorticRootFrame frame;
  frame.ascending = Eigen::Vector3d(-0.25, -0.2, 1).normalized();
  // Across the aortic root, away from the ostium, square to the ascending aorta.
  frame.across = Perpendicular(direction.normalized(), frame.ascending);
  frame.centre = ostium - 15 * frame.across;
  return frame;
}

std::vector<Eigen::Vector3d>
CatheterCentreline(const Eigen::Vector3d & ostium,
                   const Eigen::Vector3d & direction,
                   const CatheterParameters & catheter)
{
  const Eigen::Vector3d d = direction.normalized();
  // The ascending aorta leaves the aortic root upward, to the patient's right (−x) and forward
  // (−y); the arch carries it back (+y) and to the left (+x); the descending aorta runs down (−z).
  const Eigen::Vector3d up(0, 0, 1);
  const AorticRootFrame aorta = AorticRoot(ostium, d);
  const Eigen::Vector3d & ascending = aorta.ascending;
  const Eigen::Vector3d & across = aorta.across;
  const Eigen::Vector3d & root = aorta.centre;
  const Eigen::Vector3d arch = Eigen::Vector3d(0.45, 1, 0).normalized(); // horizontal

  std::vector<Eigen::Vector3d> points;
  points.emplace_back(ostium + catheter.engagementMm * d);
  points.emplace_back(ostium - 5 * d);
  // The secondary curve rests on the aortic wall opposite the ostium, then the shaft climbs.
  points.emplace_back(root - 6 * across + 12 * ascending);
  points.emplace_back(root - 4 * across + 35 * ascending);
  for (double s = 60; s < catheter.ascendingLengthMm; s += 25)
  {
    points.emplace_back(root + s * ascending);
  }
  // The arch: a half circle of radius 32 mm in the vertical plane through `arch`, from the top of
  // the ascending aorta to the top of the descending one, in steps of 30 degrees (16.6 mm chords).
  const double radius = 32;
  const Eigen::Vector3d top = root + catheter.ascendingLengthMm * ascending;
  const Eigen::Vector3d centre = top + radius * arch;
  for (int step = 0; step <= 6; ++step)
  {
    const double theta = step * Pi / 6;
    points.emplace_back(centre - radius * std::cos(theta) * arch + radius * std::sin(theta) * up);
  }
  const Eigen::Vector3d descending = points.back();
  for (double s = 35; s <= catheter.descendingLengthMm; s += 35)
  {
    points.emplace_back(descending - s * up);
  }
  return points;
}

std::vector<SceneObject>
GuidingCatheter(const Scene & vessels, int rootCylinder, const CatheterParameters & catheter, double iodineMgPerMl)
{
  catheter.Validate();
  if (rootCylinder < 0)
  {
    throw std::invalid_argument("GuidingCatheter: no root cylinder " + std::to_string(rootCylinder));
  }
  const std::shared_ptr<const Trajectory> root = MakeTrajectory(vessels.Cylinder(rootCylinder).trajectory);
  const std::vector<Eigen::Vector3d> centreline = CatheterCentreline(root->Evaluate(0), root->Derivative(0), catheter);

  const double outer = 0.5 * catheter.french * MmPerFrench;
  return {
    DeviceTube(CatheterLumenName,
               Material::Iodine,
               IodineMassThicknessPerMm * iodineMgPerMl,
               centreline,
               catheter.lumenFraction * outer),
    // The wall: the outer tube less the lumen, which the lumen's higher priority takes out.
    DeviceTube(CatheterWallName,
               Material::Iron,
               MetalMassThicknessPerMm(Material::Iron, catheter.braidFraction),
               centreline,
               outer),
  };
}

} // namespace vdrr
