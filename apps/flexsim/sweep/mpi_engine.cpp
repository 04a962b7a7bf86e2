// The MPI engine of flexsim sweep run (Open MPI): rank 0 hands out task ids on request from its
// main thread while a second thread of it runs tasks too; the other ranks ask, run, ask.
// Tasks differ in cost by orders of magnitude, so no rank waits on a fixed share.
#include "mpi_engine.hpp"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

#include <mpi.h>

#include "flexarm/error.hpp"

namespace flexsim::sweep {

namespace {

constexpr int request_tag = 1, task_tag = 2;

/// Under mpirun (Open MPI, or a PMI launcher: MPICH, Slurm's srun)?
bool launched_by_mpi()
{
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

bool started()
{
  static const bool on = [] {
    if (!launched_by_mpi()) return false;
    // A rank waiting for its next task yields its core rather than spin on it (Open MPI polls
    // by default): on a machine with as many ranks as cores the spinning would slow the tasks.
    // The user's own setting wins.
    ::setenv("OMPI_MCA_mpi_yield_when_idle", "1", 0);
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    std::atexit([] {
      int finalized = 0;
      MPI_Finalized(&finalized);
      if (!finalized) MPI_Finalize();
    });
    return true;  // one rank too: it runs every task (no fork() after MPI's start)
  }();
  return on;
}

int my_rank()
{
  int r = 0;
  if (started()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int my_size()
{
  int n = 1;
  if (started()) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

bool agree(bool ok)
{
  int flag = ok ? 1 : 0;
  MPI_Bcast(&flag, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return flag != 0;
}

/// A task that failed to write its result ends the whole job: its ranks cannot go on without it.
[[noreturn]] void abort_job(const std::exception& e)
{
  std::fprintf(stderr, "flexsim: sweep rank %d: %s\n", my_rank(), flexarm::printable(e.what(), 4000).c_str());
  MPI_Abort(MPI_COMM_WORLD, 3);
  std::abort();
}

void distribute(const std::vector<long>& ids, const std::function<void(long)>& run_one)
{
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (my_rank() != 0) {
    for (;;) {
      int request = 0;
      long id = 0;
      MPI_Send(&request, 1, MPI_INT, 0, request_tag, MPI_COMM_WORLD);
      MPI_Recv(&id, 1, MPI_LONG, 0, task_tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (id < 0) return;
      try {
        run_one(id);
      } catch (const std::exception& e) {
        abort_job(e);
      }
    }
  }
  std::atomic<std::size_t> next{0};
  // Rank 0's own share, in a thread of its own: this thread answers the others (MPI stays here).
  std::exception_ptr failed;
  std::thread own([&] {
    try {
      for (std::size_t i; (i = next++) < ids.size();) run_one(ids[i]);
    } catch (...) {
      failed = std::current_exception();
    }
  });
  for (int active = size - 1; active > 0;) {
    // A blocking receive would spin a core (Open MPI polls) that rank 0's own tasks need: test,
    // and sleep 0.2 ms between tests, a fraction of a task's cost.
    int request = 0, arrived = 0;
    MPI_Status status;
    MPI_Request pending;
    MPI_Irecv(&request, 1, MPI_INT, MPI_ANY_SOURCE, request_tag, MPI_COMM_WORLD, &pending);
    while (MPI_Test(&pending, &arrived, &status) == MPI_SUCCESS && !arrived)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    const std::size_t i = next++;
    const long id = i < ids.size() ? ids[i] : -1;
    if (id < 0) --active;
    MPI_Send(&id, 1, MPI_LONG, status.MPI_SOURCE, task_tag, MPI_COMM_WORLD);
  }
  own.join();
  if (failed) std::rethrow_exception(failed);
}

}  // namespace

}  // namespace flexsim::sweep

/// The module's one entry, looked up by the flexsim binary (load_mpi_engine).
extern "C" __attribute__((visibility("default"))) void flexsim_mpi_engine(flexsim::sweep::MpiEngine* engine)
{
  using namespace flexsim::sweep;
  *engine = {started, my_rank, my_size, agree, distribute};
}
