// jointdyn/io/writers/signal_cleanup.cpp: a fixed table read by the signal handler with only
// async-signal-safe calls (kill, unlink, rmdir, sigaction, raise) and lock-free atomics.
#include "io/writers/signal_cleanup.hpp"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

namespace jointdyn::io {
namespace {

enum Kind : int { kFree = 0, kWriting, kFile, kFolder, kGroup };

struct Slot {
  std::atomic<int> kind{kFree};
  pid_t pgid = 0;
  char path[PATH_MAX] = {};
};

constexpr int kSlots = 256;
Slot g_slots[kSlots];
std::mutex g_install;
bool g_installed = false;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

void on_signal(int sig) {
  for (auto& s : g_slots)
    if (s.kind.load() == kGroup) ::kill(-s.pgid, SIGKILL);
  for (auto& s : g_slots)
    if (s.kind.load() == kFile) ::unlink(s.path);
  for (auto& s : g_slots)
    if (s.kind.load() == kFolder) ::rmdir(s.path);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  ::sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

void install_once() {
  std::lock_guard<std::mutex> lock(g_install);
  if (g_installed) return;
  g_installed = true;
  for (int sig : kSignals) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;  // nohup: keep ignoring
    if (old.sa_handler != SIG_DFL) continue;  // someone else's handler (an embedding program): leave it
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    ::sigemptyset(&sa.sa_mask);
    ::sigaction(sig, &sa, nullptr);
  }
}

int take(int kind, const std::string& path, pid_t pgid) {
  if (path.size() >= PATH_MAX) return -1;
  install_once();
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!g_slots[i].kind.compare_exchange_strong(expected, kWriting)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].pgid = pgid;
    g_slots[i].kind.store(kind);  // visible to the handler only once complete
    return i;
  }
  return -1;
}

}  // namespace

SignalCleanup SignalCleanup::remove_path(const std::string& path, bool folder) {
  return SignalCleanup(take(folder ? kFolder : kFile, path, 0));
}

SignalCleanup SignalCleanup::kill_group(pid_t pgid) { return SignalCleanup(take(kGroup, "", pgid)); }

SignalCleanup& SignalCleanup::operator=(SignalCleanup&& o) noexcept {
  if (this != &o) {
    release();
    slot_ = o.slot_;
    o.slot_ = -1;
  }
  return *this;
}

void SignalCleanup::release() {
  if (slot_ >= 0) g_slots[slot_].kind.store(kFree);
  slot_ = -1;
}

}  // namespace jointdyn::io
