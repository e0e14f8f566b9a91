// A tree written by the project to .tre, SWC and CSV renders as the scene it came from.
//
// Tolerance: relative L1 < 1e-3 against the exact projector's render of the scene.json. The files
// hold the scene's centrelines sampled at its own arc-length table (a point every section length d
// along each curve, with the radius there), so reading them back slices into sections with the
// same end centres and radii; what differs is the curve between those points (the centripetal
// Catmull-Rom chain instead of the Hermite cubic), which moves only the end normals of the sections
// (tangent error O(d²κ²)) and, for .tre, 32-bit float positions (< 4e-6 mm). Both are orders below
// 1e-3 of the line integrals; a lost or doubled junction (exactly-once broken) or a wrong radius
// would be several per cent.
#include "vdrrExactProjector.h"
#include "vdrrProjectionErrors.h"
#include "vdrrVesselFormats.h"
#include "vdrrViewsJson.h"

#include "itkMultiThreaderBase.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

using namespace vdrr;

namespace
{

const std::string Formats = VDRR_DATA_DIR "/Formats";

std::vector<float>
Render(const Scene & scene, const ProjectionGeometry & geometry)
{
  const CompiledScene compiled(scene, SceneGeometryOptions {});
  const auto & d = geometry.View(0).Detector();
  std::vector<float> image(static_cast<std::size_t>(d.size[0]) * d.size[1] * geometry.NumberOfViews(), 0.0f);
  auto threader = itk::MultiThreaderBase::New();
  ProjectionTarget target;
  target.lineIntegrals = image.data();
  target.threader = threader;
  ExactProjector::New()->Project(compiled, geometry, target);
  return image;
}

class FormatsRender : public ::testing::TestWithParam<std::string>
{
};

TEST_P(FormatsRender, SameImageAsTheSceneJson)
{
  const ProjectionGeometry geometry = ReadViewsFile(Formats + "/branching-tree.views.json");
  const auto & d = geometry.View(0).Detector();
  const SceneFile reference = ReadVesselFile(Formats + "/branching-tree.scene.json");
  const auto expected = Render(reference.scene, geometry);
  // The vessels are really there and in view.
  double total = 0;
  for (float p : expected)
  {
    total += p;
  }
  ASSERT_GT(total, 100.0);

  const SceneFile imported = ReadVesselFile(Formats + "/branching-tree." + GetParam());
  ASSERT_EQ(imported.scene.objects.size(), 1u);
  EXPECT_DOUBLE_EQ(*imported.scene.objects[0].mu, DefaultVesselMu);
  EXPECT_EQ(imported.scene.objects[0].cylinders.size(), reference.scene.objects[0].cylinders.size());
  const auto image = Render(imported.scene, geometry);
  const ProjectionErrors errors =
    CompareProjections(image.data(), expected.data(), d.size[0], d.size[1], geometry.NumberOfViews());
  std::cout << GetParam() << ": " << errors << '\n';
  EXPECT_LT(errors.relativeL1, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Samples, FormatsRender, ::testing::Values("tre", "swc", "csv"));

TEST(FormatsSamples, AreWhatTheWritersGiveToday)
{
  const SceneFile reference = ReadVesselFile(Formats + "/branching-tree.scene.json");
  const auto read = [](const std::string & file)
  {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(SwcText(reference.scene), read(Formats + "/branching-tree.swc"));
  EXPECT_EQ(CsvText(reference.scene), read(Formats + "/branching-tree.csv"));
}

} // namespace
