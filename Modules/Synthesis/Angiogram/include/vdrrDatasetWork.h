#ifndef vdrrDatasetWork_h
#define vdrrDatasetWork_h

// How a dataset's work is split: into items (a tree's view, with all its noise draws: the unit a
// `done` marker records) and batches (items of one tree, rendered together so that the tree is
// built once for them). A shard (`--shard I/N`) takes a fixed share of the items; an MPI run hands
// batches out one at a time. Either way an item's images depend on the item alone (its seeds are
// the tree's and DatasetNoiseSeed's), so any split gives the bytes of a single run.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vdrr
{

/** Items of one tree, rendered together: `views` are ascending indices into the dataset's views. */
struct DatasetBatch
{
  unsigned tree = 0;
  std::vector<unsigned> views;

  bool operator==(const DatasetBatch & other) const { return tree == other.tree && views == other.views; }
};

/** Where a run takes its batches from, one at a time; std::nullopt when there are no more. */
using DatasetBatchSource = std::function<std::optional<DatasetBatch>()>;

/** Shard `index` of `count` (0 <= index < count). */
struct DatasetShard
{
  unsigned index = 0;
  unsigned count = 1;
};

/** Parse `I/N` (0 <= I < N, as Slurm's array task id and count give them); throws
 * std::invalid_argument saying what was expected. */
DatasetShard ParseDatasetShard(const std::string & text);

/** The batches of shard I of N over `trees` × `views` items numbered tree by tree (item t·views + v):
 * the shard takes the contiguous items [⌊I·K/N⌋, ⌊(I+1)·K/N⌋) of the K, so shards differ by at most
 * one item and each tree is built by as few shards as possible. Every item belongs to one shard. */
std::vector<DatasetBatch> ShardBatches(unsigned trees, unsigned views, const DatasetShard & shard);

/** Every item, each tree's views cut into batches of at most `batchViews` views, tree by tree: what
 * an MPI run hands out, one batch per request. */
std::vector<DatasetBatch> DatasetBatches(unsigned trees, unsigned views, unsigned batchViews);

/** The batch size an MPI run of `workers` ranks hands out: whole trees when there are at least four
 * trees per worker, else trees cut so that there are about four batches per worker (so that a
 * slow batch does not hold up the others). */
unsigned DatasetBatchViews(unsigned trees, unsigned views, unsigned workers);

/** A source handing out `batches` in order. */
DatasetBatchSource BatchesInOrder(std::vector<DatasetBatch> batches);

} // namespace vdrr

#endif
