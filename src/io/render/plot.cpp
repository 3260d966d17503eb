// jointdyn/io/render/plot.cpp: gnuplot in a private temporary folder (fork + exec, no shell), in its
// own process group, under a time limit (JOINTDYN_GNUPLOT_TIMEOUT seconds, default 30).
#include "io/render/plot.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cassert>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <thread>
#include <cstdlib>
#include <cstring>
#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "io/writers/signal_cleanup.hpp"
#include "io/text/text.hpp"

namespace jointdyn::io {

TempDir::TempDir(const std::string& prefix) {
  const char* env = std::getenv("TMPDIR");
  const std::string base = env && *env ? env : "/tmp";
  std::string tmpl = base + "/" + prefix + "-XXXXXX";
  if (!::mkdtemp(tmpl.data()))  // mode 0700: only this user can read, list or plant files
    throw InputError(base, std::string("cannot create a private temporary folder: ") + std::strerror(errno) +
                               " (set TMPDIR to a writable folder)");
  path_ = tmpl;
  cleanup_.push_back(SignalCleanup::remove_path(path_, true));
}

std::string TempDir::track(const std::string& name) {
  const std::string p = file(name);
  cleanup_.push_back(SignalCleanup::remove_path(p));
  return p;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);  // does not follow symbolic links
}

double gnuplot_timeout_s() {
  const char* env = std::getenv("JOINTDYN_GNUPLOT_TIMEOUT");
  double v = 0.0;
  if (env && *env && parse_double(env, &v) && v > 0 && std::isfinite(v)) return v;
  return 30.0;
}

std::string gnuplot_program() {
  const char* env = std::getenv("JOINTDYN_GNUPLOT");
  return env && *env ? std::string(env) : std::string("gnuplot");
}

namespace {

void write_text(const std::string& path, const std::string& content) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << content;
  f.flush();
  if (!f) throw InputError(path, "cannot write a temporary plot file");
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  if (in.is_open() && in.peek() != std::ifstream::traits_type::eof()) ss << in.rdbuf();
  return ss.str();
}

//! ":\n" and the last lines of gnuplot's messages, indented, at most ~1500 characters ("" if none).
std::string message_tail(const std::string& log) {
  std::string t = log;
  while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
  if (t.size() > 1500) t = "..." + t.substr(t.size() - 1500);
  std::string out;
  for (char c : t) out += c == '\n' ? std::string("\n    ") : std::string(1, c);
  return out.empty() ? std::string() : ":\n    " + out;
}

struct RunOutcome {
  int exec_errno = 0;   //!< errno of a failed exec (0: the program ran)
  int exit_status = -1; //!< exit code, or -1 when killed by a signal
  int signal = 0;
  bool timed_out = false;  //!< killed (with its process group) at the time limit
};

//! Wait for pid; past timeout_s, kill its process group (gnuplot's helpers too) and reap it.
int wait_bounded(pid_t pid, double timeout_s, bool* timed_out) {
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::duration<double>(timeout_s);
  auto pause = std::chrono::milliseconds(1);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r < 0 && errno != EINTR) return status;
    if (clock::now() >= deadline) break;
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::milliseconds(50));
  }
  *timed_out = true;
  ::kill(-pid, SIGKILL);
  ::kill(pid, SIGKILL);
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

//! Run `program script` with cwd = dir, stdin /dev/null, stdout and stderr to dir/log.
RunOutcome run_in(const std::string& program, const std::string& dir, const std::string& script,
                  const std::string& log) {
  RunOutcome r;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    r.exec_errno = errno;
    return r;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    r.exec_errno = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    return r;
  }
  if (pid == 0) {  // child: only async-signal-safe calls until exec
    ::setpgid(0, 0);  // its own group, so a kill reaches whatever it starts
    int err = 0;
    if (::chdir(dir.c_str()) != 0) err = errno;
    const int in = err ? -1 : ::open("/dev/null", O_RDONLY);
    const int out = err ? -1 : ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW, 0600);
    if (!err && (in < 0 || out < 0)) err = errno;
    if (!err && (::dup2(in, 0) < 0 || ::dup2(out, 1) < 0 || ::dup2(out, 2) < 0)) err = errno;
    if (!err) {
      char* const argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(script.c_str()), nullptr};
      ::execvp(program.c_str(), argv);
      err = errno;
    }
    ssize_t ignored = ::write(fds[1], &err, sizeof err);
    (void)ignored;
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here: whichever runs first, the group exists before a kill
  SignalCleanup group = SignalCleanup::kill_group(pid);
  ::close(fds[1]);
  int err = 0;
  ssize_t n;
  do n = ::read(fds[0], &err, sizeof err);
  while (n < 0 && errno == EINTR);
  ::close(fds[0]);
  const int status = wait_bounded(pid, gnuplot_timeout_s(), &r.timed_out);
  if (n == static_cast<ssize_t>(sizeof err)) r.exec_errno = err;
  if (WIFEXITED(status)) r.exit_status = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

std::string picture_extension(const std::string& dest) {
  const auto dot = dest.find_last_of('.');
  const auto slash = dest.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return ".svg";
  const std::string ext = dest.substr(dot);
  return ext.size() <= 8 && ext.find_first_of("'\"\\ ") == std::string::npos ? ext : ".svg";
}

}  // namespace

//! A text plot's script: the key below the panel (over the lines it hides the curves on a character
//! grid) and each y-axis label as a label over the panel's top left corner (the dumb terminal draws
//! no y label).
std::string text_plot_script(const std::string& script) {
  std::string out;
  size_t pos = 0;
  while (pos < script.size()) {
    size_t e = script.find('\n', pos);
    if (e == std::string::npos) e = script.size();
    std::string line = script.substr(pos, e - pos);
    if (line == "set key top left") line = "set key below";
    else if (line.rfind("set ylabel ", 0) == 0) line = "set label 9 " + line.substr(11) + " at graph 0, graph 1.13 left";
    out += line + "\n";
    pos = e + 1;
  }
  return out;
}

std::string terminal_for(const PlotJob& job, const std::string& dest) {
  if (picture_extension(dest) != ".txt") return job.terminal;
  return "dumb size 100," + std::to_string(26 * std::max(1, job.panels)) + " noenhanced";
}

bool draw_plot(const PlotJob& job, const std::string& dest, OutputSet* outputs, std::string* error) {
  assert(outputs && error);
  const std::string program = gnuplot_program();
  const std::string picture = "picture" + picture_extension(dest);
  {
    std::unique_ptr<TempDir> dir;
    try {
      dir = std::make_unique<TempDir>("jointdyn-plot");
      for (const auto& [name, content] : job.data) {
        assert(!name.empty() && name.find('/') == std::string::npos && name != "plot.gp" && name != picture);
        write_text(dir->track(name), content);
      }
      dir->track("gnuplot.log");
      dir->track(picture);
      const bool text = picture_extension(dest) == ".txt";
      write_text(dir->track("plot.gp"), "set terminal " + terminal_for(job, dest) + "\nset output '" + picture + "'\n" +
                                           (text ? text_plot_script(job.script) : job.script) + "\nunset output\n");
    } catch (const InputError& e) {
      *error = std::string("cannot prepare the drawing of ") + dest + ": " + e.what();
      return false;
    }
    const RunOutcome r = run_in(program, dir->path(), "plot.gp", dir->file("gnuplot.log"));
    if (r.exec_errno == ENOENT) {
      *error = (program == "gnuplot" ? std::string("gnuplot is not installed")
                                     : "JOINTDYN_GNUPLOT=" + program + " is not a program") +
               ", so " + dest + " was not drawn. Install it with `apt-get install gnuplot-nox` (scripts/setup does "
               "this), or name a gnuplot in JOINTDYN_GNUPLOT";
      return false;
    }
    if (r.exec_errno != 0) {
      *error = "cannot run " + program + " to draw " + dest + ": " + std::strerror(r.exec_errno);
      return false;
    }
    const std::string log = read_text(dir->file("gnuplot.log"));
    if (r.timed_out) {
      *error = program + " did not finish drawing " + dest + " within " + format_double(gnuplot_timeout_s()) +
               " s, so it was stopped (JOINTDYN_GNUPLOT_TIMEOUT=SECONDS sets the limit)" + message_tail(log);
      return false;
    }
    if (r.exit_status != 0) {
      *error = program + " failed drawing " + dest +
               (r.signal ? " (killed by signal " + std::to_string(r.signal) + ")"
                         : " (exit " + std::to_string(r.exit_status) + ")") +
               message_tail(log);
      return false;
    }
    std::error_code ec;
    const auto size = std::filesystem::file_size(dir->file(picture), ec);
    if (ec || size == 0) {
      *error = program + " drew nothing for " + dest + message_tail(log);
      return false;
    }
    outputs->stage_file(dest, dir->file(picture));
  }  // the private folder is removed here
  return true;
}

}  // namespace jointdyn::io
