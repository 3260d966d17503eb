// jointdyn/io/writers/output_lock.hpp: guarding a run's outputs before it starts. An OutputLock is an
// exclusive flock(2) on `<path>.lock`, so a second run writing the same output says it is busy
// instead of replacing the first one's files (the kernel drops the lock when a process ends, even
// by kill -9); check_output_path() finds an unwritable destination before the run, not after it.
#pragma once
#include <string>

#include "io/writers/signal_cleanup.hpp"

namespace jointdyn::io {

class OutputLock {
 public:
  //! Take the lock of `path` (the file `<path>.lock`, created if needed). InputError(path, "is
  //! being written by another jointdyn run ...") when another process holds it, and when the lock
  //! file cannot be created (the folder is missing or not writable).
  explicit OutputLock(const std::string& path);
  //! Releases the lock and removes the lock file.
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string lock_path_;
  int fd_ = -1;
  bool nested_ = false;     //!< this process already held it: only counted
  SignalCleanup cleanup_;   //!< the lock file is removed when a signal ends the run
};

//! InputError(path, ...) unless a file can be created beside `path` (a temporary, removed at once)
//! and `path` is not a folder: the check an output set makes when it stages, made before a long run.
void check_output_path(const std::string& path);

}  // namespace jointdyn::io
