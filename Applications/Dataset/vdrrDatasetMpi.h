#ifndef vdrrDatasetMpi_h
#define vdrrDatasetMpi_h

// vdrr-dataset under MPI (`mpirun -np K vdrr-dataset ...`): the ranks share one output folder and
// take batches of the dataset one at a time from rank 0, so that a slow batch holds up only the
// rank rendering it. Rank 0 serves the requests from a thread of its own and renders too. A rank
// that dies takes the job down (mpirun's rule), but every item finished before is kept on disk
// with its `done` marker, and a rerun, with MPI or without, renders only the rest. Built where
// CMake finds MPI (VDRR_WITH_MPI); without it, or when the process was not started by an MPI
// launcher, vdrr-dataset runs as one process.

#include "vdrrDataset.h"

#include <memory>

namespace vdrr
{

/** Whether this process was started by an MPI launcher (mpirun, mpiexec, srun) with more than one
 * process; MPI is initialised only then, so that a plain run never touches it. */
bool StartedByMpiLauncher();

/** \class MpiDatasetRun
 * \brief One rank's part of an MPI dataset run: MPI initialised for the lifetime of the object
 * (MPI_THREAD_MULTIPLE for rank 0's dispatcher thread), the batches this rank gets, and the
 * summaries gathered on rank 0. */
class MpiDatasetRun
{
public:
  MpiDatasetRun(int & argc, char **& argv);
  ~MpiDatasetRun();
  MpiDatasetRun(const MpiDatasetRun &) = delete;
  MpiDatasetRun & operator=(const MpiDatasetRun &) = delete;

  int Rank() const { return m_Rank; }
  int Size() const { return m_Size; }

  /** Render this rank's share of `batches` (the same list on every rank) into `directory`, then
   * wait for every rank; rank 0 writes the index when the dataset is complete. Returns the sums of
   * every rank's summaries on rank 0 and this rank's own elsewhere. */
  DatasetSummary Run(const DatasetManifest & manifest,
                     const std::filesystem::path & directory,
                     const std::vector<DatasetBatch> & batches,
                     const DatasetProgress & progress);

private:
  int m_Rank = 0;
  int m_Size = 1;
};

} // namespace vdrr

#endif
