// jointdyn/io/data/input_file.cpp
#include "io/data/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "core/error.hpp"

namespace jointdyn::io {

size_t limit_from_env(const char* variable, size_t fallback) {
  const char* env = std::getenv(variable);
  if (!env || !*env) return fallback;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (errno != 0 || end == env || v == 0 || env[0] == '-') return fallback;
  unsigned shift = 0;
  if (*end == 'k' || *end == 'K') shift = 10, ++end;
  else if (*end == 'M') shift = 20, ++end;
  else if (*end == 'G') shift = 30, ++end;
  if (*end != '\0' || (shift && v > (~0ULL >> shift))) return fallback;
  return static_cast<size_t>(v << shift);
}

size_t max_csv_bytes() { return limit_from_env("JOINTDYN_MAX_CSV_BYTES", size_t{4} << 30); }
size_t max_config_bytes() { return limit_from_env("JOINTDYN_MAX_CONFIG_BYTES", size_t{4} << 20); }
size_t max_csv_columns() { return limit_from_env("JOINTDYN_MAX_CSV_COLUMNS", 10'000); }
size_t max_urdf_links() { return limit_from_env("JOINTDYN_MAX_URDF_LINKS", 10'000); }

namespace {

std::string kind_problem(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISDIR(mode)) return "is a directory, not a file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a regular file";
  if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

//! What an open()/stat() errno means for this path.
std::string errno_problem(const std::string& path, int err) {
  struct stat lst {};
  switch (err) {
    case ENOENT:
      if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) return "is a dangling symbolic link";
      return "does not exist";
    case ELOOP: return "is a symbolic-link loop";
    case EACCES: return "cannot be read (permission denied)";
    case ENOTDIR: return "does not exist (a part of the path is not a directory)";
    case ENAMETOOLONG: return "has a name too long";
    default: return std::string("cannot be opened: ") + std::strerror(err);
  }
}

}  // namespace

std::string regular_file_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno_problem(path, errno);
  return kind_problem(st.st_mode);
}

std::string read_input_file(const std::string& path, const std::string& what, size_t max_bytes,
                            const char* limit_variable) {
  // O_NONBLOCK: opening a FIFO with no writer would wait forever; the type is checked right after.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) throw InputError(path, what + " " + errno_problem(path, errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path, what + " cannot be read: " + std::strerror(errno));
  if (const std::string p = kind_problem(st.st_mode); !p.empty()) throw InputError(path, what + " " + p);
  auto too_big = [&](unsigned long long bytes, bool at_least) {
    return InputError(path, what + " is " + (at_least ? "more than " : "") + std::to_string(bytes) +
                                " bytes, over the limit of " + std::to_string(max_bytes) + " (raise it with " +
                                limit_variable + "=BYTES)");
  };
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) throw too_big(static_cast<unsigned long long>(st.st_size), false);
  std::string text;
  text.resize(static_cast<size_t>(st.st_size) + 1);  // +1: a file growing while read is seen
  size_t have = 0;
  for (;;) {
    if (have == text.size()) {
      if (text.size() > max_bytes) throw too_big(max_bytes, true);
      text.resize(std::min(max_bytes + 1, text.size() * 2 + 4096));
    }
    const ssize_t n = ::read(fd, text.data() + have, text.size() - have);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, what + " cannot be read: " + std::strerror(errno));
    if (n == 0) break;
    have += static_cast<size_t>(n);
  }
  if (have > max_bytes) throw too_big(max_bytes, true);
  text.resize(have);
  return text;
}

}  // namespace jointdyn::io
