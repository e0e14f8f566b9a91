#include "vdrrDatasetMpi.h"

#include "vdrrApplication.h"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace vdrr
{

namespace
{

constexpr int RequestTag = 1;
constexpr int ReplyTag = 2;
constexpr int NoMoreBatches = -1;

/** Wait for `request` without spinning: MPI's own waits poll a core flat out, which on a machine
 * whose cores all render (or with more ranks than cores) takes them from the rendering. */
void
WaitQuietly(MPI_Request & request)
{
  int done = 0;
  while (MPI_Test(&request, &done, MPI_STATUS_IGNORE) == MPI_SUCCESS && !done)
  {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void
Check(int code, const char * what)
{
  if (code != MPI_SUCCESS)
  {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    throw std::runtime_error(std::string("MPI: ") + what + ": " + std::string(text, length));
  }
}

} // namespace

bool
StartedByMpiLauncher()
{
  for (const char * name : { "OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS" })
  {
    if (const char * value = std::getenv(name))
    {
      return std::atoi(value) > 1;
    }
  }
  return false;
}

MpiDatasetRun::MpiDatasetRun(int & argc, char **& argv)
{
  int provided = 0;
  Check(MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_MULTIPLE)
  {
    MPI_Finalize();
    throw std::runtime_error("MPI: this MPI library does not support MPI_THREAD_MULTIPLE, which rank 0's "
                             "dispatcher needs; run shards (--shard I/N) instead");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &m_Rank);
  MPI_Comm_size(MPI_COMM_WORLD, &m_Size);
}

MpiDatasetRun::~MpiDatasetRun()
{
  MPI_Finalize();
}

DatasetSummary
MpiDatasetRun::Run(const DatasetManifest & manifest,
                   const std::filesystem::path & directory,
                   const std::vector<DatasetBatch> & batches,
                   const DatasetProgress & progress)
{
  // Rank 0 holds the queue: its dispatcher thread answers the other ranks, its own rendering takes
  // from the same counter.
  std::atomic<int> next { 0 };
  const int count = static_cast<int>(batches.size());
  const auto take = [&]() -> int
  {
    const int b = next++;
    return b < count ? b : NoMoreBatches;
  };
  std::thread dispatcher;
  if (m_Rank == 0)
  {
    dispatcher = std::thread(
      [&]()
      {
        int finished = 0;
        while (finished < m_Size - 1)
        {
          int waiting = 0;
          MPI_Status status;
          MPI_Iprobe(MPI_ANY_SOURCE, RequestTag, MPI_COMM_WORLD, &waiting, &status);
          if (!waiting)
          {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            continue;
          }
          int ignored = 0;
          MPI_Recv(&ignored, 1, MPI_INT, status.MPI_SOURCE, RequestTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          const int b = take();
          MPI_Send(&b, 1, MPI_INT, status.MPI_SOURCE, ReplyTag, MPI_COMM_WORLD);
          finished += b == NoMoreBatches;
        }
      });
  }
  DatasetRunOptions options;
  options.finish = false;
  options.progress = progress;
  options.batches = [&]() -> std::optional<DatasetBatch>
  {
    int b = NoMoreBatches;
    if (m_Rank == 0)
    {
      b = take();
    }
    else
    {
      int request = 0;
      MPI_Send(&request, 1, MPI_INT, 0, RequestTag, MPI_COMM_WORLD);
      MPI_Request reply;
      MPI_Irecv(&b, 1, MPI_INT, 0, ReplyTag, MPI_COMM_WORLD, &reply);
      WaitQuietly(reply);
    }
    if (b == NoMoreBatches)
    {
      return std::nullopt;
    }
    return batches.at(static_cast<std::size_t>(b));
  };
  DatasetSummary summary;
  try
  {
    summary = RunDataset(manifest, directory, options);
  }
  catch (const std::exception & e)
  {
    // The other ranks would wait for this one for ever: a failed rank ends the job, and what was
    // finished stays on disk for a rerun.
    std::fprintf(stderr, "vdrr-dataset: rank %d: error: %s\n", m_Rank, OneLine(e.what()).c_str());
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (dispatcher.joinable())
  {
    dispatcher.join();
  }
  unsigned long long mine[3] = { summary.images, summary.rendered, summary.skipped };
  unsigned long long all[3] = { 0, 0, 0 };
  MPI_Request reduce;
  MPI_Ireduce(mine, all, 3, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD, &reduce);
  WaitQuietly(reduce);
  if (m_Rank == 0)
  {
    summary.images = all[0];
    summary.rendered = all[1];
    summary.skipped = all[2];
    summary.missingItems = FinishDataset(manifest, directory);
    summary.indexed = summary.missingItems == 0;
  }
  MPI_Request barrier;
  MPI_Ibarrier(MPI_COMM_WORLD, &barrier);
  WaitQuietly(barrier);
  return summary;
}

} // namespace vdrr
