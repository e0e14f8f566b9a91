// The projector seam: ProjectorFactory makes the library's projectors by name from typed parameters,
// and a projector defined here, in this test alone, is added with one Register() call and then
// created by name and run through VesselProjectionImageFilter like any other.
#include "vdrrProjectorFactory.h"
#include "vdrrExactProjector.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrProjectorTestScenes.h"
#include "vdrrVesselProjectionImageFilter.h"
#include "vdrrVoxelProjector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace vdrr;
using namespace vdrr::test;

namespace
{
/** A test-only projector: every pixel gets the length of the source–pixel segment times a "scale"
 * parameter, so that the result is known exactly without any scene. */
class SegmentLengthProjector : public Projector
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(SegmentLengthProjector);
  using Self = SegmentLengthProjector;
  using Superclass = Projector;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self) itkTypeMacro(SegmentLengthProjector, Projector);

  static Projector::Pointer Create(const ProjectorParameters & parameters)
  {
    auto projector = Self::New();
    projector->m_Scale = parameters.Get("scale", 1.0);
    return projector.GetPointer();
  }

  ProjectorCost EstimateCost(const CompiledScene &, const ProjectionGeometry & geometry) const override
  {
    ProjectorCost cost;
    cost.workItems = geometry.NumberOfViews();
    return cost;
  }

  void Project(const CompiledScene &, const ProjectionGeometry & geometry, const ProjectionTarget & target) override
  {
    RefuseLabels(target, "segment-length projector");
    const DetectorSpec & detector = geometry.View(0).Detector();
    float * out = target.lineIntegrals;
    for (std::size_t v = 0; v < geometry.NumberOfViews(); ++v)
    {
      const ProjectionView & view = geometry.View(v);
      for (unsigned j = 0; j < detector.size[1]; ++j)
        for (unsigned i = 0; i < detector.size[0]; ++i)
          *out++ = static_cast<float>(m_Scale * (view.PixelCentre(i, j) - view.Source()).norm());
    }
    m_Statistics.samplesTested = geometry.NumberOfViews();
  }

protected:
  SegmentLengthProjector() = default;
  ~SegmentLengthProjector() override = default;

private:
  double m_Scale = 1;
};

std::shared_ptr<const CompiledScene>
Branching()
{
  return std::make_shared<const CompiledScene>(BranchingUnion(), Sections(0.5));
}
} // namespace

TEST(ProjectorFactory, MakesTheLibraryProjectorsByNameWithTheirParameters)
{
  const std::vector<std::string> names = ProjectorFactory::Names();
  for (const char * name : { "point", "exact", "voxel" })
  {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  ProjectorParameters parameters;
  parameters.Set("delta", 0.25).Set("exclusion", false).Set("supersampling", 3u).Set("voxel_size", 0.5);
  parameters.Set("voxel_supersampling", 2u);

  const auto point = ProjectorFactory::Create("point", parameters);
  const auto * sampler = dynamic_cast<const PointSamplingProjector *>(point.GetPointer());
  ASSERT_NE(sampler, nullptr);
  EXPECT_EQ(sampler->GetDelta(), 0.25);
  EXPECT_FALSE(sampler->GetExclusion());
  EXPECT_EQ(sampler->GetDropletRadius(), 0.0); // not set: the class's default
  EXPECT_FALSE(point->CanComputeLabels());

  const auto exact = ProjectorFactory::Create("exact", parameters);
  const auto * rayCaster = dynamic_cast<const ExactProjector *>(exact.GetPointer());
  ASSERT_NE(rayCaster, nullptr);
  EXPECT_EQ(rayCaster->GetSupersampling(), 3u);
  EXPECT_TRUE(exact->CanComputeLabels());

  const auto voxel = ProjectorFactory::Create("voxel", parameters);
  const auto * voxelizer = dynamic_cast<const VoxelProjector *>(voxel.GetPointer());
  ASSERT_NE(voxelizer, nullptr);
  EXPECT_EQ(voxelizer->GetVoxelSize(), 0.5);
  EXPECT_EQ(voxelizer->GetSupersampling(), 2u);
  EXPECT_FALSE(voxel->CanComputeLabels());

  // Defaults without parameters; a parameter of the wrong type is a programming error.
  EXPECT_EQ(dynamic_cast<const ExactProjector &>(*ProjectorFactory::Create("exact")).GetSupersampling(), 1u);
  EXPECT_THROW(ProjectorFactory::Create("exact", ProjectorParameters().Set("supersampling", 2.0)), std::logic_error);
}

TEST(ProjectorFactory, UnknownNamesListTheKnownOnes)
{
  try
  {
    ProjectorFactory::Create("gpu");
    FAIL() << "no projector is called gpu";
  }
  catch (const std::invalid_argument & e)
  {
    EXPECT_NE(std::string(e.what()).find("unknown projector 'gpu' (known: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("exact"), std::string::npos) << e.what();
  }
}

TEST(ProjectorFactory, CostEstimatesComeFromTheProjector)
{
  const auto scene = Branching();
  const ProjectionGeometry geometry({ PAView(16, 12, 1.0), PAView(16, 12, 1.0) });
  const auto exact = ProjectorFactory::Create("exact", ProjectorParameters().Set("supersampling", 2u));
  EXPECT_EQ(exact->EstimateCost(*scene, geometry).workItems, 2u * 16 * 12 * 4);
  const auto point = ProjectorFactory::Create("point", ProjectorParameters().Set("delta", 0.1));
  EXPECT_EQ(point->EstimateCost(*scene, geometry).workItems,
            dynamic_cast<const PointSamplingProjector &>(*point).EstimateSamples(*scene));
  const auto voxel = ProjectorFactory::Create("voxel", ProjectorParameters().Set("voxel_size", 0.5));
  const ProjectorCost voxelCost = voxel->EstimateCost(*scene, geometry);
  EXPECT_EQ(voxelCost.workingBytes, dynamic_cast<const VoxelProjector &>(*voxel).EstimateVolumeBytes(*scene));
  EXPECT_EQ(voxelCost.workItems, voxelCost.workingBytes / sizeof(float));
}

TEST(ProjectorFactory, AProjectorRegisteredHereRunsThroughTheFilter)
{
  ProjectorFactory::Register("segment-length", &SegmentLengthProjector::Create);
  const auto projector = ProjectorFactory::Create("segment-length", ProjectorParameters().Set("scale", 0.5));
  EXPECT_FALSE(projector->CanComputeLabels());

  const ProjectionGeometry geometry({ PAView(6, 4, 2.0) });
  auto filter = VesselProjectionImageFilter::New();
  filter->SetScene(Branching());
  filter->SetGeometry(geometry);
  filter->SetProjector(projector);
  filter->Update();
  const auto * output = filter->GetOutput();
  const ProjectionView & view = geometry.View(0);
  for (unsigned j = 0; j < 4; ++j)
  {
    for (unsigned i = 0; i < 6; ++i)
    {
      const auto value = output->GetPixel({ { i, j, 0 } });
      EXPECT_EQ(value, static_cast<float>(0.5 * (view.PixelCentre(i, j) - view.Source()).norm())) << i << ' ' << j;
    }
  }
  EXPECT_EQ(projector->GetStatistics().samplesTested, 1u);

  // Labels need a projector that can make them: the filter refuses before any work.
  auto labelled = VesselProjectionImageFilter::New();
  labelled->SetScene(Branching());
  labelled->SetGeometry(geometry);
  labelled->SetProjector(ProjectorFactory::Create("segment-length"));
  labelled->SetComputeLabels(true);
  EXPECT_THROW(labelled->Update(), itk::ExceptionObject);
}
