// How a dataset's items are split: every item in exactly one shard, shards that differ by at most
// one item, batches of one tree, and `I/N` read as Slurm gives it.
#include "vdrrDatasetWork.h"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>

namespace vdrr
{
namespace
{

TEST(DatasetShard, ReadsIndexOverCount)
{
  const DatasetShard s = ParseDatasetShard("2/5");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  EXPECT_EQ(ParseDatasetShard("0/1").count, 1u);
  for (const char * bad : { "", "3", "5/5", "6/5", "-1/5", "1/0", "a/2", "1/2/3", "1 /2", "1/2x", "9999999999/2" })
  {
    EXPECT_THROW(ParseDatasetShard(bad), std::invalid_argument) << bad;
  }
  try
  {
    ParseDatasetShard("5/5");
  }
  catch (const std::invalid_argument & e)
  {
    EXPECT_NE(std::string(e.what()).find("got '5/5'"), std::string::npos) << e.what();
  }
}

TEST(DatasetShard, EveryItemInExactlyOneShardOfNearlyEqualSize)
{
  for (const unsigned trees : { 1u, 3u, 7u })
  {
    for (const unsigned views : { 1u, 4u, 10u })
    {
      for (const unsigned count : { 1u, 2u, 3u, 5u, 13u, 100u })
      {
        std::map<std::pair<unsigned, unsigned>, int> seen;
        std::size_t smallest = SIZE_MAX;
        std::size_t largest = 0;
        for (unsigned i = 0; i < count; ++i)
        {
          std::size_t items = 0;
          const auto batches = ShardBatches(trees, views, DatasetShard { i, count });
          for (std::size_t b = 0; b < batches.size(); ++b)
          {
            ASSERT_FALSE(batches[b].views.empty());
            if (b > 0)
            {
              EXPECT_LT(batches[b - 1].tree, batches[b].tree) << "one batch per tree, in order";
            }
            for (std::size_t k = 0; k < batches[b].views.size(); ++k)
            {
              if (k > 0)
              {
                EXPECT_LT(batches[b].views[k - 1], batches[b].views[k]);
              }
              ++seen[{ batches[b].tree, batches[b].views[k] }];
              ++items;
            }
          }
          smallest = std::min(smallest, items);
          largest = std::max(largest, items);
        }
        EXPECT_EQ(seen.size(), std::size_t(trees) * views);
        for (const auto & [item, times] : seen)
        {
          EXPECT_EQ(times, 1) << "tree " << item.first << " view " << item.second;
          EXPECT_LT(item.first, trees);
          EXPECT_LT(item.second, views);
        }
        EXPECT_LE(largest - smallest, 1u) << trees << "x" << views << " over " << count;
      }
    }
  }
}

TEST(DatasetBatches, CutTreesIntoBatchesOfAtMostTheGivenSize)
{
  const auto batches = DatasetBatches(2, 5, 2);
  ASSERT_EQ(batches.size(), 6u);
  EXPECT_EQ(batches[0], (DatasetBatch { 0, { 0, 1 } }));
  EXPECT_EQ(batches[2], (DatasetBatch { 0, { 4 } }));
  EXPECT_EQ(batches[5], (DatasetBatch { 1, { 4 } }));
  EXPECT_EQ(DatasetBatches(3, 4, 4).size(), 3u);
}

TEST(DatasetBatches, WholeTreesWhenThereAreManySmallerBatchesWhenFew)
{
  EXPECT_EQ(DatasetBatchViews(100, 10, 8), 10u); // 12 trees per worker: whole trees
  EXPECT_EQ(DatasetBatchViews(1, 1000, 4), 62u); // one tree: 17 batches for 4 workers
  EXPECT_EQ(DatasetBatchViews(2, 2, 3), 1u);
  EXPECT_EQ(DatasetBatchViews(5, 1, 3), 1u);
  for (const unsigned workers : { 1u, 2u, 3u, 16u })
  {
    const unsigned size = DatasetBatchViews(2, 40, workers);
    EXPECT_GE(size, 1u);
    EXPECT_LE(size, 40u);
    EXPECT_GE(DatasetBatches(2, 40, size).size(), std::min<std::size_t>(80, 4 * workers)) << workers;
  }
}

TEST(DatasetBatches, InOrderThenNothing)
{
  const DatasetBatchSource next = BatchesInOrder(DatasetBatches(2, 1, 1));
  EXPECT_EQ(next()->tree, 0u);
  EXPECT_EQ(next()->tree, 1u);
  EXPECT_FALSE(next().has_value());
  EXPECT_FALSE(next().has_value());
}

} // namespace
} // namespace vdrr
