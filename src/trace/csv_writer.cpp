#include "flexarm/trace/csv_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "flexarm/error.hpp"

namespace flexarm::trace {

namespace {

std::string reason(int error) { return std::strerror(error); }

std::string quoted(const std::string& path) { return "'" + printable(path) + "'"; }

std::string directory_of(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string name_of(const std::string& path)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

const char* kind_of(mode_t mode)
{
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

/// Follows symlinks at `path` (relative ones from the link's directory) to the name of the
/// file they lead to, which need not exist yet.
std::string resolve_links(const std::string& path, const std::string& origin)
{
  std::string p = path;
  for (int hops = 0;; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    if (hops == 40) throw ConfigError(origin + ": " + quoted(path) + ": too many levels of symbolic links");
    std::vector<char> buffer(std::size_t(std::max<off_t>(st.st_size, 255)) + 2);
    const ssize_t n = ::readlink(p.c_str(), buffer.data(), buffer.size() - 1);
    if (n < 0) throw ConfigError(origin + ": " + quoted(path) + ": cannot read the symbolic link: " + reason(errno));
    const std::string link(buffer.data(), std::size_t(n));
    p = link.front() == '/' || p.find('/') == std::string::npos ? link : directory_of(p) + "/" + link;
  }
}

bool same_file(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

/// Throws unless `file` is absent or a regular file that is none of the inputs.
void check_file(const std::string& file, const std::string& path, const std::vector<struct stat>& inputs,
                const std::vector<std::string>& input_names, const std::string& origin, const std::string& what,
                const std::string& option)
{
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw ConfigError(origin + ": " + quoted(file) + ": cannot use it as " + what + ": " + reason(errno));
  }
  const std::string shown = file == path ? quoted(path) : quoted(path) + " (-> " + quoted(file) + ")";
  if (S_ISDIR(st.st_mode)) throw ConfigError(origin + ": " + shown + " is a directory; name a file for " + what);
  if (!S_ISREG(st.st_mode)) {
    throw ConfigError(origin + ": " + shown + " is " + kind_of(st.st_mode) + "; " + what +
                      " must be a regular file (it is written to a temporary file and renamed over "
                      "the name, which would replace it)");
  }
  for (std::size_t i = 0; i < inputs.size(); ++i)
    if (same_file(st, inputs[i]))
      throw ConfigError(origin + ": " + shown + " is the input " + quoted(input_names[i]) + "; writing " + what +
                        " there would destroy it: choose another output name (" + option + ")");
}

}  // namespace

OutputTarget check_output(const std::string& path, const std::vector<std::string>& inputs, const std::string& origin,
                          const OutputRole& role)
{
  if (path.empty()) throw ConfigError(origin + ": the " + role.noun + " path is empty");
  if (path.back() == '/') throw ConfigError(origin + ": " + quoted(path) + " ends with '/': name a file, not a directory");
  std::vector<struct stat> input_stats;
  std::vector<std::string> input_names;
  for (const auto& in : inputs) {
    struct stat st {};
    if (::stat(in.c_str(), &st) == 0) {
      input_stats.push_back(st);
      input_names.push_back(in);
    }
  }
  OutputTarget out;
  out.path = path;
  out.target = resolve_links(path, origin);
  const std::string name = name_of(out.target);
  if (name == "." || name == "..") throw ConfigError(origin + ": " + quoted(path) + " is a directory; name a file");
  const std::string dir = directory_of(out.target);
  struct stat dst {};
  if (::stat(dir.c_str(), &dst) != 0)
    throw ConfigError(origin + ": " + quoted(path) + ": cannot use the directory " + quoted(dir) + ": " +
                      reason(errno));
  if (!S_ISDIR(dst.st_mode)) throw ConfigError(origin + ": " + quoted(path) + ": " + quoted(dir) + " is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw ConfigError(origin + ": " + quoted(path) + ": cannot write in " + quoted(dir) + ": " + reason(errno));
  check_file(out.target, path, input_stats, input_names, origin, "the " + role.noun, role.option);
  const auto dot = name.find_last_of('.');
  const std::string stem = dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
  out.partial = (dir == "." && out.target.find('/') == std::string::npos ? "" : dir + "/") + stem + ".partial.csv";
  check_file(out.partial, out.partial, input_stats, input_names, origin, "the partial " + role.noun, role.option);
  return out;
}

CsvWriter::CsvWriter(std::string path, std::vector<std::string> columns)
    : CsvWriter(check_output(path), std::move(columns))
{
}

CsvWriter::CsvWriter(OutputTarget target, std::vector<std::string> columns)
    : out_(std::move(target)), columns_(std::move(columns))
{
  if (columns_.empty()) throw Error("CsvWriter: a trace needs at least one column");
  const std::string dir = directory_of(out_.target);
  std::string pattern = (out_.target.find('/') == std::string::npos ? "" : dir + "/") + "." + name_of(out_.target) +
                        ".XXXXXX.tmp";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  fd_ = ::mkostemps(name.data(), 4, O_CLOEXEC);  // O_CREAT | O_EXCL: never an existing file
  if (fd_ < 0) throw ConfigError(quoted(out_.path) + ": cannot create a temporary file in " + quoted(dir) + ": " +
                                 reason(errno));
  temporary_ = name.data();
  // mkstemp makes the file 0600; give it the mode (and owner) a plain create or the file it
  // replaces would have.
  struct stat st {};
  if (::stat(out_.target.c_str(), &st) == 0) {
    (void)::fchmod(fd_, st.st_mode & 07777);
    if (::geteuid() == 0) (void)::fchown(fd_, st.st_uid, st.st_gid);
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    (void)::fchmod(fd_, 0666 & ~mask);
  }
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    buffer_ += columns_[i];
    buffer_ += i + 1 < columns_.size() ? ',' : '\n';
  }
}

CsvWriter::~CsvWriter()
{
  if (fd_ >= 0) ::close(fd_);
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
}

void CsvWriter::write(const std::vector<double>& row)
{
  if (row.size() != columns_.size()) throw Error("CsvWriter: a row has " + std::to_string(row.size()) + " values for " +
                                                 std::to_string(columns_.size()) + " columns");
  if (failed_ || fd_ < 0) throw Error("CsvWriter::write: the trace is closed");
  // The shortest text that reads back as the same double (std::to_chars): exact, and several
  // times faster than printf's %.17g, which dominated long runs.
  char number[32];
  for (std::size_t i = 0; i < row.size(); ++i) {
    char* end = std::to_chars(number, number + sizeof number - 1, row[i]).ptr;
    *end++ = i + 1 < row.size() ? ',' : '\n';
    buffer_.append(number, std::size_t(end - number));
  }
  ++buffered_rows_;
  if (buffer_.size() >= (std::size_t(1) << 20)) flush();
}

void CsvWriter::flush()
{
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      // What reached the disk whole: up to the last newline written.
      const auto last = done == 0 ? std::string::npos : buffer_.rfind('\n', done - 1);
      if (last != std::string::npos) {
        const long newlines = long(std::count(buffer_.begin(), buffer_.begin() + long(last) + 1, '\n'));
        const bool header_pending = complete_ == 0;
        complete_ += (long long)(last + 1);
        rows_on_disk_ += newlines - (header_pending ? 1 : 0);
      }
      failed_ = true;
      buffer_.clear();
      buffered_rows_ = 0;
      throw WriteError(quoted(out_.target) + ": writing the trace failed: " + reason(error));
    }
    done += std::size_t(n);
  }
  complete_ += (long long)buffer_.size();
  rows_on_disk_ += buffered_rows_;
  buffer_.clear();
  buffered_rows_ = 0;
}

void CsvWriter::close_file()
{
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0 && errno != EINTR) {
    failed_ = true;
    throw WriteError(quoted(out_.target) + ": writing the trace failed: " + reason(errno));
  }
}

void CsvWriter::commit()
{
  if (fd_ < 0 || failed_) throw Error("CsvWriter::commit: the trace is closed");
  flush();
  if (::fsync(fd_) != 0 && errno != EINVAL) {
    failed_ = true;
    throw WriteError(quoted(out_.target) + ": writing the trace failed (fsync): " + reason(errno));
  }
  close_file();
  if (::rename(temporary_.c_str(), out_.target.c_str()) != 0) {
    failed_ = true;
    throw WriteError(quoted(out_.target) + ": cannot move the trace into place: " + reason(errno));
  }
  temporary_.clear();
  const int dir = ::open(directory_of(out_.target).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {  // make the rename durable; a file system that cannot is no reason to fail
    (void)::fsync(dir);
    ::close(dir);
  }
}

std::string CsvWriter::keep_partial()
{
  if (temporary_.empty()) throw Error("CsvWriter::keep_partial: nothing to keep");
  if (fd_ >= 0) {
    if (!failed_) {
      try {
        flush();
      } catch (const WriteError&) {  // keep what reached the disk whole
      }
    }
    if (failed_) (void)::ftruncate(fd_, off_t(complete_));
    (void)::fsync(fd_);
    ::close(fd_);
    fd_ = -1;
  }
  if (::rename(temporary_.c_str(), out_.partial.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary_.c_str());
    temporary_.clear();
    throw WriteError(quoted(out_.partial) + ": cannot keep the partial trace: " + reason(error));
  }
  temporary_.clear();
  return out_.partial;
}

}  // namespace flexarm::trace
