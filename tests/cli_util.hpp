// tests/cli_util.hpp: run the jointdyn binary (or any command) and capture what it did.
#pragma once
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace jointdyn::test {

struct RunResult {
  int exit_code = -1;
  std::string out;  //!< stdout
  std::string err;  //!< stderr
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string source_dir() { return JOINTDYN_SOURCE_DIR; }
inline std::string real_data_dir() { return JOINTDYN_REAL_DATA_DIR; }

//! A fresh temporary folder (under /tmp), unique per call.
inline std::string temp_dir() {
  char tmpl[] = "/tmp/jointdyn_test_XXXXXX";
  const char* d = mkdtemp(tmpl);
  return d ? std::string(d) : std::string("/tmp");
}

//! Run `jointdyn <args>` from the source folder (so configs/... paths work).
inline RunResult run_jointdyn(const std::string& args) {
  static int counter = 0;
  const std::string base = temp_dir() + "/run" + std::to_string(++counter);
  const std::string cmd = "cd '" + source_dir() + "' && '" + std::string(JOINTDYN_BIN) + "' " + args + " >'" + base +
                          ".out' 2>'" + base + ".err' </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

//! Write text to a file in a temp folder; returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::string p = temp_dir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

}  // namespace jointdyn::test
