#pragma once
// How `flexsim sweep run` shares its tasks among the ranks mpirun started. The engine is the
// flexsim binary's (built with Open MPI where FLEXARM_MPI finds it: sweep/mpi_engine.cpp), set at
// start-up; the verbs' library, which the Python module links too, holds only this hook.
#include <functional>
#include <vector>

namespace flexsim::sweep {

struct MpiEngine {
  /// True where mpirun (or a PMI launcher) started this process, one rank or more (MPI is
  /// started then, once).
  std::function<bool()> active;
  std::function<int()> rank, size;
  /// Rank 0 says whether its set-up (checks, the task folder) succeeded; every rank returns it.
  std::function<bool(bool ok)> agree;
  /// Runs `run_one(id)` for every id of `ids` (given on rank 0; the others' is empty) over the
  /// ranks, each taking the next id when it is done with one (rank 0 hands them out and runs
  /// tasks too); returns on every rank once every task has run.
  std::function<void(const std::vector<long>& ids, const std::function<void(long id)>& run_one)> distribute;
};

/// Installs the engine (the flexsim binary, when built with MPI).
void set_mpi_engine(MpiEngine engine);
/// set_mpi_engine with Open MPI's (defined in sweep/mpi_engine.cpp, part of the binary only).
void install_mpi_engine();
/// The engine installed, or null.
[[nodiscard]] const MpiEngine* mpi_engine();

}  // namespace flexsim::sweep
