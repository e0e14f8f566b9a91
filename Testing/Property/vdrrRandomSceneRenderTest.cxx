// Property-based tests of the projectors on random but valid scenes (issue 5, criterion 4, and the
// determinism requirement): 10,000 scenes of 1–3 objects of 1–4 cylinders (Hermite and centreline
// trajectories, constant, tapering and multi-knot radius profiles along distance or parameter,
// circles and ellipses, nested CSG expressions, μ ≥ 0 per object or per cylinder) seen by C-arm,
// RTK and explicit views on small detectors.
#include "vdrrRandomSceneGenerator.h"

#include "vdrrExactProjector.h"
#include "vdrrPointSamplingProjector.h"
#include "vdrrSceneJson.h"
#include "vdrrVoxelProjector.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

using namespace vdrr;
using namespace vdrr::property;

namespace
{

constexpr std::uint64_t kSeed = 0x5eed'2026'1212'0905ULL;
constexpr int kScenes = 10000;
constexpr int kEveryBvh = 10;     ///< these also compare the BVH candidate search with the tiles
constexpr int kEverySampled = 50; ///< these also render with point sampling and voxels

/** Length of the whole line origin + t·direction (direction unit) inside the box: at least the
 * length of any part of it, such as the segment from the source to a pixel. */
double
LineBoxLength(const Eigen::Vector3d & origin, const Eigen::Vector3d & direction, const Eigen::AlignedBox3d & box)
{
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
  {
    if (direction[a] == 0)
    {
      if (origin[a] < box.min()[a] || origin[a] > box.max()[a])
      {
        return 0;
      }
      continue;
    }
    double ta = (box.min()[a] - origin[a]) / direction[a];
    double tb = (box.max()[a] - origin[a]) / direction[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t1 > t0 ? t1 - t0 : 0;
}

/** An upper bound on a pixel's exact line integral. A point contributes to a ray only where it lies
 * in some section of the scene, with the μ of that section's cylinder, and every section lies in its
 * box (Documentation/Method.md §5, tested in the geometry module), so the integral along a ray is at most Σ over
 * sections of μ × (length of the ray in the section's box), and at most max μ × (length of the ray
 * in the scene's box). A supersampled pixel is the mean of its rays, so at most their largest bound. */
class UpperBound
{
public:
  explicit UpperBound(const CompiledScene & scene)
  {
    for (const Section & s : scene.Sections())
    {
      m_Boxes.push_back(s.Bounds());
      m_Mus.push_back(scene.Cylinders()[s.cylinder].Mu());
      m_MaxMu = std::max(m_MaxMu, m_Mus.back());
      m_All.extend(m_Boxes.back());
    }
  }

  double operator()(const ProjectionView & view, unsigned i, unsigned j, unsigned k) const
  {
    double pixel = 0;
    for (unsigned b = 0; b < k; ++b)
    {
      for (unsigned a = 0; a < k; ++a)
      {
        const Eigen::Vector3d end = view.PixelCentre(i + (a + 0.5) / k - 0.5, j + (b + 0.5) / k - 0.5);
        const Eigen::Vector3d direction = (end - view.Source()).normalized();
        const double boxBound = m_MaxMu * LineBoxLength(view.Source(), direction, m_All);
        double sectionBound = 0;
        for (std::size_t s = 0; s < m_Boxes.size() && boxBound > 0; ++s)
        {
          if (m_Mus[s] > 0)
          {
            sectionBound += m_Mus[s] * LineBoxLength(view.Source(), direction, m_Boxes[s]);
          }
        }
        pixel = std::max(pixel, std::min(boxBound, sectionBound));
      }
    }
    return pixel;
  }

private:
  std::vector<Eigen::AlignedBox3d> m_Boxes;
  std::vector<double> m_Mus;
  double m_MaxMu = 0;
  Eigen::AlignedBox3d m_All;
};

std::string
Describe(std::uint64_t seed, int index, const RandomCase & c)
{
  std::ostringstream os;
  os << "seed 0x" << std::hex << seed << std::dec << ", case " << index << ", section length "
     << c.options.sectionLength << ", exact supersampling " << c.supersampling
     << "\nscene and views: " << SceneToJson(c.scene, c.geometry).dump() << "\n";
  return os.str();
}

/** Collects property violations; prints the first few cases in full. */
class Failures
{
public:
  void Add(std::uint64_t seed, int index, const RandomCase & c, const std::string & what)
  {
    ++m_Count;
    if (m_Count <= 5)
    {
      ADD_FAILURE() << what << "\n" << Describe(seed, index, c);
    }
  }
  int Count() const { return m_Count; }

private:
  int m_Count = 0;
};

/** Index of the first pixel that is not finite or negative, or -1. */
long
FirstInvalid(const std::vector<float> & image)
{
  for (std::size_t p = 0; p < image.size(); ++p)
  {
    if (!std::isfinite(image[p]) || image[p] < 0)
    {
      return static_cast<long>(p);
    }
  }
  return -1;
}

bool
BitIdentical(const std::vector<float> & a, const std::vector<float> & b)
{
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

double
Total(const std::vector<float> & image)
{
  double t = 0;
  for (float v : image)
  {
    t += v;
  }
  return t;
}

} // namespace

TEST(RandomScenes, RenderFiniteNonNegativeAndBounded)
{
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  Failures failures;
  int rejected = 0;
  int bvhCompared = 0; // also the JSON round trips
  int sampled = 0;
  long pixels = 0;
  long hitPixels = 0;
  std::ostringstream rejections;
  for (int index = 0; index < kScenes; ++index)
  {
    RandomCaseGenerator generator(kSeed, index);
    const RandomCase c = generator.Generate();
    std::unique_ptr<CompiledScene> scene;
    try
    {
      scene = std::make_unique<CompiledScene>(c.scene, c.options);
    }
    catch (const std::invalid_argument & e)
    {
      // The generator keeps its scenes valid, so a refusal is either a generator bug or a
      // genuinely degenerate draw; they must stay rare (checked below) and are listed.
      if (++rejected <= 10)
      {
        rejections << "  case " << index << ": " << e.what() << "\n";
      }
      continue;
    }
    try
    {
      auto exact = ExactProjector::New();
      exact->SetSupersampling(c.supersampling);
      const unsigned tileSizes[] = { 4, 8, 16 };
      exact->SetTileSize(tileSizes[index % 3]);
      const std::vector<float> image = Render(*exact, *scene, c.geometry, 2);
      pixels += static_cast<long>(image.size());
      if (const long p = FirstInvalid(image); p >= 0)
      {
        failures.Add(kSeed,
                     index,
                     c,
                     "exact (tile size " + std::to_string(exact->GetTileSize()) + "): pixel " + std::to_string(p) +
                       " is " + std::to_string(image[p]));
        continue;
      }
      // Zero pixels pass trivially; the bound is computed only where it can fail.
      const UpperBound upperBound(*scene);
      const auto & detector = c.geometry.View(0).Detector();
      for (std::size_t p = 0; p < image.size(); ++p)
      {
        if (image[p] == 0)
        {
          continue;
        }
        ++hitPixels;
        const unsigned i = p % detector.size[0];
        const unsigned j = (p / detector.size[0]) % detector.size[1];
        const std::size_t v = p / (static_cast<std::size_t>(detector.size[0]) * detector.size[1]);
        const double bound = upperBound(c.geometry.View(v), i, j, c.supersampling);
        // The bound is computed in double; the image is float (relative rounding 6e-8).
        if (image[p] > bound * (1 + 1e-5) + 1e-6)
        {
          std::ostringstream what;
          what << "exact: pixel " << p << " (view " << v << ", column " << i << ", row " << j << ") = " << image[p]
               << " exceeds the upper bound " << bound;
          failures.Add(kSeed, index, c, what.str());
          break;
        }
      }
      if (index % kEveryBvh == 0)
      {
        auto bvh = ExactProjector::New();
        bvh->SetSupersampling(c.supersampling);
        bvh->SetCandidateSearch(ExactProjector::CandidateSearch::Bvh);
        bvh->SetMaximumLeafSize(1 + index % 7);
        ++bvhCompared;
        if (!BitIdentical(image, Render(*bvh, *scene, c.geometry, 2)))
        {
          failures.Add(kSeed, index, c, "exact: the BVH candidate search and the detector tiles disagree");
        }
        // The scene JSON printed for a failing case must be the case itself: read back, it renders
        // the same image to the last bit.
        const SceneFile reread = ParseSceneJson(SceneToJson(c.scene, c.geometry), "generated");
        if (!reread.views ||
            !BitIdentical(image, Render(*exact, CompiledScene(reread.scene, c.options), *reread.views, 2)))
        {
          failures.Add(kSeed, index, c, "the scene read back from its JSON renders differently");
        }
      }
      if (index % kEverySampled == 0)
      {
        ++sampled;
        auto point = PointSamplingProjector::New();
        point->SetDelta(index % 100 == 0 ? 0.5 : 0.35);
        const std::vector<float> pointImage = Render(*point, *scene, c.geometry, 2);
        if (const long p = FirstInvalid(pointImage); p >= 0)
        {
          failures.Add(kSeed,
                       index,
                       c,
                       "point sampling (delta " + std::to_string(point->GetDelta()) + "): pixel " + std::to_string(p) +
                         " is " + std::to_string(pointImage[p]));
        }
        auto voxel = VoxelProjector::New();
        voxel->SetVoxelSize(index % 100 == 0 ? 1.0 : 0.75);
        voxel->SetSupersampling(index % 100 == 0 ? 1 : 2);
        const std::vector<float> voxelImage = Render(*voxel, *scene, c.geometry, 2);
        if (const long p = FirstInvalid(voxelImage); p >= 0)
        {
          failures.Add(kSeed,
                       index,
                       c,
                       "voxel (size " + std::to_string(voxel->GetVoxelSize()) + "): pixel " + std::to_string(p) +
                         " is " + std::to_string(voxelImage[p]));
        }
      }
    }
    catch (const std::exception & e)
    {
      failures.Add(kSeed, index, c, std::string("exception: ") + e.what());
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::cout << "Random scenes: seed 0x" << std::hex << kSeed << std::dec << ", " << kScenes << " scenes, " << rejected
            << " refused by CompiledScene, " << pixels << " exact pixels (" << hitPixels << " non-zero), "
            << bvhCompared << " BVH comparisons, " << sampled << " also point-sampled and voxelised, "
            << failures.Count() << " failing, " << seconds << " s\n"
            << rejections.str();
  EXPECT_EQ(failures.Count(), 0);
  // Fewer than 1% refused: more would mean the generator, not the scenes, is degenerate.
  EXPECT_LT(rejected, kScenes / 100) << rejections.str();
}

// Determinism (issue 5): the same scene and views give bit-identical stacks from every projector,
// run twice and on 1, 2 and 8 work units, through the one Projector interface.
TEST(RandomScenes, EveryProjectorIsBitIdenticalAcrossRunsAndWorkUnits)
{
  constexpr std::uint64_t seed = kSeed ^ 0xd37e'4a11ULL;
  int tested = 0;
  for (int index = 0; tested < 4 && index < 100; ++index)
  {
    RandomCaseGenerator generator(seed, index, 40, 64); // enough rows for many bands and work units
    const RandomCase c = generator.Generate();
    std::unique_ptr<CompiledScene> scene;
    try
    {
      scene = std::make_unique<CompiledScene>(c.scene, c.options);
    }
    catch (const std::invalid_argument &)
    {
      continue;
    }
    auto exact = ExactProjector::New();
    exact->SetSupersampling(c.supersampling);
    exact->SetTileSize(4); // several bands on these small detectors, so that the work is split
    if (Total(Render(*exact, *scene, c.geometry, 1)) == 0)
    {
      continue; // nothing in view: bit-identical zeros would prove little
    }
    ++tested;
    auto point = PointSamplingProjector::New();
    point->SetDelta(0.4);
    point->SetMaximumPointsPerBatch(2000); // several batches
    auto voxel = VoxelProjector::New();
    voxel->SetVoxelSize(0.75);
    voxel->SetSupersampling(2);
    const std::pair<const char *, Projector *> projectors[] = { { "exact", exact.GetPointer() },
                                                                { "point sampling", point.GetPointer() },
                                                                { "voxel", voxel.GetPointer() } };
    for (const auto & [name, projector] : projectors)
    {
      const std::vector<float> reference = Render(*projector, *scene, c.geometry, 1);
      EXPECT_EQ(FirstInvalid(reference), -1) << name << "\n" << Describe(seed, index, c);
      for (unsigned workUnits : { 1u, 2u, 8u })
      {
        EXPECT_TRUE(BitIdentical(reference, Render(*projector, *scene, c.geometry, workUnits)))
          << name << " with " << workUnits << " work units\n"
          << Describe(seed, index, c);
      }
    }
  }
  EXPECT_EQ(tested, 4);
}
