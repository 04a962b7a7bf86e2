// flexsim sweep: a study of many runs of one config (docs/sweeps.md). `plan` lists its tasks,
// `run` runs them (in worker processes, a shard of them, resumably), `merge` joins the
// results of shards.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <dlfcn.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../sidecar.hpp"
#include "../signals.hpp"
#include "../sweep/mpi_engine.hpp"
#include "../sweep/sweep_file.hpp"
#include "../sweep/task_result.hpp"
#include "../verb.hpp"

#include "flexarm/error.hpp"
#include "flexarm/trace/csv_writer.hpp"
#include "flexarm/version.hpp"

namespace flexsim {

namespace {

using flexarm::ConfigError;
using flexarm::printable;
using sweep::Sweep;
using sweep::Task;

struct SweepRequest {
  std::string sweep;
  std::string output;
  int jobs = 0;       ///< 0: the cores this process may use
  std::string shard;  ///< "i/n", empty: all tasks
  bool resume = false;
  std::vector<std::string> parts;  ///< merge's inputs
};

/// Writes `text` as the whole file `target`, the signals that end flexsim held back meanwhile
/// (no temporary file is left by an interrupted sweep).
void write_whole(const flexarm::trace::OutputTarget& target, const std::string& text)
{
  const EndingSignalsHeld held;
  flexarm::trace::write_text_file(target, text);
}

std::string file_text(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `text`'s lines, without their ends.
std::vector<std::string> lines_of(const std::string& text)
{
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The tasks of shard "i/n" (the ids congruent to i modulo n), all for "".
std::vector<const Task*> shard_of(const Sweep& sw, const std::string& shard)
{
  long i = 1, n = 1;
  if (!shard.empty()) {
    char slash = 0;
    std::istringstream in(shard);
    if (!(in >> i >> slash >> n) || slash != '/' || !in.eof() || n < 1 || n > 1000000 || i < 1 || i > n)
      throw ConfigError("--shard " + printable(shard) + ": i/n with 1 <= i <= n (e.g. 2/8: the second of eight)");
  }
  std::vector<const Task*> tasks;
  for (const Task& t : sw.tasks)
    if ((t.id - 1) % n == i - 1) tasks.push_back(&t);
  return tasks;
}

int cores()
{
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return int(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
}

/// A task's finished result, as its file in the parts folder holds it, a line each: the
/// task's hash, its row, its wall time [s] and its exit status.
struct Part {
  std::string hash, row;
  double seconds = 0.0;
  int exit = 0;
};

std::string part_path(const std::string& folder, long id) { return folder + "/" + std::to_string(id) + ".row"; }

std::optional<Part> read_part(const std::string& folder, long id)
{
  std::ifstream in(part_path(folder, id), std::ios::binary);
  if (!in) return std::nullopt;
  Part p;
  std::string seconds, exit;
  if (!std::getline(in, p.hash) || !std::getline(in, p.row) || !std::getline(in, seconds) || !std::getline(in, exit))
    return std::nullopt;  // not one of ours, or cut: run again
  p.seconds = std::atof(seconds.c_str());
  p.exit = std::atoi(exit.c_str());
  return p;
}

/// Writes a task's part as a temporary file renamed onto its name, the signals that end flexsim
/// held back meanwhile: it is there whole or not at all. Not fsynced (a task's result is
/// cheap to make again, and a flush per task would cost more than many tasks): after a power
/// loss a part may be empty, which read_part takes for missing, so that --resume runs it again.
void write_part(const std::string& folder, long id, const std::string& text)
{
  const std::string name = part_path(folder, id), temporary = folder + "/." + std::to_string(id) + ".XXXXXX";
  std::vector<char> path(temporary.begin(), temporary.end());
  path.push_back('\0');
  bool written = false;
  int error = 0;
  {
    const EndingSignalsHeld held;
    const int fd = ::mkstemp(path.data());
    written = fd >= 0 && ::write(fd, text.data(), text.size()) == ssize_t(text.size());
    error = errno;
    if (fd >= 0) written = ::close(fd) == 0 && written;
    if (written) written = ::rename(path.data(), name.c_str()) == 0;
    if (!written && fd >= 0) ::unlink(path.data());
  }
  if (!written)
    throw flexarm::WriteError("cannot write " + printable(name) + ": " + std::strerror(error != 0 ? error : errno));
}

/// Runs `task` and writes its part: what a worker does per task.
void run_and_keep(const Sweep& sw, const Task& task, const std::string& folder)
{
  const sweep::TaskResult r = sweep::run_task(sw, task);
  write_part(folder, task.id,
             task.hash + "\n" + sweep::table_row(sw, task, r) + "\n" + flexarm::formatted("%.6f", r.seconds) + "\n" +
                 std::to_string(r.exit) + "\n");
}

/// Runs `todo` in `jobs` worker processes, which take the next task as they finish one (the
/// tasks differ in cost): the task indices wait in a pipe, 8 bytes each, read whole.
void run_in_workers(const Sweep& sw, const std::vector<const Task*>& todo, const std::string& folder, int jobs)
{
  int pipe_ends[2];
  if (::pipe(pipe_ends) != 0) throw flexarm::WriteError(std::string("sweep: pipe: ") + std::strerror(errno));
  const pid_t parent = ::getpid();
  std::vector<pid_t> workers;
  std::fflush(nullptr);  // nothing buffered is written twice
  for (int w = 0; w < jobs; ++w) {
    const pid_t pid = ::fork();
    if (pid < 0) throw flexarm::WriteError(std::string("sweep: fork: ") + std::strerror(errno));
    if (pid == 0) {
      ::close(pipe_ends[1]);
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // a worker does not outlive the sweep
      if (::getppid() != parent) ::_exit(1);
      int status = 0;
      try {
        for (std::uint64_t index = 0; ::read(pipe_ends[0], &index, sizeof index) == ssize_t(sizeof index);)
          run_and_keep(sw, *todo[index], folder);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "flexsim: sweep worker: %s\n", printable(e.what(), 4000).c_str());
        status = 3;
      }
      std::fflush(nullptr);
      ::_exit(status);
    }
    workers.push_back(pid);
  }
  ::close(pipe_ends[0]);
  std::signal(SIGPIPE, SIG_IGN);
  for (std::uint64_t i = 0; i < todo.size(); ++i)
    if (::write(pipe_ends[1], &i, sizeof i) != ssize_t(sizeof i)) break;  // all workers gone: reported below
  ::close(pipe_ends[1]);
  std::string failed;
  for (const pid_t pid : workers) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFSIGNALED(status)) failed += " a worker ended by " + signal_name(WTERMSIG(status)) + ";";
    else if (WEXITSTATUS(status) != 0) failed += " a worker exited with " + std::to_string(WEXITSTATUS(status)) + ";";
  }
  if (!failed.empty())
    throw flexarm::SolverError(0.0, "sweep:" + failed + " the tasks it had are not in " + printable(folder) +
                                        "; run the sweep again with --resume");
}

int plan(const SweepRequest& r)
{
  const Sweep sw = sweep::read_sweep(r.sweep);
  std::string text = "id";
  for (const auto& k : sw.keys) text += "," + sweep::csv_field(k);
  text += ",seed,hash\n";
  for (const Task& t : sw.tasks) {
    text += std::to_string(t.id);
    for (const auto& v : t.values) text += "," + sweep::csv_field(v);
    text += "," + std::to_string(t.seed) + "," + t.hash + "\n";
  }
  if (r.output.empty()) {
    std::fputs(text.c_str(), stdout);
    return 0;
  }
  write_whole(flexarm::trace::check_output(r.output, {sw.path, sw.base}, "-o", "the sweep's plan"), text);
  std::printf("sweep %s: %zu tasks (%s) planned in %s\n", printable(sw.path).c_str(), sw.tasks.size(), sw.kind.c_str(),
              printable(r.output).c_str());
  return 0;
}

/// Where the results and the task folder go, checked (and the folder made).
struct Outputs {
  flexarm::trace::OutputTarget table;
  std::optional<flexarm::trace::OutputTarget> sidecar;
  std::string folder;
};

Outputs prepare_outputs(const SweepRequest& r, const Sweep& sw)
{
  const flexarm::trace::OutputTarget target =
      flexarm::trace::check_output(r.output, {sw.path, sw.base}, "-o", "the sweep's results");
  if (target.descriptor >= 0)
    throw ConfigError("-o " + printable(r.output) + ": a sweep's results go to a file (its task results beside it)");
  const std::optional<flexarm::trace::OutputTarget> sidecar = sidecar_target(target, {sw.path, sw.base});
  const std::string folder = target.target + ".tasks";
  std::error_code ec;
  if (std::filesystem::exists(folder, ec)) {
    if (!std::filesystem::is_directory(folder, ec))
      throw ConfigError("-o " + printable(r.output) + ": " + printable(folder) +
                        ", where the task results go, is not a folder");
    if (!r.resume)
      throw ConfigError("-o " + printable(r.output) + ": " + printable(folder) +
                        " holds the task results of an earlier sweep: --resume continues it (a task whose result "
                        "is there for the same inputs is not run again); remove the folder to start afresh");
  } else if (!std::filesystem::create_directory(folder, ec)) {
    throw ConfigError("-o " + printable(r.output) + ": cannot create " + printable(folder) + ": " + ec.message());
  }
  return {target, sidecar, folder};
}

/// The sweep's tasks over the ranks of an MPI job: rank 0 checks and makes the outputs and
/// hands out the tasks; every rank runs them. Returns false on the ranks but 0, whose work
/// ends there (rank 0 writes the table).
bool run_over_ranks(const sweep::MpiEngine& mpi, const SweepRequest& r, const Sweep& sw,
                    const std::vector<const Task*>& tasks, std::optional<Outputs>& out, std::vector<const Task*>& todo)
{
  if (mpi.rank() != 0) {
    if (!mpi.agree(true)) return false;  // rank 0 says why
    const std::string folder =
        flexarm::trace::check_output(r.output, {sw.path, sw.base}, "-o", "the sweep's results").target + ".tasks";
    mpi.distribute({}, [&](long id) { run_and_keep(sw, sw.tasks[std::size_t(id - 1)], folder); });
    return false;
  }
  try {
    out = prepare_outputs(r, sw);
  } catch (...) {
    (void)mpi.agree(false);
    throw;
  }
  (void)mpi.agree(true);
  for (const Task* t : tasks) {
    const std::optional<Part> p = read_part(out->folder, t->id);
    if (!p || p->hash != t->hash) todo.push_back(t);
  }
  std::vector<long> ids;
  for (const Task* t : todo) ids.push_back(t->id);
  mpi.distribute(ids, [&](long id) { run_and_keep(sw, sw.tasks[std::size_t(id - 1)], out->folder); });
  return true;
}

int run(const SweepRequest& r)
{
  const auto start = std::chrono::steady_clock::now();
  const Sweep sw = sweep::read_sweep(r.sweep);
  const std::vector<const Task*> tasks = shard_of(sw, r.shard);
  show_notes(false);  // a note of the base would be said once per task
  const sweep::MpiEngine* mpi = sweep::mpi_engine();
  const bool ranks = mpi && mpi->active();
  if (!mpi)
    for (const char* size : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
      if (const char* n = std::getenv(size); n && std::atol(n) > 1)
        throw ConfigError("this flexsim has no MPI engine (built without Open MPI, or its module flexsim_mpi.so "
                          "is not where the build put it), so under mpirun each of the " +
                          std::string(n) +
                          " ranks would run the whole sweep: use --jobs, or build flexsim with Open MPI "
                          "(libopenmpi-dev; docs/sweeps.md)");
  if (ranks && r.jobs > 0)
    throw ConfigError("--jobs: under mpirun each rank is one worker (mpirun -n sets how many); leave --jobs out");
  std::optional<Outputs> out;
  std::vector<const Task*> todo;
  int jobs = 1;
  if (ranks) {
    if (!run_over_ranks(*mpi, r, sw, tasks, out, todo)) return 0;
  } else {
    out = prepare_outputs(r, sw);
    for (const Task* t : tasks) {
      const std::optional<Part> p = read_part(out->folder, t->id);
      if (!p || p->hash != t->hash) todo.push_back(t);
    }
    jobs = std::max(1, std::min<int>(r.jobs > 0 ? r.jobs : cores(), int(std::max<std::size_t>(1, todo.size()))));
    if (jobs == 1)
      for (const Task* t : todo) run_and_keep(sw, *t, out->folder);
    else run_in_workers(sw, todo, out->folder, jobs);
  }
  const flexarm::trace::OutputTarget& target = out->table;
  const std::optional<flexarm::trace::OutputTarget>& sidecar = out->sidecar;
  const std::string& folder = out->folder;
  // The table from the parts, in the order of the ids.
  std::string table = sweep::table_header(sw) + "\n";
  long ok = 0, refused = 0, failed = 0;
  double task_seconds = 0.0, slowest = 0.0;
  for (const Task* t : tasks) {
    const std::optional<Part> p = read_part(folder, t->id);
    if (!p || p->hash != t->hash)
      throw flexarm::SolverError(0.0, "sweep: task " + std::to_string(t->id) + "'s result is missing from " +
                                          printable(folder) + "; run the sweep again with --resume");
    table += p->row + "\n";
    (p->exit == 0 ? ok : p->exit == 2 ? refused : failed) += 1;
    task_seconds += p->seconds;
    slowest = std::max(slowest, p->seconds);
  }
  write_whole(target, table);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (sidecar) {
    Json j;
    j["flexsim"] = {{"version", FLEXARM_VERSION_STRING}};
    j["verb"] = "sweep run";
    j["sweep"] = {{"path", sw.path}, {"text", sw.text}};
    j["base"] = sw.base;
    j["kind"] = sw.kind;
    j["tasks"] = tasks.size();
    j["shard"] = r.shard.empty() ? Json(nullptr) : Json(r.shard);
    j["ran"] = todo.size();
    j["jobs"] = jobs;
    j["ranks"] = ranks ? Json(mpi->size()) : Json(nullptr);
    j["exits"] = {{"ok", ok}, {"refused", refused}, {"failed", failed}};
    j["timing"] = {{"wall_seconds", wall}, {"task_seconds", task_seconds}, {"slowest_task_seconds", slowest}};
    write_sidecar(*sidecar, target.path, j);
  }
  const std::string workers = ranks ? std::to_string(mpi->size()) + " MPI ranks"
                                    : std::to_string(jobs) + (jobs == 1 ? " process" : " processes");
  std::printf("sweep %s: %zu tasks%s, %zu run now (%s), %zu kept from before: %ld ok, %ld refused (exit 2), %ld "
              "failed; %s\n",
              printable(sw.path).c_str(), tasks.size(), r.shard.empty() ? "" : (" of shard " + r.shard).c_str(),
              todo.size(), workers.c_str(), tasks.size() - todo.size(), ok, refused, failed,
              printable(target.path).c_str());
  return 0;
}

/// A results table's id column (its first field).
long row_id(const std::string& row, const std::string& file)
{
  char* end = nullptr;
  const long id = std::strtol(row.c_str(), &end, 10);
  if (end == row.c_str() || *end != ',' || id < 1)
    throw ConfigError(printable(file) + ": a row without a task id: " + printable(row, 80));
  return id;
}

int merge(const SweepRequest& r)
{
  std::string header;
  std::map<long, std::string> rows;
  std::vector<std::string> inputs = r.parts;
  const flexarm::trace::OutputTarget target =
      flexarm::trace::check_output(r.output, inputs, "-o", "the merged results");
  for (const auto& part : r.parts) {
    const std::vector<std::string> lines = lines_of(file_text(part));
    if (lines.empty()) throw ConfigError(printable(part) + ": empty (not a sweep's results)");
    if (header.empty()) header = lines[0];
    else if (lines[0] != header)
      throw ConfigError(printable(part) + ": its columns are not those of " + printable(r.parts.front()) +
                        " (another sweep's results?)");
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const long id = row_id(lines[i], part);
      const auto [at, inserted] = rows.emplace(id, lines[i]);
      if (!inserted && at->second != lines[i])
        throw ConfigError(printable(part) + ": task " + std::to_string(id) +
                          " differs from the same task in another part");
    }
  }
  std::string table = header + "\n";
  for (const auto& [id, row] : rows) table += row + "\n";
  write_whole(target, table);
  std::printf("merged %zu parts: %zu tasks in %s\n", r.parts.size(), rows.size(), printable(target.path).c_str());
  return 0;
}

}  // namespace

namespace sweep {
namespace {
std::optional<MpiEngine> installed_engine;
}  // namespace
void set_mpi_engine(MpiEngine engine) { installed_engine = std::move(engine); }

void load_mpi_engine(const std::string& module)
{
  bool launched = false;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) launched = launched || std::getenv(v);
  if (!launched) return;
  void* handle = ::dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) return;
  using Entry = void (*)(MpiEngine*);
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, "flexsim_mpi_engine"));
  if (!entry) return;
  MpiEngine engine;
  entry(&engine);
  set_mpi_engine(std::move(engine));
}
const MpiEngine* mpi_engine() { return installed_engine ? &*installed_engine : nullptr; }
}  // namespace sweep

Verb add_sweep(CLI::App& app)
{
  auto r = std::make_shared<SweepRequest>();
  CLI::App* cmd = app.add_subcommand("sweep", "a study of many runs of one config: plan, run, merge (docs/sweeps.md)");
  cmd->require_subcommand(1);
  CLI::App* plan_cmd = cmd->add_subcommand("plan", "list the sweep's tasks: id, each key's value, seed, hash");
  plan_cmd->add_option("sweep", r->sweep, "sweep YAML file")->required();
  plan_cmd->add_option("-o,--output", r->output, "tasks CSV (default: standard output)");
  CLI::App* run_cmd = cmd->add_subcommand("run", "run the sweep's tasks and write the results table");
  run_cmd->add_option("sweep", r->sweep, "sweep YAML file")->required();
  run_cmd->add_option("-o,--output", r->output, "results CSV (task results beside it in <results>.tasks/)")->required();
  run_cmd->add_option("--jobs", r->jobs, "worker processes (default: the cores this process may use)")
      ->check(CLI::Range(1, 4096));
  run_cmd->add_option("--shard", r->shard, "run only shard i of n (the ids congruent to i mod n), e.g. 2/8");
  run_cmd->add_flag("--resume", r->resume, "keep the task results already there for the same inputs; run the rest");
  CLI::App* merge_cmd = cmd->add_subcommand("merge", "join results tables of shards into one, sorted by id");
  merge_cmd->add_option("parts", r->parts, "results CSVs")->required();
  merge_cmd->add_option("-o,--output", r->output, "merged results CSV")->required();
  return {cmd, [r, plan_cmd, run_cmd] {
            if (plan_cmd->parsed()) return plan(*r);
            if (run_cmd->parsed()) return run(*r);
            return merge(*r);
          }};
}

}  // namespace flexsim
