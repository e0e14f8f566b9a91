#include "vdrrDatasetWork.h"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <stdexcept>

namespace vdrr
{

DatasetShard
ParseDatasetShard(const std::string & text)
{
  const auto slash = text.find('/');
  const auto whole = [](const std::string & part, unsigned long & value)
  {
    if (part.empty() || part.size() > 9 || part.find_first_not_of("0123456789") != std::string::npos)
    {
      return false;
    }
    value = std::strtoul(part.c_str(), nullptr, 10);
    return true;
  };
  unsigned long index = 0;
  unsigned long count = 0;
  if (slash == std::string::npos || !whole(text.substr(0, slash), index) || !whole(text.substr(slash + 1), count) ||
      count == 0 || index >= count)
  {
    throw std::invalid_argument("expected I/N with 0 <= I < N (shard I of N, as $SLURM_ARRAY_TASK_ID/"
                                "$SLURM_ARRAY_TASK_COUNT), got '" +
                                text + "'");
  }
  return DatasetShard { static_cast<unsigned>(index), static_cast<unsigned>(count) };
}

std::vector<DatasetBatch>
ShardBatches(unsigned trees, unsigned views, const DatasetShard & shard)
{
  const unsigned long long items = 1ull * trees * views;
  const unsigned long long first = items * shard.index / shard.count;
  const unsigned long long end = items * (shard.index + 1ull) / shard.count;
  std::vector<DatasetBatch> batches;
  for (unsigned long long k = first; k < end; ++k)
  {
    const auto tree = static_cast<unsigned>(k / views);
    const auto view = static_cast<unsigned>(k % views);
    if (batches.empty() || batches.back().tree != tree)
    {
      batches.push_back(DatasetBatch { tree, {} });
    }
    batches.back().views.push_back(view);
  }
  return batches;
}

std::vector<DatasetBatch>
DatasetBatches(unsigned trees, unsigned views, unsigned batchViews)
{
  batchViews = std::max(1u, batchViews);
  std::vector<DatasetBatch> batches;
  for (unsigned t = 0; t < trees; ++t)
  {
    for (unsigned v = 0; v < views; ++v)
    {
      if (v % batchViews == 0)
      {
        batches.push_back(DatasetBatch { t, {} });
      }
      batches.back().views.push_back(v);
    }
  }
  return batches;
}

unsigned
DatasetBatchViews(unsigned trees, unsigned views, unsigned workers)
{
  workers = std::max(1u, workers);
  if (trees >= 4ull * workers || views <= 1)
  {
    return std::max(1u, views);
  }
  // Cut each tree into at least 4·workers/trees batches (as many as it has views, at most).
  const unsigned long long pieces = (4ull * workers + trees - 1) / std::max(1u, trees);
  return static_cast<unsigned>(std::max<unsigned long long>(1, views / pieces));
}

DatasetBatchSource
BatchesInOrder(std::vector<DatasetBatch> batches)
{
  auto list = std::make_shared<std::vector<DatasetBatch>>(std::move(batches));
  auto next = std::make_shared<std::size_t>(0);
  return [list, next]() -> std::optional<DatasetBatch>
  {
    if (*next >= list->size())
    {
      return std::nullopt;
    }
    return (*list)[(*next)++];
  };
}

} // namespace vdrr
