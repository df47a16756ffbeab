#include "areabench/fileio.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <vector>

#include "areabench/errors.hpp"
#include "areabench/format.hpp"
#include "areabench/limits.hpp"

namespace areabench {

namespace {

std::string kind_of(mode_t m) {
  if (S_ISREG(m)) return "a regular file";
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISDIR(m)) return "a folder";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::string err_text(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string link_target(const std::string& path) {
  std::vector<char> buf(PATH_MAX + 1);
  const ssize_t n = ::readlink(path.c_str(), buf.data(), buf.size() - 1);
  return n < 0 ? std::string("(unreadable: ") + std::strerror(errno) + ")" : std::string(buf.data(), static_cast<size_t>(n));
}

// "" when the path may be written, else what is wrong with it.
std::string output_problem(const std::string& path) {
  if (path.empty()) return "expected a file name, got an empty path";
  if (path.back() == '/') return "expected a file name, got a folder name (ends with '/')";
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (S_ISREG(st.st_mode)) return "";
    if (S_ISLNK(st.st_mode))
      return "expected a regular file or a new name, found a symbolic link to '" + link_target(path) +
             "': symbolic links are not followed or replaced; give the target itself";
    return "expected a regular file or a new name, found " + kind_of(st.st_mode) +
           ": only regular files are replaced (a device, FIFO, socket or folder never is)";
  }
  const int err = errno;
  if (err != ENOENT) return "cannot inspect the path: " + err_text(err);
  const std::string dir = folder_of(path);
  struct stat ds {};
  if (::stat(dir.c_str(), &ds) != 0) {
    const int e2 = errno;
    return "expected a file in an existing folder; folder '" + dir + "': " + err_text(e2) + " (folders are not created)";
  }
  if (!S_ISDIR(ds.st_mode)) return "expected a file in an existing folder; '" + dir + "' is " + kind_of(ds.st_mode);
  return "";
}

}  // namespace

std::string path_kind(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return "";
  return kind_of(st.st_mode);
}

void check_output_path(const std::string& path, const std::string& label) {
  const std::string p = output_problem(path);
  if (!p.empty()) throw InputError(path, label, p);
}

AtomicOutput::AtomicOutput(std::string path, std::string label) : path_(std::move(path)), label_(std::move(label)) {
  check_output_path(path_, label_);
  std::string tmpl = path_ + ".tmp.XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  fd_ = ::mkstemp(buf.data());
  if (fd_ < 0) {
    const int err = errno;
    throw InputError(path_, label_, "cannot create a temporary file in '" + folder_of(path_) + "': " + err_text(err));
  }
  tmp_ = buf.data();
  // mkstemp creates 0600; give the file the mode an ordinary open() would (0666 minus umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, 0666 & ~mask);
}

AtomicOutput::~AtomicOutput() {
  if (fd_ >= 0) ::close(fd_);
  if (!done_ && !tmp_.empty()) ::unlink(tmp_.c_str());
}

void AtomicOutput::fail(const std::string& what, int err) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  done_ = true;
  std::string hint;
  if (err == ENOSPC || err == EDQUOT) hint = "; the disk (or quota) is full";
  if (err == EFBIG) hint = "; the file-size limit (ulimit -f) is reached";
  throw InputError(path_, label_, what + ": " + err_text(err) + hint + "; '" + path_ + "' was left as it was");
}

void AtomicOutput::write(std::string_view bytes) {
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      fail("cannot write the temporary file", err);
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
}

void AtomicOutput::commit() {
  if (::fsync(fd_) != 0) {
    const int err = errno;
    fail("cannot flush the temporary file to disk", err);
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    fail("cannot close the temporary file", err);
  }
  // The path may have changed since the constructor (another process made it a link or a FIFO).
  if (const std::string p = output_problem(path_); !p.empty()) {
    ::unlink(tmp_.c_str());
    done_ = true;
    throw InputError(path_, label_, p);
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    fail("cannot move the temporary file into place", err);
  }
  done_ = true;
  // The rename itself is durable once the folder is synced; failing that is not an error of the file.
  const int dfd = ::open(folder_of(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_file_atomic(const std::string& path, std::string_view bytes, const std::string& label) {
  AtomicOutput out(path, label);
  out.write(bytes);
  out.commit();
}

std::string read_input_file(const std::string& path, const std::string& label) {
  const double max_mb = limits().max_input_mb;
  // O_NONBLOCK: opening a FIFO without a writer returns at once instead of waiting.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw InputError(label, "(file)", "cannot open '" + path + "' for reading: " + err_text(err));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    throw InputError(label, "(file)", "cannot inspect '" + path + "': " + err_text(err));
  }
  if (!S_ISREG(st.st_mode))
    throw InputError(label, "(file)",
                     "expected a regular file, '" + path + "' is " + kind_of(st.st_mode) +
                         " (devices, FIFOs, sockets and folders are not read)");
  const double cap = max_mb * 1024.0 * 1024.0;
  auto too_big = [&](double bytes) {
    return InputError(label, "(file)",
                      "expected an input file of at most " + num(max_mb, 6) + " MB, '" + path + "' has " +
                          (bytes > static_cast<double>(st.st_size) ? "more than " : "") + num(bytes / (1024.0 * 1024.0), 6) +
                          " MB (set AREABENCH_MAX_INPUT_MB to raise the limit)");
  };
  if (static_cast<double>(st.st_size) > cap) throw too_big(static_cast<double>(st.st_size));
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string text;
  text.reserve(static_cast<size_t>(st.st_size));
  // Files whose size is not known in advance (/proc) or that grow while read stop at the cap.
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      throw InputError(label, "(file)", "cannot read '" + path + "': " + err_text(err));
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (static_cast<double>(text.size()) > cap) throw too_big(static_cast<double>(text.size()));
  }
  return text;
}

bool ensure_folder(const std::string& path, const std::string& label) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return false;
    throw InputError(path, label, "expected a folder (or a new name in an existing folder), found " + kind_of(st.st_mode));
  }
  const int err = errno;
  if (err != ENOENT) throw InputError(path, label, "cannot inspect the folder: " + err_text(err));
  std::string trimmed = path;
  while (trimmed.size() > 1 && trimmed.back() == '/') trimmed.pop_back();
  const std::string parent = folder_of(trimmed);
  struct stat ps {};
  if (::stat(parent.c_str(), &ps) != 0 || !S_ISDIR(ps.st_mode))
    throw InputError(path, label,
                     "expected a folder whose parent exists; '" + parent + "' is not a folder (only the last level is created)");
  if (::mkdir(trimmed.c_str(), 0777) != 0) {
    const int e2 = errno;
    if (e2 == EEXIST && ::stat(trimmed.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return false;  // made concurrently
    throw InputError(path, label, "cannot create the folder: " + err_text(e2));
  }
  return true;
}

}  // namespace areabench
