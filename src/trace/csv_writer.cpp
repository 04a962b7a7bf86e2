#include "flexarm/trace/csv_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <fcntl.h>
#include <linux/magic.h>
#include <sys/stat.h>
#include <sys/statfs.h>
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

/// `name` in the directory of `path` ("a/b.csv", "x" -> "a/x"; "b.csv", "x" -> "x").
std::string beside(const std::string& path, const std::string& name)
{
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? name : path.substr(0, slash + 1) + name;
}

/// A file name's stem as std::filesystem has it: without its last extension; a name that
/// starts with its only dot (".csv") is all stem.
std::string stem_of(const std::string& name)
{
  const auto dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

/// prefix + stem + suffix, the stem cut (at a UTF-8 character boundary) so that the name fits
/// the limit on a name's length in `dir` (255 bytes on most file systems).
std::string fitted(const std::string& dir, const std::string& prefix, std::string stem, const std::string& suffix)
{
  const long limit = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  const std::size_t most = std::size_t(limit > 0 ? limit : 255);
  const std::size_t room = most - std::min<std::size_t>(prefix.size() + suffix.size(), most / 2);
  if (stem.size() > room) {
    std::size_t cut = room;
    while (cut > 0 && (static_cast<unsigned char>(stem[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
    stem.resize(cut);
  }
  return prefix + stem + suffix;
}

/// The n-th name tried for the partial trace of `target`: <stem>.partial.csv, <stem>.partial.1.csv, …
std::string partial_name(const std::string& target, int n)
{
  const std::string suffix = n == 0 ? ".partial.csv" : ".partial." + std::to_string(n) + ".csv";
  return beside(target, fitted(directory_of(target), "", stem_of(name_of(target)), suffix));
}

/// Creates ".<name>.XXXXXX.tmp" exclusively beside `out`'s target, with the mode (and owner) a
/// plain create or the file it replaces would have; returns its descriptor and sets `name`.
int create_temporary(const OutputTarget& out, std::string& name)
{
  const std::string origin = out.origin.empty() ? "" : out.origin + ": ";
  const std::string dir = directory_of(out.target);
  const std::string pattern = beside(out.target, fitted(dir, ".", name_of(out.target), ".XXXXXX.tmp"));
  std::vector<char> chars(pattern.begin(), pattern.end());
  chars.push_back('\0');
  const int fd = ::mkostemps(chars.data(), 4, O_CLOEXEC);  // O_CREAT | O_EXCL: never an existing file
  if (fd < 0)
    throw ConfigError(origin + quoted(out.path) + ": cannot create a temporary file in " + quoted(dir) + ": " +
                      reason(errno));
  name = chars.data();
  // mkstemp makes the file 0600.
  struct stat st {};
  if (::stat(out.target.c_str(), &st) == 0) {
    (void)::fchmod(fd, st.st_mode & 07777);
    if (::geteuid() == 0) (void)::fchown(fd, st.st_uid, st.st_gid);
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    (void)::fchmod(fd, 0666 & ~mask);
  }
  return fd;
}

/// Makes a rename in `file`'s directory durable; a file system that cannot is no reason to fail.
void sync_directory_of(const std::string& file)
{
  const int dir = ::open(directory_of(file).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)::fsync(dir);
    ::close(dir);
  }
}

/// rename(2) that never replaces a file: false, errno EEXIST, when `to` exists.
bool rename_new(const std::string& from, const std::string& to)
{
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return true;
  if (errno != EINVAL && errno != ENOSYS) return false;
  // No RENAME_NOREPLACE on this file system (NFS): link(2) does not replace either.
  if (::link(from.c_str(), to.c_str()) != 0) return false;
  ::unlink(from.c_str());
  return true;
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

bool on_procfs(const std::string& dir)
{
  struct statfs fs {};
  return ::statfs(dir.c_str(), &fs) == 0 && fs.f_type == PROC_SUPER_MAGIC;
}

/// N for a name that is a descriptor number ("0" … "99999999"), else -1.
int descriptor_number(const std::string& name)
{
  if (name.empty() || name.size() > 8 || name.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::stoi(name);
}

bool same_file(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

/// What `path` leads to: a file's name (which need not exist yet) or one of this process's
/// descriptors (descriptor >= 0, file: the /proc entry reached).
struct Resolved {
  std::string file;
  int descriptor = -1;
};

/// The descriptor of this process that `entry`, a name in /proc (the user's `path` led there),
/// stands for. Only a process's fd/N entries name descriptors: anything else in /proc, a
/// descriptor that is not open, and another process's descriptor are refused.
int descriptor_of(const std::string& entry, const std::string& path, const std::string& origin)
{
  const std::string shown = entry == path ? quoted(path) : quoted(path) + " (-> " + quoted(entry) + ")";
  const int n = descriptor_number(name_of(entry));
  struct stat link {};
  if (n < 0 || ::lstat(entry.c_str(), &link) != 0 || !S_ISLNK(link.st_mode)) {
    if (n >= 0 && ::fcntl(n, F_GETFD) < 0)
      throw ConfigError(origin + ": " + shown + " names descriptor " + std::to_string(n) + ", which is not open");
    throw ConfigError(origin + ": " + shown +
                      " is in /proc; an output is a regular file or one of flexsim's own "
                      "open descriptors (/dev/stdout, /dev/stderr, /dev/fd/N)");
  }
  struct stat open {
  }, mine{};
  if (::stat(entry.c_str(), &open) != 0 || ::fstat(n, &mine) != 0 || !same_file(open, mine))
    throw ConfigError(origin + ": " + shown +
                      " is a descriptor of another process; flexsim writes to its own "
                      "(/dev/stdout, /dev/stderr, /dev/fd/N) or to a file");
  return n;
}

/// Follows symlinks at `path` (relative ones from the link's directory) to the name of the
/// file they lead to, or to the descriptor they name (/dev/stdout -> /proc/self/fd/1).
Resolved resolve(const std::string& path, const std::string& origin)
{
  std::string p = path;
  for (int hops = 0;; ++hops) {
    if (on_procfs(directory_of(p))) return {p, descriptor_of(p, path, origin)};
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return {p, -1};
    if (hops == 40) throw ConfigError(origin + ": " + quoted(path) + ": too many levels of symbolic links");
    std::vector<char> buffer(std::size_t(std::max<off_t>(st.st_size, 255)) + 2);
    const ssize_t n = ::readlink(p.c_str(), buffer.data(), buffer.size() - 1);
    if (n < 0) throw ConfigError(origin + ": " + quoted(path) + ": cannot read the symbolic link: " + reason(errno));
    const std::string link(buffer.data(), std::size_t(n));
    p = link.front() == '/' || p.find('/') == std::string::npos ? link : directory_of(p) + "/" + link;
  }
}

/// The input among `inputs` that `st` is, or nullptr.
const std::string* input_among(const struct stat& st, const std::vector<std::string>& inputs)
{
  for (const auto& in : inputs) {
    struct stat is {};
    if (::stat(in.c_str(), &is) == 0 && same_file(st, is)) return &in;
  }
  return nullptr;
}

std::string destroys(const std::string& shown, const std::string& input, const std::string& origin,
                     const std::string& what)
{
  return origin + ": " + shown + " is the input " + quoted(input) + "; writing " + what +
         " there would destroy it: choose another name";
}

/// Throws unless descriptor `n` (named by `path`) is open for writing and none of the inputs.
void check_descriptor(int n, const std::string& path, const std::vector<std::string>& inputs, const std::string& origin,
                      const std::string& what)
{
  const int flags = ::fcntl(n, F_GETFL);
  if (flags < 0 || (flags & O_ACCMODE) == O_RDONLY)
    throw ConfigError(origin + ": " + quoted(path) + ": descriptor " + std::to_string(n) + " is not open for writing");
  struct stat st {};
  if (::fstat(n, &st) == 0)
    if (const std::string* input = input_among(st, inputs))
      throw ConfigError(destroys(quoted(path), *input, origin, what));
}

/// Throws unless `file` is absent or a regular file that is none of the inputs.
void check_file(const std::string& file, const std::string& path, const std::vector<std::string>& inputs,
                const std::string& origin, const std::string& what)
{
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    throw ConfigError(origin + ": " + quoted(file) + ": cannot use it for " + what + ": " + reason(errno));
  }
  const std::string shown = file == path ? quoted(path) : quoted(path) + " (-> " + quoted(file) + ")";
  if (S_ISDIR(st.st_mode)) throw ConfigError(origin + ": " + shown + " is a directory; name a file for " + what);
  if (!S_ISREG(st.st_mode)) {
    throw ConfigError(origin + ": " + shown + " is " + kind_of(st.st_mode) + "; " + what +
                      " must be a regular file (it is written to a temporary file and renamed over "
                      "the name, which would replace it)");
  }
  if (const std::string* input = input_among(st, inputs)) throw ConfigError(destroys(shown, *input, origin, what));
}

}  // namespace

OutputTarget check_output(const std::string& path, const std::vector<std::string>& inputs, const std::string& origin,
                          const std::string& what)
{
  if (path.empty()) throw ConfigError(origin + ": the path of " + what + " is empty");
  if (path.back() == '/')
    throw ConfigError(origin + ": " + quoted(path) + " ends with '/': name a file, not a directory");
  OutputTarget out;
  out.path = path;
  out.origin = origin;
  const Resolved r = resolve(path, origin);
  if (r.descriptor >= 0) {
    check_descriptor(r.descriptor, path, inputs, origin, what);
    out.target = path;
    out.descriptor = r.descriptor;
    return out;
  }
  out.target = r.file;
  const std::string name = name_of(out.target);
  if (name == "." || name == "..") throw ConfigError(origin + ": " + quoted(path) + " is a directory; name a file");
  const std::string dir = directory_of(out.target);
  struct stat dst {};
  if (::stat(dir.c_str(), &dst) != 0)
    throw ConfigError(origin + ": " + quoted(path) + ": cannot use the directory " + quoted(dir) + ": " +
                      reason(errno));
  if (!S_ISDIR(dst.st_mode))
    throw ConfigError(origin + ": " + quoted(path) + ": " + quoted(dir) + " is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw ConfigError(origin + ": " + quoted(path) + ": cannot write in " + quoted(dir) + ": " + reason(errno));
  check_file(out.target, path, inputs, origin, what);
  out.partial = partial_name(out.target, 0);  // never an existing file's name when kept: no check needed
  return out;
}

bool names_descriptor(const std::string& path)
{
  try {
    return resolve(path, "").descriptor >= 0;
  } catch (const ConfigError&) {  // in /proc, but no descriptor of this process
    return true;
  }
}

std::string derived_name(const std::string& path, const std::string& suffix)
{
  return beside(path, fitted(directory_of(path), "", stem_of(name_of(path)), suffix));
}

CsvWriter::CsvWriter(std::string path, std::vector<std::string> columns)
    : CsvWriter(check_output(path), std::move(columns))
{
}

CsvWriter::CsvWriter(OutputTarget target, std::vector<std::string> columns)
    : out_(std::move(target)), columns_(std::move(columns))
{
  if (columns_.empty()) throw Error("CsvWriter: a trace needs at least one column");
  const std::string origin = out_.origin.empty() ? "" : out_.origin + ": ";
  if (streamed()) {
    fd_ = ::fcntl(out_.descriptor, F_DUPFD_CLOEXEC, 3);  // a copy: the caller may repoint the original
    if (fd_ < 0)
      throw ConfigError(origin + quoted(out_.path) + ": cannot use descriptor " + std::to_string(out_.descriptor) +
                        ": " + reason(errno));
  } else {
    fd_ = create_temporary(out_, temporary_);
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

void CsvWriter::write(const std::vector<double>& row) { write(row, row.size(), {}); }

void CsvWriter::write(const std::vector<double>& row, std::size_t label_column, const std::string& label)
{
  if (label.find_first_of(",\"\r\n") != std::string::npos) throw Error("CsvWriter: a label must be a plain word");
  if (row.size() != columns_.size())
    throw Error("CsvWriter: a row has " + std::to_string(row.size()) + " values for " +
                std::to_string(columns_.size()) + " columns");
  if (failed_ || fd_ < 0) throw Error("CsvWriter::write: the trace is closed");
  // The shortest text that reads back as the same double (std::to_chars): exact, and several
  // times faster than printf's %.17g, which dominated long runs.
  char number[32];
  for (std::size_t i = 0; i < row.size(); ++i) {
    const char separator = i + 1 < row.size() ? ',' : '\n';
    if (i == label_column) {
      buffer_ += label;
      buffer_ += separator;
      continue;
    }
    char* end = std::to_chars(number, number + sizeof number - 1, row[i]).ptr;
    *end++ = separator;
    buffer_.append(number, std::size_t(end - number));
  }
  ++buffered_rows_;
  if (buffer_.size() >= (std::size_t(1) << 20)) flush();
}

void CsvWriter::fail(const std::string& doing, int error)
{
  failed_ = true;
  throw WriteError(quoted(out_.target) + ": " + doing + ": " + reason(error));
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
      buffer_.clear();
      buffered_rows_ = 0;
      fail("writing the trace failed", error);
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
  if (::close(fd) != 0 && errno != EINTR) fail("writing the trace failed", errno);
}

void CsvWriter::commit()
{
  if (fd_ < 0 || failed_) throw Error("CsvWriter::commit: the trace is closed");
  flush();
  // A pipe or a terminal cannot be synced (EINVAL): nothing is lost by that.
  if (::fsync(fd_) != 0 && errno != EINVAL) fail("writing the trace failed (fsync)", errno);
  close_file();
  if (streamed()) return;
  if (::rename(temporary_.c_str(), out_.target.c_str()) != 0) fail("cannot move the trace into place", errno);
  temporary_.clear();
  sync_directory_of(out_.target);
}

std::string CsvWriter::keep_partial()
{
  if (fd_ >= 0) {
    if (!failed_) {
      try {
        flush();
      } catch (const WriteError&) {  // keep what reached the disk whole
      }
    }
    if (failed_ && !streamed()) (void)::ftruncate(fd_, off_t(complete_));
    (void)::fsync(fd_);
    ::close(fd_);
    fd_ = -1;
  }
  if (streamed()) return "";
  if (temporary_.empty()) throw Error("CsvWriter::keep_partial: nothing to keep");
  if (rows_on_disk_ == 0) {  // a header alone is nothing to keep
    ::unlink(temporary_.c_str());
    temporary_.clear();
    return "";
  }
  int error = EEXIST;
  for (int n = 0; n < 1000 && error == EEXIST; ++n) {
    const std::string name = partial_name(out_.target, n);
    if (rename_new(temporary_, name)) {
      temporary_.clear();
      return name;
    }
    error = errno;
  }
  const std::string left = temporary_;
  temporary_.clear();  // the rows stay where they are
  throw WriteError(quoted(out_.partial) + ": cannot keep the partial trace (" + reason(error) + "); its rows are in " +
                   quoted(left));
}

void write_text_file(const OutputTarget& target, const std::string& text)
{
  if (target.descriptor >= 0) throw Error("write_text_file: " + quoted(target.path) + " is a stream, not a file");
  std::string temporary;
  const int fd = create_temporary(target, temporary);
  const auto fail = [&](const std::string& doing, int error) {
    ::close(fd);
    ::unlink(temporary.c_str());
    throw WriteError(quoted(target.target) + ": " + doing + ": " + reason(error));
  };
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("writing failed", n < 0 ? errno : ENOSPC);
    done += std::size_t(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) fail("writing failed (fsync)", errno);
  if (::close(fd) != 0 && errno != EINTR) {
    ::unlink(temporary.c_str());
    throw WriteError(quoted(target.target) + ": writing failed: " + reason(errno));
  }
  if (::rename(temporary.c_str(), target.target.c_str()) != 0) {
    const int error = errno;
    ::unlink(temporary.c_str());
    throw WriteError(quoted(target.target) + ": cannot move the file into place: " + reason(error));
  }
  sync_directory_of(target.target);
}

}  // namespace flexarm::trace
