// VTK polyline centrelines (vdrrVtkFormat.cxx): every flavour of Testing/Data/vtk (written by its
// make_vtk_samples.py) reads as the same tree, and bad files give one-line errors.
#include "vdrrVesselFormats.h"

#include "vdrrInputError.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace
{
using namespace vdrr;

const std::string Samples = std::string(VDRR_TEST_DATA_DIR) + "/vtk/";

Scene
Read(const std::string & file, VesselReadOptions options = {})
{
  std::vector<std::string> warnings;
  options.warning = [&](const std::string & line) { warnings.push_back(line); };
  const Scene scene = ReadVesselFile(file, options).scene;
  // Every sample repeats one point, as real files do: merged, and said once.
  EXPECT_EQ(warnings.size(), 1u) << file;
  if (!warnings.empty())
  {
    EXPECT_NE(warnings[0].find("merged 1 repeated consecutive point (the first at line 1, point 9)"), std::string::npos)
      << warnings[0];
  }
  return scene;
}

std::string
ErrorOf(const std::string & file, const std::string & text, const VesselReadOptions & options = {})
{
  std::ofstream(file, std::ios::binary) << text;
  try
  {
    ReadVesselFile(file, options);
  }
  catch (const InputError & e)
  {
    return e.what();
  }
  return "no error";
}

std::string
SampleText(const std::string & name)
{
  std::ifstream in(Samples + name, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(VtkReader, EveryFlavourReadsAsTheSameTree)
{
  const Scene reference = Read(Samples + "centrelines-ascii.vtk");
  ASSERT_EQ(reference.objects.size(), 1u);
  const SceneObject & tree = reference.objects[0];
  ASSERT_EQ(tree.cylinders.size(), 2u);
  EXPECT_EQ(tree.cylinders[0].name, "line-0");
  EXPECT_EQ(tree.cylinders[0].trajectory.points.size(), 16u);
  EXPECT_EQ(tree.cylinders[1].trajectory.points.size(), 15u); // 16 given, one repeat merged
  // The first point and radius of the VMTK-style sample: the inlet, in scanner coordinates.
  EXPECT_EQ(tree.cylinders[0].trajectory.points[0], Eigen::Vector3d(-42, 165, -88));
  EXPECT_DOUBLE_EQ(tree.cylinders[0].trajectory.pointRadii[0], 1.8);
  EXPECT_DOUBLE_EQ(*tree.mu, DefaultVesselMu);

  for (const char * name : { "centrelines-binary.vtk",
                             "centrelines-51-ascii.vtk",
                             "centrelines-ascii.vtp",
                             "centrelines-binary.vtp",
                             "centrelines-binary-zlib.vtp",
                             "centrelines-appended-zlib-uint64.vtp" })
  {
    SCOPED_TRACE(name);
    const Scene scene = Read(Samples + name);
    ASSERT_EQ(scene.objects.size(), 1u);
    ASSERT_EQ(scene.objects[0].cylinders.size(), 2u);
    // The appended sample stores its points as 32-bit floats, as VMTK often does.
    const double tolerance = std::string(name).find("appended") != std::string::npos ? 1e-5 : 0;
    for (std::size_t c = 0; c < 2; ++c)
    {
      const auto & a = tree.cylinders[c].trajectory;
      const auto & b = scene.objects[0].cylinders[c].trajectory;
      ASSERT_EQ(a.points.size(), b.points.size());
      for (std::size_t k = 0; k < a.points.size(); ++k)
      {
        EXPECT_LE((a.points[k] - b.points[k]).cwiseAbs().maxCoeff(), tolerance) << c << ' ' << k;
        EXPECT_EQ(a.pointRadii[k], b.pointRadii[k]) << c << ' ' << k;
      }
    }
  }
}

TEST(VtkReader, TheRadiusArrayCanBeNamed)
{
  VesselReadOptions options;
  options.radiusArray = "Abscissas"; // any positive one-component point array
  const std::string file = std::filesystem::temp_directory_path() / "vdrr-vtk-abscissa.vtk";
  std::string text = SampleText("centrelines-ascii.vtk");
  // Abscissas start at 0, which is no radius: the error names the point, the array and the value.
  EXPECT_NE(ErrorOf(file, text, options).find("line 0, point 0, Abscissas: expected a positive radius, got 0"),
            std::string::npos);
}

TEST(VtkReader, ErrorsNameTheFileTheSectionAndTheValue)
{
  const std::string dir = std::filesystem::temp_directory_path() / "vdrr-vtk-errors";
  std::filesystem::create_directories(dir);
  const std::string ascii = SampleText("centrelines-ascii.vtk");
  struct Case
  {
    std::string name;
    std::string text;
    std::string expected;
    VesselReadOptions options;
  };
  std::vector<Case> cases;
  {
    VesselReadOptions missing;
    missing.radiusArray = "Radius";
    cases.push_back({ "named.vtk",
                      ascii,
                      "point data: no point array \"Radius\"; the file has Abscissas, MaximumInscribedSphereRadius; "
                      "name one with --radius-array",
                      missing });
  }
  std::string noRadius = ascii;
  noRadius.replace(noRadius.find("MaximumInscribedSphereRadius"), 28, "Thickness");
  cases.push_back({ "no-radius.vtk", noRadius, "no radius array (MaximumInscribedSphereRadius, Radius)", {} });
  cases.push_back({ "not-vtk.vtk", "hello\n", "line 1: expected \"# vtk DataFile Version ...\"", {} });
  std::string grid = ascii;
  grid.replace(grid.find("POLYDATA"), 8, "STRUCTURED_GRID");
  cases.push_back({ "grid.vtk", grid, "DATASET: expected DATASET POLYDATA", {} });
  std::string badId = ascii;
  badId.replace(badId.find("\n16 0 1 2"), 9, "\n16 0 99 2");
  cases.push_back({ "bad-id.vtk", badId, "line 0, point 1: point id 99 is not one of the 32 points", {} });
  std::string nan = ascii;
  nan.replace(nan.find("-42.0"), 5, "nan");
  cases.push_back({ "nan.vtk", nan, "POINTS: value 0: expected a finite number, got nan", {} });
  const std::string binary = SampleText("centrelines-binary.vtk");
  cases.push_back({ "cut.vtk", binary.substr(0, binary.size() / 3), "the file ends inside its", {} });
  const std::string vtp = SampleText("centrelines-binary-zlib.vtp");
  std::string corrupt = vtp;
  corrupt[corrupt.find("format=\"binary\">") + 30] = '!';
  cases.push_back({ "corrupt.vtp", corrupt, "PointData.MaximumInscribedSphereRadius: not valid base64", {} });
  std::string image = SampleText("centrelines-ascii.vtp");
  image.replace(image.find("type=\"PolyData\""), 15, "type=\"ImageData\"");
  cases.push_back({ "image.vtp", image, "VTKFile.type: expected PolyData", {} });
  cases.push_back({ "broken.vtp", "<VTKFile type=\"PolyData\"><PolyData>", "not a readable XML file", {} });
  for (const Case & c : cases)
  {
    const std::string file = dir + "/" + c.name;
    const std::string message = ErrorOf(file, c.text, c.options);
    EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message << "\n  expected " << c.expected;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(VtkReader, IsReadNotWritten)
{
  EXPECT_EQ(VesselFormatOf("a/B.VTK"), VesselFormat::Vtk);
  EXPECT_EQ(VesselFormatOf("b.vtp"), VesselFormat::Vtp);
  EXPECT_THROW(WriteVesselFile(SceneFile {}, "out.vtp"), InputError);
}

} // namespace
