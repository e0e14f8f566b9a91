#include "vdrrThoraxPhantom.h"

#include "vdrrInputError.h"
#include "vdrrProjectorFactory.h"
#include "vdrrVesselProjectionImageFilter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <numeric>

using namespace vdrr;

namespace
{

ProjectionGeometry
CArmGeometry(double primary, double secondary, unsigned pixels, double spacing)
{
  DetectorSpec detector;
  detector.size = { pixels, pixels };
  detector.spacing = Eigen::Vector2d(spacing, spacing);
  ProjectionGeometry geometry;
  geometry.AddView(ProjectionView::FromCArm("view", CArmAngles { primary, secondary, 1100, 750 }, detector));
  return geometry;
}

/** The mean anatomy, without texture: positions and sizes are the options' own. */
ThoraxOptions
PlainOptions()
{
  ThoraxOptions options;
  options.variation = 0;
  options.textureBumps = 0;
  return options;
}

bool
SameImages(const std::vector<ThoraxPhantom::ImageType::Pointer> & a,
           const std::vector<ThoraxPhantom::ImageType::Pointer> & b)
{
  if (a.size() != b.size())
    return false;
  for (std::size_t m = 0; m < a.size(); ++m)
  {
    const std::size_t n = a[m]->GetLargestPossibleRegion().GetNumberOfPixels();
    if (n != b[m]->GetLargestPossibleRegion().GetNumberOfPixels() ||
        std::memcmp(a[m]->GetBufferPointer(), b[m]->GetBufferPointer(), n * sizeof(float)) != 0)
      return false;
  }
  return true;
}

/** The lung markings alone through the exact projector, g/cm² (the phantom's section length). */
ThoraxPhantom::ImageType::Pointer
LungVesselMass(const ThoraxPhantom & phantom, const ProjectionGeometry & geometry)
{
  SceneGeometryOptions geometryOptions;
  geometryOptions.sectionLength = phantom.Options().boneSectionLength;
  auto filter = VesselProjectionImageFilter::New();
  filter->SetScene(std::make_shared<const CompiledScene>(phantom.LungVesselScene(), geometryOptions));
  filter->SetGeometry(geometry);
  filter->SetProjector(ProjectorFactory::Create("exact", ProjectorParameters().Set("supersampling", 1u)));
  filter->Update();
  return filter->GetOutput();
}

} // namespace

TEST(ThoraxPhantom, MaterialsAndBoneScene)
{
  const ThoraxPhantom phantom(PlainOptions());
  EXPECT_EQ(phantom.Materials(), (std::vector<std::string> { "soft_tissue", "bone" }));
  EXPECT_STREQ(MaterialId(ThoraxMaterial::Bone), "bone");
  const Scene & scene = phantom.BoneScene();
  ASSERT_EQ(scene.objects.size(), 3u);
  EXPECT_EQ(scene.objects[0].name, "trabecular_bone");
  EXPECT_EQ(scene.objects[2].name, "cortical_bone");
  // μ per mm = 0.1 × bone fraction × 1.92: cortical 0.192; trabecular 1.2 g/cm³ is a fifth bone.
  EXPECT_NEAR(*scene.objects[2].mu, 0.192, 1e-12);
  EXPECT_NEAR(*scene.objects[0].mu, 0.1 * 1.92 * (1.2 - 1.0) / (1.92 - 1.0), 1e-12);
  // 12 bodies (shell + core) with 6 posterior parts each, 12 pairs of ribs (cortex + marrow).
  EXPECT_EQ(scene.NumberOfCylinders(), 12u * 8u + 24u * 2u);
  EXPECT_EQ(phantom.VertebralCentres().size(), 12u);
}

TEST(ThoraxPhantom, SoftTissueAlongClosedFormRays)
{
  const ThoraxOptions options = PlainOptions();
  const ThoraxPhantom phantom(options);
  // PA central ray (x = z = 0): between the lungs and below nothing: the body's depth there.
  const double cx = options.bodyCentre.x(), a = options.bodySemiAxes.x(), b = options.bodySemiAxes.y();
  const double depth = 2 * b * std::sqrt(1 - cx * cx / (a * a));
  EXPECT_NEAR(phantom.SoftTissueMassThickness(Eigen::Vector3d(0, 750, 0), Eigen::Vector3d(0, -350, 0)),
              0.1 * options.softTissueDensity * depth,
              1e-9);
  // Through the middle of the left lung, above the dome and beside the heart.
  const double x = cx + options.lungLateralOffset, z = 60;
  const double body = 2 * b * std::sqrt(1 - std::pow((x - cx) / a, 2));
  const double lung =
    2 * options.lungSemiAxes.y() * std::sqrt(1 - std::pow((z - options.lungCentreZ) / options.lungSemiAxes.z(), 2));
  EXPECT_NEAR(phantom.SoftTissueMassThickness(Eigen::Vector3d(x, 750, z), Eigen::Vector3d(x, -350, z)),
              0.1 * (options.softTissueDensity * body - (options.softTissueDensity - options.lungDensity) * lung),
              1e-9);
  // A Gaussian bump alone adds δρ·σ·√(2π) at its centre (the segment spans many σ).
  ThoraxOptions bumpy = options;
  bumpy.textureBumps = 1;
  const ThoraxPhantom textured(bumpy);
  const DensityBump & bump = textured.TextureBumps().front();
  const Eigen::Vector3d from = bump.centre + Eigen::Vector3d(0, 700, 0), to = bump.centre - Eigen::Vector3d(0, 700, 0);
  EXPECT_NEAR(textured.SoftTissueMassThickness(from, to) - phantom.SoftTissueMassThickness(from, to),
              0.1 * bump.density * bump.sigma * std::sqrt(2 * M_PI),
              1e-9);
}

TEST(ThoraxPhantom, PaViewLayoutBoundsAndSpine)
{
  ThoraxPhantom phantom(ThoraxOptions {});
  const unsigned n = 96;
  const double spacing = 1.6; // 154 mm, as the angiograms' detector
  const ProjectionGeometry geometry = CArmGeometry(0, 0, n, spacing);
  const auto images = phantom.Project(geometry);
  ASSERT_EQ(images.size(), 2u);
  for (const auto & image : images)
  {
    const auto size = image->GetLargestPossibleRegion().GetSize();
    EXPECT_EQ(size[0], n);
    EXPECT_EQ(size[1], n);
    EXPECT_EQ(size[2], 1u);
    EXPECT_DOUBLE_EQ(image->GetSpacing()[0], spacing);
    EXPECT_DOUBLE_EQ(image->GetOrigin()[0], -0.5 * (n - 1) * spacing);
    for (std::size_t p = 0; p < std::size_t { n } * n; ++p)
    {
      const float value = image->GetBufferPointer()[p];
      ASSERT_TRUE(std::isfinite(value) && value >= 0) << p;
    }
  }
  const float * soft = images[0]->GetBufferPointer();
  const float * bone = images[1]->GetBufferPointer();
  // Centre: about the chest's depth of water (24 cm), less lung, more or less texture.
  const std::size_t centre = (n / 2) * n + n / 2;
  EXPECT_GT(soft[centre], 18.0);
  EXPECT_LT(soft[centre], 27.0);

  // The spine: project T7's centre; the columns around it carry far more bone than the rest.
  const Eigen::Vector3d t7 = phantom.VertebralCentres()[6];
  const Eigen::Vector3d q = geometry.View(0).ProjectionMatrix() * t7.homogeneous();
  const double column = q.x() / q.z(), row = q.y() / q.z();
  ASSERT_GT(row, 0);
  ASSERT_LT(row, n - 1.0);
  const double magnification = 1100.0 / q.z();
  const double halfWidth = 18 * magnification / spacing; // vertebral radius in pixels
  std::vector<double> columnMean(n, 0);
  for (unsigned j = 0; j < n; ++j)
    for (unsigned i = 0; i < n; ++i)
      columnMean[i] += bone[j * n + i] / n;
  const auto brightest = std::max_element(columnMean.begin(), columnMean.end()) - columnMean.begin();
  EXPECT_LT(std::abs(brightest - column), halfWidth) << "brightest column " << brightest << ", spine at " << column;
  std::vector<double> sorted = columnMean;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_GT(columnMean[static_cast<std::size_t>(std::lround(column))], 3 * sorted[n / 2]);
  // Along T7's row the body's bone thickness is that of about a vertebral body of trabecular bone.
  const double atSpine = bone[static_cast<std::size_t>(std::lround(row)) * n + std::lround(column)];
  EXPECT_GT(atSpine, 1.0);
  EXPECT_LT(atSpine, 6.0);
}

// Project() takes the texture from a coarse grid (TextureGridStep) and the organs ray by ray: it
// equals SoftTissueMassThickness along every pixel's central ray, less the displaced bone, plus
// the lung markings (their own projection), to
// within 2e-3 g/cm² (of about 20; 1% of a bump's amplitude), on a coarse and a fine detector and
// over grids that do and do not fit the step.
TEST(ThoraxPhantom, ProjectEqualsTheRayIntegrals)
{
  ThoraxOptions options;
  options.textureBumps = 64;
  options.textureSigma = Eigen::Vector2d(15, 20); // the sharpest bumps the phantom draws
  ThoraxPhantom phantom(options);
  for (const unsigned n : { 97u, 128u, 509u })
  {
    const ProjectionGeometry geometry = CArmGeometry(25, -15, n, 154.0 / n);
    EXPECT_EQ(phantom.TextureGridStep(geometry.Detector()), n == 97 ? 2u : n == 128 ? 3u : 12u);
    const auto images = phantom.Project(geometry);
    const auto markings = LungVesselMass(phantom, geometry);
    const ProjectionView & view = geometry.View(0);
    const double displaced = options.softTissueDensity / options.corticalBoneDensity;
    double worst = 0;
    for (unsigned j = 0; j < n; ++j)
    {
      for (unsigned i = 0; i < n; ++i)
      {
        const std::size_t p = std::size_t { j } * n + i;
        const double expected =
          std::max(0.0,
                   phantom.SoftTissueMassThickness(view.Source(), view.PixelCentre(i, j)) -
                     displaced * images[1]->GetBufferPointer()[p] + markings->GetBufferPointer()[p]);
        worst = std::max(worst, std::abs(images[0]->GetBufferPointer()[p] - expected));
      }
    }
    EXPECT_LT(worst, 2e-3) << n << " pixels";
    std::cout << n << " pixels: largest difference " << worst << " g/cm²\n";
  }
}

TEST(ThoraxPhantom, DeterministicAndSeeded)
{
  const ProjectionGeometry geometry = CArmGeometry(30, 0, 24, 6.0);
  ThoraxOptions options;
  options.seed = 7;
  const auto a = ThoraxPhantom(options).Project(geometry);
  const auto b = ThoraxPhantom(options).Project(geometry);
  EXPECT_TRUE(SameImages(a, b));
  options.seed = 8;
  const auto c = ThoraxPhantom(options).Project(geometry);
  EXPECT_FALSE(SameImages(a, c));
}

TEST(ThoraxPhantom, IndependentOfWorkUnits)
{
  const ProjectionGeometry geometry = CArmGeometry(-30, 20, 32, 4.8);
  ThoraxPhantom phantom(ThoraxOptions {});
  phantom.SetNumberOfWorkUnits(1);
  const auto one = phantom.Project(geometry, 2);
  phantom.SetNumberOfWorkUnits(5);
  const auto five = phantom.Project(geometry, 2);
  EXPECT_TRUE(SameImages(one, five));
}

TEST(ThoraxPhantom, ScaleGrowsTheChest)
{
  ThoraxOptions small = PlainOptions(), large = PlainOptions();
  large.scale = 1.2;
  const Eigen::Vector3d from(0, 900, 0), to(0, -500, 0);
  EXPECT_NEAR(ThoraxPhantom(large).SoftTissueMassThickness(from, to) /
                ThoraxPhantom(small).SoftTissueMassThickness(from, to),
              1.2,
              1e-9);
  // The heart does not scale.
  EXPECT_EQ(ThoraxPhantom(large).Heart().SemiAxes(), small.heart.semiAxes);
}

TEST(ThoraxPhantom, DrawsTheHeartTheTreesGrowOn)
{
  // The phantom's heart is the generator's epicardium (vdrr::HeartModel): same centre, frame and
  // semi-axes, so the coronaries lie on the heart's shadow.
  const HeartModel heart;
  const ThoraxPhantom phantom(PlainOptions());
  EXPECT_EQ(phantom.Heart().Centre(), heart.centre);
  EXPECT_EQ(phantom.Heart().Axes(), heart.Axes());
  EXPECT_EQ(phantom.Heart().SemiAxes(), heart.semiAxes);
  // Along a ray from the centre, 1 mm short of the model's surface is inside the drawn heart and
  // 1 mm beyond it is outside.
  const Eigen::Vector3d direction = heart.Axes() * Eigen::Vector3d(0.3, 0.8, 0.5).normalized();
  const Eigen::Vector3d local = heart.Axes().transpose() * direction;
  const double onSurface = 1 / local.cwiseQuotient(heart.semiAxes).norm();
  EXPECT_TRUE(phantom.Heart().Contains(heart.centre + (onSurface - 1) * direction));
  EXPECT_FALSE(phantom.Heart().Contains(heart.centre + (onSurface + 1) * direction));
}

TEST(ThoraxPhantom, RejectsBadOptions)
{
  const auto fieldOf = [](const ThoraxOptions & options) -> std::string
  {
    try
    {
      ThoraxPhantom phantom(options);
    }
    catch (const InputError & e)
    {
      return e.Field() + " | " + e.what();
    }
    return "";
  };
  ThoraxOptions o;
  o.scale = -3;
  EXPECT_NE(fieldOf(o).find("thorax.scale | "), std::string::npos);
  EXPECT_NE(fieldOf(o).find("got -3"), std::string::npos);
  o = ThoraxOptions {};
  o.bodySemiAxes.y() = std::nan("");
  EXPECT_EQ(fieldOf(o).rfind("thorax.body_semi_axes[1]", 0), 0u);
  o = ThoraxOptions {};
  o.trabecularBoneDensity = 2.5;
  EXPECT_EQ(fieldOf(o).rfind("thorax.trabecular_bone_density", 0), 0u);
  o = ThoraxOptions {};
  o.ribPairs = 13;
  EXPECT_EQ(fieldOf(o).rfind("thorax.rib_pairs", 0), 0u);
  o = ThoraxOptions {};
  o.corticalShell = 5;
  EXPECT_EQ(fieldOf(o).rfind("thorax.cortical_shell", 0), 0u);
  o = ThoraxOptions {};
  o.heart.longAxis = Eigen::Vector3d::Zero();
  EXPECT_EQ(fieldOf(o).rfind("thorax.heart.long_axis", 0), 0u);
  o = ThoraxOptions {};
  o.lungVesselMinRadius = 2 * o.lungVesselRadius;
  EXPECT_EQ(fieldOf(o).rfind("thorax.lung_vessel_min_radius", 0), 0u);
  o = ThoraxOptions {};
  o.bloodDensity = 0.1;
  EXPECT_EQ(fieldOf(o).rfind("thorax.blood_density", 0), 0u);

  const ThoraxPhantom phantom(PlainOptions());
  EXPECT_THROW(phantom.Project(CArmGeometry(0, 0, 8, 1), 0), std::invalid_argument);
  EXPECT_THROW(phantom.Project(ProjectionGeometry {}), std::invalid_argument);
}

// The lung markings: trees of tubes inside the lungs (not in the heart or below the domes), from
// trunks of lung_vessel_radius down to lung_vessel_min_radius, that add blood in place of lung.
TEST(ThoraxPhantom, LungMarkingsBranchInsideTheLungs)
{
  ThoraxOptions options;
  const ThoraxPhantom phantom(options);
  ASSERT_EQ(phantom.LungVesselScene().objects.size(), 1u);
  const SceneObject & vessels = phantom.LungVesselScene().objects[0];
  ASSERT_TRUE(vessels.mu.has_value());
  EXPECT_NEAR(*vessels.mu, 0.1 * (options.bloodDensity - options.lungDensity), 1e-12);
  std::array<unsigned, 2> perLung { { 0, 0 } };
  double thinnest = 1e9, thickest = 0;
  for (const CylinderSpec & c : vessels.cylinders)
  {
    // Every point but a trunk's first (at the hilum) inside a lung, outside the heart and the domes.
    for (std::size_t k = 1; k < c.trajectory.points.size(); ++k)
    {
      const Eigen::Vector3d & p = c.trajectory.points[k];
      const bool right = phantom.Lungs()[0].Contains(p), left = phantom.Lungs()[1].Contains(p);
      EXPECT_TRUE(right || left) << c.name;
      EXPECT_FALSE(phantom.Heart().Contains(p)) << c.name;
      EXPECT_FALSE(phantom.DiaphragmDomes()[0].Contains(p) || phantom.DiaphragmDomes()[1].Contains(p)) << c.name;
      if (k == c.trajectory.points.size() - 1)
        ++perLung[left ? 1 : 0];
    }
    thinnest = std::min(thinnest, c.radius.Knots().back().second);
    thickest = std::max(thickest, c.radius.MaximumRadius());
  }
  EXPECT_GT(perLung[0], 50u);
  EXPECT_GT(perLung[1], 50u);
  EXPECT_LE(thickest, 1.25 * options.lungVesselRadius); // a trunk's jitter is clamped at 2.5 × 10%
  EXPECT_LT(thinnest, 2 * options.lungVesselMinRadius);
  EXPECT_GE(thinnest, 0.85 * 0.55 * options.lungVesselMinRadius);

  // Without trunks there are no markings, and nothing else changes: the soft-tissue image loses
  // exactly the markings' projection, the bone image nothing.
  const ProjectionGeometry geometry = CArmGeometry(0, 0, 64, 4.0);
  const auto with = phantom.Project(geometry);
  ThoraxOptions none = options;
  none.lungVesselTrunks = 0;
  const ThoraxPhantom plain(none);
  EXPECT_TRUE(plain.LungVesselScene().objects.empty());
  const auto without = plain.Project(geometry);
  const auto markings = LungVesselMass(phantom, geometry);
  double largest = 0, worst = 0;
  for (std::size_t p = 0; p < 64 * 64; ++p)
  {
    EXPECT_EQ(with[1]->GetBufferPointer()[p], without[1]->GetBufferPointer()[p]);
    largest = std::max(largest, double(markings->GetBufferPointer()[p]));
    worst = std::max(worst,
                     std::abs(double(with[0]->GetBufferPointer()[p]) - without[0]->GetBufferPointer()[p] -
                              markings->GetBufferPointer()[p]));
  }
  EXPECT_GT(largest, 0.3); // a trunk seen across: about 2 × 4.5 mm of blood in place of lung
  EXPECT_LT(worst, 1e-4);
}

// No box corners: a vertebral body is waisted and its end plates' rims are rounded, its core follows
// it a shell inside; a rib is narrow at its neck and its bone fades toward the costal cartilage.
TEST(ThoraxPhantom, BonesHaveRoundedRimsAndTaperingRibs)
{
  const ThoraxOptions options = PlainOptions();
  const ThoraxPhantom phantom(options);
  const auto find = [&](const std::string & name) -> const CylinderSpec &
  {
    for (const SceneObject & object : phantom.BoneScene().objects)
      for (const CylinderSpec & c : object.cylinders)
        if (c.name == name)
          return c;
    throw std::runtime_error("no cylinder " + name);
  };
  const CylinderSpec & body = find("T6_body");
  const CylinderSpec & core = find("T6_core");
  const double widest = body.radius.MaximumRadius();
  const double height = (body.trajectory.p1 - body.trajectory.p0).norm();
  EXPECT_LT(body.radius.Evaluate(0.5), widest);              // the waist
  EXPECT_LT(body.radius.Evaluate(0), widest - 0.1 * height); // the rim rounded off
  EXPECT_NEAR(body.radius.Evaluate(0), body.radius.Evaluate(1), 1e-12);
  EXPECT_NEAR(core.radius.Evaluate(0.5), body.radius.Evaluate(0.5) - options.corticalShell, 1e-9);
  // At the same height (the core is 2 shells shorter), a shell inside the body, to the knots' linear
  // interpolation.
  for (double s = 0; s <= 1; s += 0.05)
  {
    const double z = options.corticalShell + s * (height - 2 * options.corticalShell);
    EXPECT_LT(core.radius.Evaluate(s), body.radius.Evaluate(z / height) - 0.5 * options.corticalShell) << s;
  }

  const CylinderSpec & rib = find("rib6_left");
  ASSERT_TRUE(rib.muScale.has_value());
  EXPECT_NEAR(rib.radius.Evaluate(0), 0.7 * rib.radius.MaximumRadius(), 1e-9);
  EXPECT_DOUBLE_EQ(rib.muScale->Evaluate(0.3), 1.0);
  EXPECT_LT(rib.muScale->Evaluate(1), 0.3);
}
