// The material seam (issue 9): adding a material is one MaterialLibrary::Register call. A material
// made up here, and nowhere else, is named by one object of a scene and water by another; the exact
// projector, through VesselProjectionImageFilter, gives each its stack, which must match the closed
// form of a straight cylinder and add up to the total; PolychromaticTransmissionImageFilter then
// combines the two stacks by name, which must match Beer–Lambert worked by hand at one energy.

#include "vdrrGeneralizedCylinder.h"
#include "vdrrMaterialLibrary.h"
#include "vdrrPolychromaticTransmissionImageFilter.h"
#include "vdrrProjectionGeometry.h"
#include "vdrrProjectorFactory.h"
#include "vdrrVesselProjectionImageFilter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace
{

/** The test-only material: a made-up table, whose μ/ρ at 60 keV (a grid point) is 0.31 cm²/g. */
const std::string Plastic = "seam_test_plastic";
constexpr double PlasticEnergiesKeV[] = { 20, 60, 100 };
constexpr double PlasticMassAttenuation[] = { 1.9, 0.31, 0.17 };
constexpr double PlasticAt60 = 0.31;
/** NIST's μ/ρ of liquid water at 60 keV (a grid point of its table), cm²/g. */
constexpr double WaterAt60 = 0.2059;

/** A straight tube of constant radius and a material, its μ a density in g/cm³ times 0.1 per mm,
 * so that its line integral is a mass thickness in g/cm². */
struct Tube
{
  std::string material;
  double density;
  Eigen::Vector3d centre, axis;
  double radius;

  double Mu() const { return 0.1 * density; }

  vdrr::SceneObject Object() const
  {
    vdrr::CylinderSpec cylinder;
    cylinder.name = material + "_tube";
    cylinder.trajectory.p0 = centre - 40 * axis;
    cylinder.trajectory.p1 = centre + 40 * axis;
    cylinder.trajectory.t0 = cylinder.trajectory.t1 = 80 * axis;
    cylinder.radius = vdrr::RadiusProfile(radius);
    vdrr::SceneObject object;
    object.name = material;
    object.mu = Mu();
    object.material = material;
    object.cylinders = { cylinder };
    return object;
  }

  /** The closed form along a ray from `source` in unit direction d: 2·μ·√(r² − b²)/sin θ, with b the
   * distance between the ray and the axis and θ their angle (side-on, sin θ = 1, it is
   * 2·μ·√(r² − b²)). The tube is long enough that the rays the test traces never reach its ends. */
  double LineIntegral(const Eigen::Vector3d & source, const Eigen::Vector3d & d) const
  {
    const Eigen::Vector3d m = d.cross(axis);
    const double b = std::abs((centre - source).dot(m)) / m.norm();
    return b < radius ? 2 * Mu() * std::sqrt(radius * radius - b * b) / m.norm() : 0.0;
  }
};

TEST(MaterialSeam, AMaterialRegisteredInATestIsProjectedAndCombinedByName)
{
  vdrr::MaterialLibrary::Register(
    Plastic, vdrr::AttenuationTable { PlasticEnergiesKeV, PlasticMassAttenuation, std::size(PlasticEnergiesKeV) });

  // The test material's tube along x above water's along y, crossing in the projection but 6 mm
  // apart in depth, both a little oblique to the detector's axes.
  const Tube plastic { Plastic, 1.2, { 0.2, -0.1, 3 }, Eigen::Vector3d(1, 0.1, 0).normalized(), 1.5 };
  const Tube water { "water", 1.0, { -0.3, 0.4, -3 }, Eigen::Vector3d(-0.15, 1, 0).normalized(), 2.0 };
  vdrr::Scene scene;
  scene.objects = { plastic.Object(), water.Object() };
  auto compiled = std::make_shared<const vdrr::CompiledScene>(scene, vdrr::SceneGeometryOptions {});
  ASSERT_EQ(compiled->Materials(), (std::vector<std::string> { Plastic, "water" }));

  // Source 800 mm above the tubes, a 48 × 40 detector of 0.2 mm pixels 1200 mm from it.
  const Eigen::Vector3d source(0.1, 0.05, 800);
  vdrr::DetectorSpec detector;
  detector.size = { 48, 40 };
  detector.spacing = Eigen::Vector2d(0.2, 0.2);
  const Eigen::Vector3d origin(-0.2 * 23.5, -0.2 * 19.5, -400);
  const vdrr::ProjectionView view = vdrr::ProjectionView::FromExplicit(
    "above", source, origin, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), detector);
  ASSERT_NO_THROW(view.Validate());

  auto projection = vdrr::VesselProjectionImageFilter::New();
  projection->SetScene(compiled);
  projection->SetGeometry(vdrr::ProjectionGeometry({ view }));
  projection->SetProjector(vdrr::ProjectorFactory::Create("exact"));
  projection->ComputeMaterialStacksOn();
  projection->SetNumberOfWorkUnits(2);
  projection->Update();
  ASSERT_EQ(projection->GetNumberOfMaterialStackOutputs(), 2u);
  const float * total = projection->GetOutput()->GetBufferPointer();
  const float * plasticStack = projection->GetMaterialStackOutput(0)->GetBufferPointer();
  const float * waterStack = projection->GetMaterialStackOutput(1)->GetBufferPointer();

  // Each stack is its tube's closed form; the two add up to the total.
  int plasticOnly = 0, waterOnly = 0, both = 0;
  for (unsigned j = 0; j < 40; ++j)
  {
    for (unsigned i = 0; i < 48; ++i)
    {
      const std::size_t pixel = j * 48 + i;
      const Eigen::Vector3d d = (view.PixelCentre(i, j) - source).normalized();
      const double expectedPlastic = plastic.LineIntegral(source, d);
      const double expectedWater = water.LineIntegral(source, d);
      EXPECT_NEAR(
        plasticStack[pixel], expectedPlastic, 1e-6 * expectedPlastic + 1e-6 * 2 * plastic.Mu() * plastic.radius)
        << "pixel " << i << ", " << j;
      EXPECT_NEAR(waterStack[pixel], expectedWater, 1e-6 * expectedWater + 1e-6 * 2 * water.Mu() * water.radius)
        << "pixel " << i << ", " << j;
      const double sum = static_cast<double>(plasticStack[pixel]) + waterStack[pixel];
      EXPECT_NEAR(total[pixel], sum, 1e-6 * sum) << "pixel " << i << ", " << j;
      plasticOnly += expectedPlastic > 0 && expectedWater == 0 ? 1 : 0;
      waterOnly += expectedWater > 0 && expectedPlastic == 0 ? 1 : 0;
      both += expectedPlastic > 0 && expectedWater > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(plasticOnly, 100);
  EXPECT_GT(waterOnly, 100);
  EXPECT_GT(both, 100);

  // The physics takes the stacks by the scene's material names. At 60 keV alone, Beer–Lambert:
  // T = exp(−(μ/ρ)_plastic·t_plastic − (μ/ρ)_water·t_water), the thicknesses from the closed form.
  using StackType = vdrr::VesselProjectionImageFilter::OutputImageType;
  auto physics = vdrr::PolychromaticTransmissionImageFilter<StackType>::New();
  physics->SetSpectrum(vdrr::Spectrum::Monochromatic(60));
  for (unsigned m = 0; m < projection->GetNumberOfMaterialStackOutputs(); ++m)
  {
    physics->SetMaterialInput(m, projection->GetMaterialStackOutput(m), compiled->Materials()[m]);
  }
  physics->Update();
  const float * transmission = physics->GetOutput()->GetBufferPointer();
  for (unsigned j = 0; j < 40; ++j)
  {
    for (unsigned i = 0; i < 48; ++i)
    {
      const Eigen::Vector3d d = (view.PixelCentre(i, j) - source).normalized();
      const double expected =
        std::exp(-PlasticAt60 * plastic.LineIntegral(source, d) - WaterAt60 * water.LineIntegral(source, d));
      EXPECT_NEAR(transmission[j * 48 + i], expected, 1e-6) << "pixel " << i << ", " << j;
    }
  }
}

} // namespace
