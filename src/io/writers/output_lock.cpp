// jointdyn/io/writers/output_lock.cpp
#include "io/writers/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>

#include "core/error.hpp"

namespace jointdyn::io {
namespace {
// Locks this process holds, by lock file, with a count: the same process taking one again (a
// bench journal's final write through an OutputSet) nests instead of finding itself busy.
std::mutex g_mutex;
std::map<std::string, int> g_held;
}  // namespace

OutputLock::OutputLock(const std::string& path) : lock_path_(path + ".lock") {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    const auto it = g_held.find(lock_path_);
    if (it != g_held.end()) {
      ++it->second;
      nested_ = true;
      return;
    }
  }
  // The lock file is removed by its holder at the end: a run that opened the old one before then
  // would hold a lock on a file nobody else sees, so the inode is checked after locking (retry).
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0)
      throw InputError(path, std::string("cannot create the lock file ") + lock_path_ + ": " + std::strerror(errno) +
                                 " (does the folder exist and is it writable?)");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw InputError(path, "is being written by another jointdyn run (it holds " + lock_path_ +
                                   "); wait for it to finish or choose another output file");
      throw InputError(path, std::string("cannot lock ") + lock_path_ + ": " + std::strerror(err));
    }
    struct stat held {}, now {};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev) {
      fd_ = fd;
      cleanup_ = SignalCleanup::remove_path(lock_path_);
      std::lock_guard<std::mutex> lock(g_mutex);
      g_held[lock_path_] = 1;
      return;
    }
    ::close(fd);  // removed or replaced meanwhile: take the current one
  }
  throw InputError(path, "cannot take the lock " + lock_path_ + " (it keeps being replaced)");
}

OutputLock::~OutputLock() {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (nested_) {
      --g_held[lock_path_];
      return;
    }
    if (fd_ >= 0) g_held.erase(lock_path_);
  }
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still held: nobody can take the old file after this
  ::close(fd_);
}

void check_output_path(const std::string& path) {
  if (path.empty()) throw InputError("", "empty output file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(path, "is a directory; expected an output file name");
  std::string tmpl = path + ".tmpXXXXXX";
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    throw InputError(path, std::string("cannot write output file (") + std::strerror(errno) +
                               "; does the folder exist and is it writable?)");
  ::close(fd);
  ::unlink(tmpl.c_str());
}

}  // namespace jointdyn::io
