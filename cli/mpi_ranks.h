#pragma once
// The ranks of `mpirun -n P finemotion verify ...` (docs/scaling.md), or the one process of a
// plain run. MPI is initialised only when an MPI launcher started the process, so that a
// plain `finemotion verify` behaves exactly as a build without MPI does; only `verify`
// creates an MpiRanks. <mpi.h> stays in mpi_ranks.cc: nothing that includes this header sees
// MPI, and a build without it (FINEMOTION_WITH_MPI=OFF) compiles the same interface.

#include <string>
#include <vector>

namespace finemotion::cli {

// What the launcher's environment says about this process, read without MPI: Open MPI's
// mpirun / mpiexec set OMPI_COMM_WORLD_SIZE and OMPI_COMM_WORLD_RANK; a PMIx launcher
// (Slurm's `srun --mpi=pmix`, prterun) sets PMIX_RANK, and srun SLURM_NTASKS.
struct MpiLaunch {
  bool launched = false;  // started by an MPI launcher
  int rank = 0;
  int size = 1;  // 1 when the launcher does not say
};
MpiLaunch DetectMpiLaunch();

// A rank's failure before the campaign: the exit code it maps to (cli/exit_codes.h; 0: none)
// and its one-line message.
struct RankFailure {
  int exit_code = 0;
  std::string message;
};

class MpiRanks {
 public:
  // Initialises MPI when DetectMpiLaunch() says an MPI launcher started this process (thread
  // level "funneled": only the calling thread calls MPI, the campaign's TBB workers never
  // do); otherwise this is the one rank. Throws io::InputError when several ranks were
  // launched but this finemotion was built without MPI: each would run the whole campaign.
  MpiRanks();
  ~MpiRanks();  // MPI_Finalize runs at exit, after main() has printed any error
  MpiRanks(const MpiRanks&) = delete;
  MpiRanks& operator=(const MpiRanks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }

  // Collective: every rank gets the failure of the lowest rank whose `mine` failed (exit code
  // 0 when none did), so that all stop alike and one line reports it.
  RankFailure FirstFailure(const RankFailure& mine);
  // Collective: on rank 0, every rank's `mine` in rank order; on the others, nothing.
  std::vector<std::string> GatherToRoot(const std::string& mine);
  // Ends every rank with `exit_code` (MPI_Abort), after an internal error on this rank that
  // would otherwise leave the others waiting in a collective call for ever.
  [[noreturn]] void Abort(int exit_code);

 private:
  int rank_ = 0;
  int size_ = 1;
  bool initialised_ = false;
};

}  // namespace finemotion::cli
