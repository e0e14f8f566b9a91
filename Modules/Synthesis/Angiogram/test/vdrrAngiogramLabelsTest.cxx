// Criterion 4 of issue 4: the labels line up with the image. The projected centrelines must lie on
// the vessel mask and on the ridge of the vessels' path length (where the vessels are darkest).
#include "vdrrAngiogramRenderer.h"
#include "vdrrAngiogramTestViews.h"
#include "vdrrCentrelineProjection.h"
#include "vdrrContrastBolus.h"
#include "vdrrSceneJson.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

struct Stack
{
  const float * data;
  long columns, rows;
  /** Bilinear, 0 outside. */
  double At(double i, double j) const
  {
    const long i0 = static_cast<long>(std::floor(i));
    const long j0 = static_cast<long>(std::floor(j));
    const double fi = i - i0;
    const double fj = j - j0;
    double v = 0;
    for (int dj = 0; dj <= 1; ++dj)
      for (int di = 0; di <= 1; ++di)
      {
        const long x = i0 + di;
        const long y = j0 + dj;
        if (x >= 0 && y >= 0 && x < columns && y < rows)
          v += (di ? fi : 1 - fi) * (dj ? fj : 1 - fj) * data[y * columns + x];
      }
    return v;
  }
};

} // namespace

TEST(AngiogramLabels, CentrelinesLieOnTheMaskAndOnThePathLengthRidge)
{
  const auto file = vdrr::ReadSceneFile(std::string(VDRR_DATA_DIR) + "/Scenes/lca.scene.json");
  const vdrr::Scene vessels = vdrr::FillWithContrast(file.scene, 300);
  const vdrr::CompiledScene compiled(vessels, {});
  const vdrr::ProjectionGeometry geometry = vdrr::test::CoronaryViews(256, 0.6);
  vdrr::AngiogramParameters parameters;
  parameters.anatomy = false;
  parameters.supersampling = 1;
  const vdrr::AngiogramRenderer renderer(parameters, geometry);
  const auto frame = renderer.Render(compiled, true);
  const long columns = 256;
  const long rows = 256;

  std::size_t onMask = 0, tested = 0, onRidge = 0, ridgeTested = 0;
  for (unsigned v = 0; v < geometry.NumberOfViews(); ++v)
  {
    const std::int32_t * labels = frame.labels->GetBufferPointer() + v * columns * rows;
    const Stack iodine { frame.iodine->GetBufferPointer() + v * columns * rows, columns, rows };
    for (const auto & line : vdrr::ProjectCentrelines(compiled, geometry.View(v)))
    {
      for (std::size_t k = 1; k + 1 < line.pixels.size(); ++k)
      {
        const Eigen::Vector2d p = line.pixels[k];
        const double r = line.radiusPixels[k];
        const long i = std::lround(p.x());
        const long j = std::lround(p.y());
        const long margin = static_cast<long>(std::ceil(3 * r)) + 3;
        if (i < margin || j < margin || i >= columns - margin || j >= rows - margin)
        {
          continue;
        }
        // The pixel nearest the centreline is less than 0.71 px from it: its ray meets the lumen
        // whenever the projected radius is larger than that.
        if (r >= 0.75)
        {
          ++tested;
          onMask += labels[j * columns + i] >= 0 ? 1 : 0;
        }
        // The ridge: across an isolated stretch of vessel, the path length peaks on the centreline.
        // Isolated: only this cylinder or background within three radii (no crossing, no junction),
        // and not foreshortened (the projected step is at least a quarter of the 3-D one).
        const Eigen::Vector2d along = line.pixels[k + 1] - line.pixels[k - 1];
        const double step3d = line.distanceMm[k + 1] - line.distanceMm[k - 1];
        const double projectedStep = along.norm() * geometry.View(v).Detector().spacing.x();
        if (r < 1.0 || projectedStep < 0.25 * step3d * 1.2)
        {
          continue;
        }
        bool isolated = true;
        for (long y = j - margin; y <= j + margin && isolated; ++y)
          for (long x = i - margin; x <= i + margin && isolated; ++x)
            isolated = labels[y * columns + x] == line.cylinder || labels[y * columns + x] < 0;
        if (!isolated)
        {
          continue;
        }
        const Eigen::Vector2d normal = Eigen::Vector2d(-along.y(), along.x()).normalized();
        double best = -1, bestOffset = 0;
        for (double t = -2 * r; t <= 2 * r; t += 0.05)
        {
          const double value = iodine.At(p.x() + t * normal.x(), p.y() + t * normal.y());
          if (value > best)
          {
            best = value;
            bestOffset = t;
          }
        }
        ++ridgeTested;
        onRidge += std::abs(bestOffset) <= 1.0 ? 1 : 0;
      }
    }
  }
  std::cout << "centreline samples on the mask: " << onMask << " of " << tested
            << "; at the path-length ridge within 1 px: " << onRidge << " of " << ridgeTested << '\n';
  ASSERT_GT(tested, 1000u);
  ASSERT_GT(ridgeTested, 300u);
  EXPECT_EQ(onMask, tested);
  EXPECT_EQ(onRidge, ridgeTested);
}

TEST(AngiogramLabels, DepthIsTheFrontOfTheLumenOnTheCentreline)
{
  const auto file = vdrr::ReadSceneFile(std::string(VDRR_DATA_DIR) + "/Scenes/lca.scene.json");
  const vdrr::CompiledScene compiled(vdrr::FillWithContrast(file.scene, 300), {});
  const vdrr::ProjectionGeometry geometry = vdrr::test::CoronaryViews(256, 0.6);
  vdrr::AngiogramParameters parameters;
  parameters.anatomy = false;
  const vdrr::AngiogramRenderer renderer(parameters, geometry);
  const auto frame = renderer.Render(compiled, true);
  // Where the pixel nearest a centreline point is labelled with that point's cylinder, the depth
  // (distance from the source along the ray) is the front of its lumen.
  std::size_t checked = 0, across = 0;
  for (const auto & line : vdrr::ProjectCentrelines(compiled, geometry.View(0)))
  {
    for (std::size_t k = 0; k < line.pixels.size(); ++k)
    {
      const long i = std::lround(line.pixels[k].x());
      const long j = std::lround(line.pixels[k].y());
      if (i < 0 || j < 0 || i >= 256 || j >= 256)
        continue;
      const std::size_t index = static_cast<std::size_t>(j * 256 + i);
      if (frame.labels->GetBufferPointer()[index] != line.cylinder)
        continue;
      // The pixel-centre ray passes within 0.71 px of the centreline point; its first vessel point is
      // at most a radius in front of that point and not behind it, up to that offset (1 mm here).
      const double depth = frame.depth->GetBufferPointer()[index];
      const double distance = (line.points[k] - geometry.View(0).Source()).norm();
      EXPECT_LE(depth, distance + 1.0);
      // Where the vessel runs across the ray (at 60° or more to it), the ray enters its lumen at
      // most r/sin 60° before the axis; a foreshortened vessel may be entered anywhere along it.
      if (k > 0 && k + 1 < line.points.size())
      {
        const Eigen::Vector3d tangent = (line.points[k + 1] - line.points[k - 1]).normalized();
        const Eigen::Vector3d ray = (line.points[k] - geometry.View(0).Source()).normalized();
        if (std::abs(tangent.dot(ray)) <= 0.5)
        {
          EXPECT_GE(depth, distance - 1.16 * line.radiusMm[k] - 1.0);
          ++across;
        }
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 200u);
  EXPECT_GT(across, 100u);
}
