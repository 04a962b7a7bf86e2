#include "flexarm/trace/csv_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include "flexarm/error.hpp"

using flexarm::ConfigError;
using flexarm::Error;
using flexarm::WriteError;
using flexarm::trace::check_output;
using flexarm::trace::CsvWriter;
using flexarm::trace::derived_name;
using flexarm::trace::names_descriptor;

namespace fs = std::filesystem;

namespace {

/// A fresh directory under the system's temporary one, removed with everything in it.
struct TempDir {
  std::string path;
  TempDir()
  {
    std::string pattern = (fs::temp_directory_path() / "flexarm_csv_XXXXXX").string();
    REQUIRE(::mkdtemp(pattern.data()) != nullptr);
    path = pattern;
  }
  ~TempDir()
  {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  [[nodiscard]] std::string operator/(const std::string& name) const { return path + "/" + name; }
};

std::string slurp(const std::string& file)
{
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const std::string& file, const std::string& text) { std::ofstream(file, std::ios::binary) << text; }

/// A CSV text parsed back: the header's names, then each row's numbers by strtod (the reader
/// a user's script would use), every field consumed whole.
struct Parsed {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};
Parsed parse(const std::string& text)
{
  Parsed p;
  std::istringstream lines(text);
  std::string line;
  for (bool first = true; std::getline(lines, line); first = false) {
    std::istringstream fields(line);
    std::string field;
    std::vector<double> row;
    while (std::getline(fields, field, ',')) {
      if (first) {
        p.header.push_back(field);
        continue;
      }
      char* end = nullptr;
      row.push_back(std::strtod(field.c_str(), &end));
      CHECK(*end == '\0');
    }
    if (!first) p.rows.push_back(row);
  }
  return p;
}

/// This process's file-size limit lowered to `bytes` while it lives (SIGXFSZ ignored, so that a
/// write beyond it fails with EFBIG instead of killing the test).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes)
  {
    REQUIRE(::getrlimit(RLIMIT_FSIZE, &old_) == 0);
    previous_ = ::signal(SIGXFSZ, SIG_IGN);
    struct rlimit low = old_;
    low.rlim_cur = bytes;
    REQUIRE(::setrlimit(RLIMIT_FSIZE, &low) == 0);
  }
  ~FileSizeLimit()
  {
    ::setrlimit(RLIMIT_FSIZE, &old_);
    ::signal(SIGXFSZ, previous_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;

 private:
  struct rlimit old_ {};
  void (*previous_)(int) = nullptr;
};

/// Bit-for-bit equality (NaN == NaN, -0 != +0).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// The files in `dir`, by name.
std::vector<std::string> listing(const std::string& dir)
{
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

mode_t mode_of(const std::string& file)
{
  struct stat st {};
  REQUIRE(::stat(file.c_str(), &st) == 0);
  return st.st_mode & 07777;
}

/// Values whose shortest round-trip text is not their %g text: 1/3, a subnormal, the largest
/// double, −0, and numbers on either side of the switch to exponent notation.
const std::vector<std::vector<double>> awkward{
    {0.0, 1.0 / 3.0, -0.0},
    {1e-3, 4.9406564584124654e-324, std::numeric_limits<double>::max()},
    {0.1 + 0.2, -123456789.0123456789, 1e21},
};

}  // namespace

TEST_CASE("CsvWriter: the trace appears under its name only on commit, and reads back bit for bit",
          "[trace][csv_writer]")
{
  const TempDir dir;
  const std::string path = dir / "run.csv";
  CsvWriter w(path, {"t", "x", "y"});
  CHECK(w.columns() == std::vector<std::string>{"t", "x", "y"});
  CHECK_FALSE(w.streamed());
  // While running: only the temporary file ".run.csv.XXXXXX.tmp", beside the target.
  CHECK_FALSE(fs::exists(path));
  const std::string temporary = w.temporary();
  REQUIRE(fs::exists(temporary));
  CHECK(fs::path(temporary).parent_path() == fs::path(path).parent_path());
  const std::string name = fs::path(temporary).filename().string();
  CHECK(name.rfind(".run.csv.", 0) == 0);
  CHECK(name.size() == std::string(".run.csv.XXXXXX.tmp").size());
  CHECK(name.substr(name.size() - 4) == ".tmp");

  for (const auto& row : awkward) w.write(row);
  CHECK(w.rows() == 3);
  CHECK(w.rows_on_disk() == 0);  // 3 short rows stay in the buffer until commit
  w.commit();
  CHECK(w.rows_on_disk() == 3);
  CHECK(w.temporary().empty());
  CHECK_FALSE(fs::exists(temporary));
  CHECK(listing(dir.path) == std::vector<std::string>{"run.csv"});

  const Parsed p = parse(slurp(path));
  CHECK(p.header == std::vector<std::string>{"t", "x", "y"});
  REQUIRE(p.rows.size() == awkward.size());
  for (std::size_t i = 0; i < awkward.size(); ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      INFO("row " << i << ", column " << j << ": " << p.rows[i][j] << " written as " << awkward[i][j]);
      CHECK(same_bits(p.rows[i][j], awkward[i][j]));
    }
  // The shortest form: 1/3 is 0.3333333333333333 (16 digits), not %.17g's 0.33333333333333331.
  CHECK(slurp(path).find("0.3333333333333333,") != std::string::npos);
  CHECK(slurp(path).find("0.33333333333333331") == std::string::npos);

  // A new file gets the mode a plain create would: 0666 less the umask.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  CHECK(mode_of(path) == (0666 & ~mask));
}

TEST_CASE("CsvWriter: a commit replaces an existing trace and keeps its mode; no commit leaves it untouched",
          "[trace][csv_writer]")
{
  const TempDir dir;
  const std::string path = dir / "run.csv";
  spit(path, "old trace\n");
  REQUIRE(::chmod(path.c_str(), 0640) == 0);
  {
    CsvWriter w(path, {"t"});
    w.write({1.0});
    // Destroyed without commit (a failed run): the temporary file goes, the old trace stays.
  }
  CHECK(slurp(path) == "old trace\n");
  CHECK(listing(dir.path) == std::vector<std::string>{"run.csv"});
  {
    CsvWriter w(path, {"t"});
    w.write({2.5});
    w.commit();
  }
  CHECK(slurp(path) == "t\n2.5\n");
  CHECK(mode_of(path) == 0640);
}

TEST_CASE("CsvWriter: keep_partial moves the rows to a partial name no file has yet", "[trace][csv_writer]")
{
  const TempDir dir;
  const std::string path = dir / "run.csv";
  spit(path, "the earlier trace\n");
  std::string first, second;
  {
    CsvWriter w(path, {"t", "f"});
    CHECK(w.target().partial == dir / "run.partial.csv");
    w.write({0.0, 1.0});
    w.write({0.5, 2.0});
    first = w.keep_partial();
    CHECK(w.temporary().empty());
    CHECK(w.rows_on_disk() == 2);
  }
  CHECK(first == dir / "run.partial.csv");
  CHECK(slurp(first) == "t,f\n0,1\n0.5,2\n");
  {
    CsvWriter w(path, {"t", "f"});
    w.write({0.0, -1.0});
    second = w.keep_partial();
  }
  // The first partial is never replaced: the second goes to run.partial.1.csv.
  CHECK(second == dir / "run.partial.1.csv");
  CHECK(slurp(first) == "t,f\n0,1\n0.5,2\n");
  CHECK(slurp(second) == "t,f\n0,-1\n");
  {
    // A header alone is nothing to keep: no file, and the temporary file is gone.
    CsvWriter w(path, {"t", "f"});
    CHECK(w.keep_partial().empty());
  }
  CHECK(slurp(path) == "the earlier trace\n");
  CHECK(listing(dir.path) == std::vector<std::string>{"run.csv", "run.partial.1.csv", "run.partial.csv"});
}

TEST_CASE("CsvWriter: rows of the wrong width, no columns, and use after commit throw Error", "[trace][csv_writer]")
{
  const TempDir dir;
  const std::string path = dir / "run.csv";
  CHECK_THROWS_WITH(CsvWriter(path, std::vector<std::string>{}), Catch::Contains("at least one column"));
  CsvWriter w(path, {"t", "x"});
  CHECK_THROWS_AS(w.write({1.0}), Error);
  CHECK_THROWS_WITH(w.write({1.0, 2.0, 3.0}), Catch::Contains("a row has 3 values for 2 columns"));
  w.write({1.0, 2.0});
  w.commit();
  CHECK_THROWS_WITH(w.write({1.0, 2.0}), Catch::Contains("closed"));
  CHECK_THROWS_WITH(w.commit(), Catch::Contains("closed"));
  CHECK(slurp(path) == "t,x\n1,2\n");  // the bad rows never reached it
}

TEST_CASE("CsvWriter: a failed write names the file and the reason, and keep_partial drops a cut row",
          "[trace][csv_writer]")
{
  const TempDir dir;
  const std::string path = dir / "run.csv";
  // A file-size limit of 64 bytes: the header "t,x\n" (4 bytes) and rows "k,0.125\n" of 8 bytes
  // (k = 1 … 9) fit 7 whole rows in 60 bytes; the 8th is cut after 4 bytes, then EFBIG.
  std::string kept, message;
  long on_disk = -1;
  {
    const FileSizeLimit limit(64);
    CsvWriter w(path, {"t", "x"});
    for (int k = 1; k <= 9; ++k) w.write({double(k), 0.125});
    try {
      w.commit();
    } catch (const WriteError& e) {
      message = e.what();
    }
    on_disk = w.rows_on_disk();
    kept = w.keep_partial();
  }
  INFO(message);
  CHECK(message.find("'" + path + "'") != std::string::npos);
  CHECK(message.find(std::strerror(EFBIG)) != std::string::npos);
  CHECK(on_disk == 7);
  CHECK_FALSE(fs::exists(path));  // never committed
  REQUIRE(kept == dir / "run.partial.csv");
  std::string expected = "t,x\n";
  for (int k = 1; k <= 7; ++k) expected += std::to_string(k) + ",0.125\n";
  CHECK(slurp(kept) == expected);
}

TEST_CASE("CsvWriter: a descriptor is streamed to as it is; a failed stream names it", "[trace][csv_writer]")
{
  SECTION("a pipe given as /dev/fd/N")
  {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    const std::string path = "/dev/fd/" + std::to_string(fds[1]);
    CHECK(names_descriptor(path));
    {
      const auto target = check_output(path);
      CHECK(target.descriptor == fds[1]);
      CHECK(target.partial.empty());
      CsvWriter w(target, {"t", "v"});
      CHECK(w.streamed());
      CHECK(w.temporary().empty());
      w.write({0.25, -4.0});
      w.commit();
      CHECK(w.keep_partial().empty());
    }
    ::close(fds[1]);
    std::string text;
    char buffer[256];
    for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, std::size_t(n));
    ::close(fds[0]);
    CHECK(text == "t,v\n0.25,-4\n");
  }
  SECTION("/dev/full: the write fails with ENOSPC")
  {
    const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
    if (fd < 0) {
      WARN("no /dev/full here: the failing stream is not checked");
      return;
    }
    const std::string path = "/dev/fd/" + std::to_string(fd);
    CsvWriter w(check_output(path), {"t"});
    w.write({1.0});
    CHECK_THROWS_WITH(w.commit(), Catch::Contains("'" + path + "'") && Catch::Contains(std::strerror(ENOSPC)));
    CHECK_THROWS_WITH(w.write({2.0}), Catch::Contains("closed"));
    CHECK(w.keep_partial().empty());  // a stream keeps nothing of its own
    ::close(fd);
  }
}

TEST_CASE("check_output: refuses what a trace would destroy, naming the origin and the reason", "[trace][csv_writer]")
{
  const TempDir dir;
  const auto refuses = [](const std::string& path, const std::string& part,
                          const std::vector<std::string>& inputs = {}) {
    INFO(path);
    CHECK_THROWS_AS(check_output(path, inputs, "-o", "the trace"), ConfigError);
    CHECK_THROWS_WITH(check_output(path, inputs, "-o", "the trace"),
                      Catch::StartsWith("-o: ") && Catch::Contains(part));
  };
  refuses("", "the path of the trace is empty");
  refuses(dir / "sub/", "ends with '/'");
  refuses(dir.path, "is a directory");
  refuses(dir / "..", "is a directory");
  refuses(dir / "missing/run.csv", "cannot use the directory '" + dir / "missing" + "'");
  spit(dir / "plain", "x");
  refuses(dir / "plain/run.csv", "is not a directory");
  const std::string fifo = dir / "fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  refuses(fifo, "is a FIFO");
  refuses("/dev/null", "is a character device");
  // The config itself, under its own name, a hard link or a symlink to it.
  const std::string config = dir / "scenario.yaml";
  spit(config, "model: arm\n");
  refuses(config, "is the input '" + config + "'", {config});
  REQUIRE(::link(config.c_str(), (dir / "hard.csv").c_str()) == 0);
  refuses(dir / "hard.csv", "is the input '" + config + "'", {config});
  fs::create_symlink("scenario.yaml", dir / "soft.csv");
  refuses(dir / "soft.csv", "(-> '" + config + "') is the input", {config});
  // Descriptors: one that is not open, one open only for reading, and /proc entries that are none.
  refuses("/dev/fd/99999", "names descriptor 99999, which is not open");
  const int reading = ::open(config.c_str(), O_RDONLY | O_CLOEXEC);
  REQUIRE(reading >= 0);
  refuses("/dev/fd/" + std::to_string(reading), "descriptor " + std::to_string(reading) + " is not open for writing");
  ::close(reading);
  refuses("/proc/self/status", "is in /proc");
  // `what` and `origin` are the caller's.
  CHECK_THROWS_WITH(check_output("", {}, "cfg.yaml:3:9: output.file", "the mode shapes"),
                    "cfg.yaml:3:9: output.file: the path of the mode shapes is empty");
  if (::geteuid() != 0) {  // root writes anywhere
    const std::string locked = dir / "locked";
    fs::create_directory(locked);
    REQUIRE(::chmod(locked.c_str(), 0500) == 0);
    refuses(locked + "/run.csv", "cannot write in '" + locked + "'");
  }
}

TEST_CASE("check_output: a symlink is written through, to the file it names", "[trace][csv_writer]")
{
  const TempDir dir;
  fs::create_directory(dir / "real");
  // A relative link is read from the link's own directory: link -> real/run.csv.
  fs::create_symlink("real/run.csv", dir / "link.csv");
  const auto target = check_output(dir / "link.csv");
  CHECK(target.path == dir / "link.csv");
  CHECK(target.target == dir.path + "/real/run.csv");
  CHECK(target.partial == dir.path + "/real/run.partial.csv");
  CHECK(target.descriptor == -1);
  CHECK_FALSE(names_descriptor(dir / "link.csv"));
  {
    CsvWriter w(target, {"t"});
    w.write({3.0});
    w.commit();
  }
  CHECK(fs::is_symlink(dir / "link.csv"));  // not replaced by the trace
  CHECK(slurp(dir / "real/run.csv") == "t\n3\n");
  // A loop of links is refused, not followed for ever.
  fs::create_symlink("b", dir / "a");
  fs::create_symlink("a", dir / "b");
  CHECK_THROWS_WITH(check_output(dir / "a"), Catch::Contains("too many levels of symbolic links"));
}

TEST_CASE("derived_name: the extension replaced, the stem cut to the directory's limit", "[trace][csv_writer]")
{
  CHECK(derived_name("run1.csv", "_field.csv") == "run1_field.csv");
  CHECK(derived_name("out/a.b.csv", "_modes.csv") == "out/a.b_modes.csv");  // only the last extension goes
  CHECK(derived_name("noext", "_x.csv") == "noext_x.csv");
  CHECK(derived_name(".csv", "_x.csv") == ".csv_x.csv");  // a leading dot starts the stem (std::filesystem)
  CHECK(derived_name("/r.csv", "_x.csv") == "/r_x.csv");

  const TempDir dir;
  const long most = ::pathconf(dir.path.c_str(), _PC_NAME_MAX);
  REQUIRE(most > 20);
  // A stem of 2-byte characters (é = c3 a9) far beyond the limit: cut between characters.
  std::string stem;
  while (stem.size() < std::size_t(2 * most)) stem += "\xc3\xa9";
  const std::string name = fs::path(derived_name(dir / (stem + ".csv"), "_field.csv")).filename().string();
  CHECK(name.size() <= std::size_t(most));
  CHECK(name.size() >= std::size_t(most) - 1);  // cut no further than the character boundary needs
  REQUIRE(name.size() > 10);
  CHECK(name.substr(name.size() - 10) == "_field.csv");
  const std::string kept = name.substr(0, name.size() - 10);
  CHECK(kept.size() % 2 == 0);
  CHECK(stem.compare(0, kept.size(), kept) == 0);
  // The name can be created there.
  spit(dir / name, "x");
  CHECK(fs::exists(dir / name));
}

TEST_CASE("names_descriptor: descriptors and /proc entries, not files", "[trace][csv_writer]")
{
  CHECK(names_descriptor("/dev/stdout"));
  CHECK(names_descriptor("/proc/self/fd/2"));
  CHECK(names_descriptor("/proc/self/status"));  // in /proc, no basis for naming other files either
  CHECK_FALSE(names_descriptor("run.csv"));
  CHECK_FALSE(names_descriptor("/tmp/does/not/exist.csv"));
}
