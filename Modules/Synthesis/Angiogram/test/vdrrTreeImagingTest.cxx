// Domain randomisation of a dataset: each tree's imaging drawn from the manifest's ranges.

#include "vdrrDataset.h"

#include <gtest/gtest.h>

TEST(TreeImaging, DrawsEachTreesSettingsInsideTheRangesFromItsOwnSeed)
{
  vdrr::DatasetManifest m;
  m.trees = 20;
  m.firstSeed = 101;
  m.imagingRanges = { { "detector.quanta", { 70, 300 } }, { "display.gamma", { 0.9, 1.5 } } };
  double lowest = 1e9, highest = -1e9;
  for (unsigned t = 0; t < m.trees; ++t)
  {
    const vdrr::AngiogramSettings s = vdrr::TreeImaging(m, t);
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
    EXPECT_EQ(vdrr::TreeImaging(more, t).imaging.detectorQuanta, s.imaging.detectorQuanta);
    EXPECT_EQ(vdrr::TreeImaging(more, t).imaging.gamma, s.imaging.gamma);
  }
  // Twenty draws spread over the interval.
  EXPECT_LT(lowest, 130);
  EXPECT_GT(highest, 240);
  // No ranges: every tree is the manifest's imaging.
  m.imagingRanges.clear();
  EXPECT_EQ(vdrr::TreeImaging(m, 3).imaging.detectorQuanta, m.imaging.imaging.detectorQuanta);
}
