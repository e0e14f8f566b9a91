// Projector benchmarks on the bundled left coronary tree (Data/Scenes/lca.scene.json).
//
//   vdrrProjectorBenchmark --benchmark_counters_tabular=true
//
// PointSampling/<detector>/<views>/<delta µm>: the seed method rendering 1 or 8 views of the
// rotational sweep at 512² (0.4 mm pixels) or 1024² (0.2 mm pixels). Documentation/Method.md §7 claims multi-view
// is nearly free: compare the 1-view and 8-view rows of one detector size. Counters: samples tested
// and accepted per second, and the projector's working memory (MB) besides the images.
#include "vdrrPointSamplingProjector.h"
#include "vdrrSceneJson.h"
#include "vdrrViewsJson.h"

#include "itkMultiThreaderBase.h"

#include <benchmark/benchmark.h>
#include <memory>

namespace
{

const vdrr::CompiledScene &
Coronary()
{
  static const std::unique_ptr<vdrr::CompiledScene> scene = []
  {
    const vdrr::SceneFile file = vdrr::ReadSceneFile(VDRR_DATA_DIR "/Scenes/lca.scene.json");
    return std::make_unique<vdrr::CompiledScene>(file.scene, vdrr::SceneGeometryOptions {});
  }();
  return *scene;
}

/** The first `views` views of the 8-view sweep on a square detector of `size` pixels covering the same field. */
vdrr::ProjectionGeometry
Sweep(unsigned size, unsigned views)
{
  const vdrr::ProjectionGeometry all = vdrr::ReadViewsFile(VDRR_DATA_DIR "/Views/lca-rotational-8.views.json");
  vdrr::DetectorSpec detector;
  detector.size = { size, size };
  detector.spacing = Eigen::Vector2d::Constant(0.2 * 1024.0 / size);
  vdrr::ProjectionGeometry geometry;
  for (unsigned v = 0; v < views; ++v)
  {
    const vdrr::ProjectionView & view = all.View(v);
    geometry.AddView(vdrr::ProjectionView::FromCArm(view.Name(), *view.CArm(), detector));
  }
  return geometry;
}

void
PointSampling(benchmark::State & state)
{
  const auto size = static_cast<unsigned>(state.range(0));
  const auto views = static_cast<unsigned>(state.range(1));
  const double delta = static_cast<double>(state.range(2)) * 1e-3;
  const vdrr::ProjectionGeometry geometry = Sweep(size, views);
  std::vector<float> image(static_cast<std::size_t>(size) * size * views);
  auto threader = itk::MultiThreaderBase::New();
  auto projector = vdrr::PointSamplingProjector::New();
  projector->SetDelta(delta);
  vdrr::ProjectionTarget target;
  target.lineIntegrals = image.data();
  target.threader = threader;
  for (auto _ : state)
  {
    std::fill(image.begin(), image.end(), 0.0f);
    projector->Project(Coronary(), geometry, target);
    benchmark::DoNotOptimize(image.data());
  }
  const auto & stats = projector->GetStatistics();
  state.counters["tested/s"] =
    benchmark::Counter(static_cast<double>(stats.samplesTested), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["accepted"] = static_cast<double>(stats.samplesAccepted);
  state.counters["work_MB"] = static_cast<double>(stats.peakWorkingBytes) / 1e6;
  state.counters["image_MB"] = static_cast<double>(image.size() * sizeof(float)) / 1e6;
  state.counters["threads"] = threader->GetNumberOfWorkUnits();
}

BENCHMARK(PointSampling)
  ->ArgNames({ "detector", "views", "delta_um" })
  ->Args({ 512, 1, 100 })
  ->Args({ 512, 8, 100 })
  ->Args({ 1024, 1, 100 })
  ->Args({ 1024, 8, 100 })
  ->Args({ 512, 1, 50 })
  ->Args({ 512, 8, 50 })
  ->Args({ 1024, 1, 50 })
  ->Args({ 1024, 8, 50 })
  ->Unit(benchmark::kMillisecond)
  ->UseRealTime()
  ->MinTime(2.0);

} // namespace

BENCHMARK_MAIN();
