// Domain randomisation of a dataset: each tree's (or each view's) imaging drawn from the manifest's ranges.

#include "vdrrDataset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

TEST(TreeImaging, DrawsEachTreesSettingsInsideTheRangesFromItsOwnSeed)
{
  vdrr::DatasetManifest m;
  m.trees = 20;
  m.firstSeed = 101;
  m.imagingRanges = { { "detector.quanta", { 70, 300 } }, { "display.gamma", { 0.9, 1.5 } } };
  double lowest = 1e9, highest = -1e9;
  for (unsigned t = 0; t < m.trees; ++t)
  {
    const vdrr::AngiogramSettings s = vdrr::ItemImaging(m, t, 0);
    EXPECT_GE(s.imaging.detectorQuanta, 70);
    EXPECT_LE(s.imaging.detectorQuanta, 300);
    EXPECT_GE(s.imaging.gamma, 0.9);
    EXPECT_LE(s.imaging.gamma, 1.5);
    // Untouched settings stay the manifest's; the anatomy is the tree's own patient.
    EXPECT_EQ(s.imaging.kVp, m.imaging.imaging.kVp);
    EXPECT_EQ(s.imaging.thorax.seed, m.firstSeed + t);
    lowest = std::min(lowest, s.imaging.detectorQuanta);
    highest = std::max(highest, s.imaging.detectorQuanta);
    // The same tree draws the same, whatever else the manifest has.
    vdrr::DatasetManifest more = m;
    more.trees = 40;
    EXPECT_EQ(vdrr::ItemImaging(more, t, 0).imaging.detectorQuanta, s.imaging.detectorQuanta);
    EXPECT_EQ(vdrr::ItemImaging(more, t, 0).imaging.gamma, s.imaging.gamma);
    // Per tree, every view of the tree shares the draw.
    EXPECT_EQ(vdrr::ItemImaging(m, t, 7).imaging.detectorQuanta, s.imaging.detectorQuanta);
  }
  // Twenty draws spread over the interval.
  EXPECT_LT(lowest, 130);
  EXPECT_GT(highest, 240);
  // No ranges: every tree is the manifest's imaging.
  m.imagingRanges.clear();
  EXPECT_EQ(vdrr::ItemImaging(m, 3, 0).imaging.detectorQuanta, m.imaging.imaging.detectorQuanta);
}

TEST(TreeImaging, PerViewEachViewDrawsItsOwnAndTheTreeKeepsItsPatient)
{
  vdrr::DatasetManifest m;
  m.trees = 4;
  m.firstSeed = 101;
  m.imagingPerView = true;
  m.imagingRanges = { { "detector.quanta", { 70, 300 } } };
  for (unsigned t = 0; t < m.trees; ++t)
  {
    std::vector<double> drawn;
    for (unsigned v = 0; v < 10; ++v)
    {
      const vdrr::AngiogramSettings s = vdrr::ItemImaging(m, t, v);
      EXPECT_GE(s.imaging.detectorQuanta, 70);
      EXPECT_LE(s.imaging.detectorQuanta, 300);
      EXPECT_EQ(s.imaging.thorax.seed, m.firstSeed + t); // one patient per tree, whatever the view
      EXPECT_EQ(vdrr::ItemImaging(m, t, v).imaging.detectorQuanta, s.imaging.detectorQuanta); // reproducible
      drawn.push_back(s.imaging.detectorQuanta);
    }
    std::sort(drawn.begin(), drawn.end());
    EXPECT_EQ(std::unique(drawn.begin(), drawn.end()), drawn.end()) << "tree " << t << ": two views drew alike";
    EXPECT_GT(drawn.back() - drawn.front(), 50) << "tree " << t;
  }
  // View 0 of a tree does not draw what the tree draws per tree, nor what another tree's view 0 does.
  vdrr::DatasetManifest perTree = m;
  perTree.imagingPerView = false;
  EXPECT_NE(vdrr::ItemImaging(m, 0, 0).imaging.detectorQuanta, vdrr::ItemImaging(perTree, 0, 0).imaging.detectorQuanta);
  EXPECT_NE(vdrr::ItemImaging(m, 0, 0).imaging.detectorQuanta, vdrr::ItemImaging(m, 1, 0).imaging.detectorQuanta);
}
