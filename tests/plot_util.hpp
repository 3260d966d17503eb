// tests/plot_util.hpp: a fake gnuplot (for JOINTDYN_GNUPLOT) that records where and how it ran,
// and a scoped environment variable, for the plotting tests (io_plot_test, cli_plot_test).
#pragma once
#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include "cli_util.hpp"

namespace jointdyn::test {

//! Sets an environment variable for the scope, then restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = std::string(old);
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

//! A shell script standing in for gnuplot: it writes into `record_dir` the folder it ran in
//! (cwd), that folder's mode (mode), its files (files) and the script (script), then writes a
//! tiny SVG to the file named by the script's `set output '...'`.
struct FakeGnuplot {
  std::string program;     //!< the script, for JOINTDYN_GNUPLOT
  std::string record_dir;  //!< what it recorded
  std::string recorded(const std::string& what) const {
    std::string s = slurp(record_dir + "/" + what);
    while (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
  }
};

inline FakeGnuplot make_fake_gnuplot() {
  FakeGnuplot f;
  f.record_dir = temp_dir();
  f.program = temp_dir() + "/fake-gnuplot";
  std::ofstream(f.program) << "#!/bin/sh\n"
                              "pwd > '" << f.record_dir << "/cwd'\n"
                              "stat -c %a . > '" << f.record_dir << "/mode'\n"
                              "ls > '" << f.record_dir << "/files'\n"
                              "cp \"$1\" '" << f.record_dir << "/script'\n"
                              "out=$(sed -n \"s/^set output '\\(.*\\)'\\$/\\1/p\" \"$1\" | head -n 1)\n"
                              "printf '<svg xmlns=\"http://www.w3.org/2000/svg\">fake</svg>\\n' > \"$out\"\n";
  ::chmod(f.program.c_str(), 0755);
  return f;
}

inline bool gnuplot_installed() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

}  // namespace jointdyn::test
