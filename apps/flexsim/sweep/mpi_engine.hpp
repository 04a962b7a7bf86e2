#pragma once
// How `flexsim sweep run` shares its tasks among the ranks mpirun started. The engine
// (sweep/mpi_engine.cpp, built with Open MPI where FLEXARM_MPI finds it) is a module beside the
// flexsim binary, loaded only where mpirun started the process: linked in, Open MPI's libraries
// would cost every other flexsim start 2 ms. The verbs' library holds only this hook.
#include <functional>
#include <string>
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
/// Where mpirun (or a PMI launcher) started this process, loads the engine module at `module`
/// and installs its engine; a no-op elsewhere, or where the module cannot be loaded (then a
/// sweep under several ranks is refused, saying why).
void load_mpi_engine(const std::string& module);
/// The engine installed, or null.
[[nodiscard]] const MpiEngine* mpi_engine();

}  // namespace flexsim::sweep
