// flexsim: simulate and analyse force control of flexible arms from YAML configs.
// Exit codes: 0 success, 1 internal error, 2 bad input (config or command line),
// 3 solver or write failure (the rows computed so far are kept as <name>.partial.csv),
// 4 compare: a difference beyond its --tolerance,
// 128 + n ended by signal n (SIGINT 130, SIGTERM 143, SIGHUP 129, …: the rows so far kept
// likewise once there are any; signals.hpp).
#include <cstdio>
#include <new>
#include <vector>

#include <CLI/CLI.hpp>

#include "signals.hpp"
#include "sweep/mpi_engine.hpp"
#include "verb.hpp"

#include "flexarm/error.hpp"
#include "flexarm/version.hpp"

int main(int argc, char** argv)
{
  flexsim::catch_signals();
#ifdef FLEXARM_MPI_MODULE
  flexsim::sweep::load_mpi_engine(FLEXARM_MPI_MODULE);  // under mpirun only
#endif
  CLI::App app{"flexsim " FLEXARM_VERSION_STRING
               ": force control of flexible arms (beam FE + constrained DAE + SUNDIALS IDA)"};
  app.set_version_flag("--version", "flexsim " FLEXARM_VERSION_STRING);
  app.require_subcommand(1);
  const std::vector<flexsim::Verb> verbs{
      flexsim::add_run(app),      flexsim::add_validate(app),  flexsim::add_equilibrium(app), flexsim::add_modes(app),
      flexsim::add_spectrum(app), flexsim::add_reference(app), flexsim::add_compare(app),     flexsim::add_sweep(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return flexsim::finish_stdout(code == 0 ? 0 : 2);
  }
  // Messages echo what they were given (paths, values): escaped and cut to one line.
  auto message = [](const std::exception& e) { return flexarm::printable(e.what(), 4000); };
  try {
    for (const auto& verb : verbs)
      if (verb.command->parsed()) return flexsim::finish_stdout(verb.run());
    return 1;  // require_subcommand(1): one of them was parsed
  } catch (const flexarm::ConfigError& e) {
    std::fprintf(stderr, "flexsim: %s\n", message(e).c_str());
    return 2;
  } catch (const flexarm::SolverError& e) {
    std::fprintf(stderr, "flexsim: solver failure at t = %.9g s: %s\n", e.time(), message(e).c_str());
    return 3;
  } catch (const flexarm::WriteError& e) {
    std::fprintf(stderr, "flexsim: %s\n", message(e).c_str());
    return 3;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "flexsim: out of memory (the run's size check did not foresee it: please report)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flexsim: internal error: %s\n", message(e).c_str());
    return 1;
  }
}
