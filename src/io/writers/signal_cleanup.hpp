// jointdyn/io/writers/signal_cleanup.hpp: what an interrupted run must not leave behind. Temporary files
// and folders (OutputSet's `<path>.tmpXXXXXX`, the plot folder) and child process groups (gnuplot)
// are registered while they exist; when SIGINT, SIGTERM or SIGHUP ends the program, a handler
// (installed on first use, unless the signal is ignored) kills the groups, removes the files, then
// the folders, and re-raises the signal with its default action, so the exit status still says
// which signal ended the run. Normal exits remove them in destructors, as before.
#pragma once
#include <sys/types.h>

#include <string>

namespace jointdyn::io {

//! A registration, undone by its destructor (move-only). Registering never fails: when the fixed
//! table (256 entries) is full, that one entry is simply not cleaned on a signal.
class SignalCleanup {
 public:
  SignalCleanup() = default;
  //! Remove `path` on a signal: a file (unlink) or, with `folder`, an empty folder (rmdir, after
  //! every file).
  static SignalCleanup remove_path(const std::string& path, bool folder = false);
  //! Kill process group `pgid` (SIGKILL) on a signal.
  static SignalCleanup kill_group(pid_t pgid);
  ~SignalCleanup() { release(); }
  SignalCleanup(SignalCleanup&& o) noexcept : slot_(o.slot_) { o.slot_ = -1; }
  SignalCleanup& operator=(SignalCleanup&& o) noexcept;
  SignalCleanup(const SignalCleanup&) = delete;
  SignalCleanup& operator=(const SignalCleanup&) = delete;
  //! Forget the registration now (e.g. after the file was renamed into place).
  void release();

 private:
  explicit SignalCleanup(int slot) : slot_(slot) {}
  int slot_ = -1;
};

}  // namespace jointdyn::io
