#include "vdrrVesselProjectionImageFilter.h"
#include "vdrrIntensity.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrProjectorTestScenes.h"

#include "itkCommand.h"
#include "itkImageRegionConstIterator.h"

#include <cmath>
#include <gtest/gtest.h>
#include <sstream>

using namespace vdrr;
using namespace vdrr::test;

namespace
{
std::shared_ptr<const CompiledScene>
Branching()
{
  SceneGeometryOptions o;
  o.sectionLength = 0.5;
  return std::make_shared<const CompiledScene>(BranchingUnion(), o);
}

ProjectionGeometry
TwoViews()
{
  DetectorSpec detector;
  detector.size = { 48, 40 };
  detector.spacing = Eigen::Vector2d(1.0, 1.25);
  CArmAngles a;
  a.primaryDeg = -30;
  CArmAngles b;
  b.primaryDeg = 60;
  b.secondaryDeg = 15;
  return ProjectionGeometry(
    { ProjectionView::FromCArm("RAO30", a, detector), ProjectionView::FromCArm("LAO60CRA15", b, detector) });
}
} // namespace

TEST(VesselProjectionImageFilter, OutputInformationDescribesTheStack)
{
  auto filter = VesselProjectionImageFilter::New();
  filter->SetScene(Branching());
  filter->SetGeometry(TwoViews());
  filter->SetProjector(PointSamplingProjector::New());
  filter->UpdateOutputInformation();
  const auto * output = filter->GetOutput();
  const auto size = output->GetLargestPossibleRegion().GetSize();
  EXPECT_EQ(size[0], 48u);
  EXPECT_EQ(size[1], 40u);
  EXPECT_EQ(size[2], 2u);
  EXPECT_DOUBLE_EQ(output->GetSpacing()[0], 1.0);
  EXPECT_DOUBLE_EQ(output->GetSpacing()[1], 1.25);
  // Detector coordinates centred on the pixel grid (RTK's convention for the stack).
  EXPECT_DOUBLE_EQ(output->GetOrigin()[0], -23.5);
  EXPECT_DOUBLE_EQ(output->GetOrigin()[1], -24.375);
  EXPECT_DOUBLE_EQ(output->GetOrigin()[2], 0.0);
}

TEST(VesselProjectionImageFilter, RendersWithProgressAndMatchesTheProjector)
{
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(0.25);
  projector->SetMaximumPointsPerBatch(50000);
  auto filter = VesselProjectionImageFilter::New();
  filter->SetScene(Branching());
  filter->SetGeometry(TwoViews());
  filter->SetProjector(projector);
  filter->SetNumberOfWorkUnits(2);
  std::vector<float> progress;
  auto observer = itk::CStyleCommand::New();
  observer->SetClientData(&progress);
  observer->SetCallback(
    [](itk::Object * caller, const itk::EventObject &, void * data)
    { static_cast<std::vector<float> *>(data)->push_back(static_cast<itk::ProcessObject *>(caller)->GetProgress()); });
  filter->AddObserver(itk::ProgressEvent(), observer);
  filter->Update();
  ASSERT_GE(progress.size(), 3u);
  EXPECT_FLOAT_EQ(progress.back(), 1.0f);
  for (std::size_t i = 1; i < progress.size(); ++i)
  {
    EXPECT_GE(progress[i], progress[i - 1]);
  }

  const auto direct = Render(*projector, *Branching(), TwoViews(), 1);
  const auto * output = filter->GetOutput();
  ASSERT_EQ(output->GetBufferedRegion().GetNumberOfPixels(), direct.size());
  EXPECT_EQ(0, std::memcmp(direct.data(), output->GetBufferPointer(), direct.size() * sizeof(float)));
  float maximum = 0;
  for (float p : direct)
    maximum = std::max(maximum, p);
  EXPECT_GT(maximum, 0.05f); // the vessels are seen in both views

  std::ostringstream printed;
  filter->Print(printed);
  EXPECT_NE(printed.str().find("Delta: 0.25"), std::string::npos);
  EXPECT_NE(printed.str().find("LAO60CRA15"), std::string::npos);
}

TEST(VesselProjectionImageFilter, IntensityIsI0TimesExpNegative)
{
  auto filter = VesselProjectionImageFilter::New();
  auto projector = PointSamplingProjector::New();
  projector->SetDelta(0.3);
  filter->SetScene(Branching());
  filter->SetGeometry(TwoViews());
  filter->SetProjector(projector);
  filter->Update();
  const auto intensity = ComputeIntensity(filter->GetOutput(), 5000.0);
  EXPECT_EQ(intensity->GetSpacing(), filter->GetOutput()->GetSpacing());
  itk::ImageRegionConstIterator<ProjectionStackType> p(filter->GetOutput(), filter->GetOutput()->GetBufferedRegion());
  itk::ImageRegionConstIterator<ProjectionStackType> i(intensity, intensity->GetBufferedRegion());
  for (; !p.IsAtEnd(); ++p, ++i)
  {
    EXPECT_NEAR(i.Get(), 5000.0 * std::exp(-p.Get()), 1e-2);
  }
  EXPECT_THROW(ComputeIntensity(filter->GetOutput(), -1), std::invalid_argument);
}

TEST(VesselProjectionImageFilter, MismatchedDetectorsNeverReachIt)
{
  // One stack, one detector: the geometry itself refuses views whose detectors differ, so no
  // filter or projector is ever handed such a stack.
  DetectorSpec small;
  small.size = { 16, 16 };
  DetectorSpec large;
  large.size = { 32, 32 };
  EXPECT_THROW(ProjectionGeometry({ ProjectionView::FromCArm("a", CArmAngles {}, small),
                                    ProjectionView::FromCArm("b", CArmAngles {}, large) }),
               std::invalid_argument);
}
