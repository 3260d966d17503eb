// jointdyn/identify/solver_plugin.cpp: finds and loads the Ceres plugin (libjointdyn_ceres.so, see
// identify/least_squares.hpp) on the first fit; the only file that uses dlopen.
// Where it looks, first hit wins:
//   1. $JOINTDYN_CERES_PLUGIN (a file path), when set: there and nowhere else;
//   2. beside the shared object or program holding this code (dladdr: the Python module's own
//      folder first, then the running program's): DIR/, DIR/../lib/jointdyn/,
//      DIR/../<libdir>/jointdyn/, DIR/../../lib/jointdyn/ (bin/jointdyn -> lib/jointdyn/ in an
//      installed tree, also a moved one; build/src/ and build/tests/ -> build/lib/jointdyn/;
//      build/python/jointdyn/ -> build/lib/jointdyn/; an installed Python module carries a copy);
//   3. the install prefix's <libdir>/jointdyn/ as configured (programs outside this project that
//      link the installed libraries). No build-tree path is compiled in: an installed library
//      never loads a plugin from where it was built.
#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "identify/least_squares.hpp"

#ifndef JOINTDYN_PLUGIN_INSTALL_DIR
#define JOINTDYN_PLUGIN_INSTALL_DIR ""
#endif
#ifndef JOINTDYN_PLUGIN_LIBDIR
#define JOINTDYN_PLUGIN_LIBDIR "lib"
#endif

namespace jointdyn::identify::internal {
namespace {

constexpr const char* kPluginFile = "libjointdyn_ceres.so";

std::string dir_of(const std::string& path) {
  const size_t s = path.rfind('/');
  return s == std::string::npos ? std::string(".") : path.substr(0, s);
}

std::vector<std::string> candidates() {
  std::vector<std::string> dirs;
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&candidates), &info) != 0 && info.dli_fname && info.dli_fname[0] == '/')
    dirs.push_back(dir_of(info.dli_fname));
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    const std::string d = dir_of(std::string(exe, static_cast<size_t>(n)));
    if (dirs.empty() || dirs.front() != d) dirs.push_back(d);
  }
  std::vector<std::string> out;
  for (const auto& d : dirs)
    for (const std::string& rel : {std::string(), std::string("/../lib/jointdyn"),
                                   std::string("/../") + JOINTDYN_PLUGIN_LIBDIR + "/jointdyn",
                                   std::string("/../../lib/jointdyn")})
      out.push_back(d + rel + "/" + kPluginFile);
  if (*JOINTDYN_PLUGIN_INSTALL_DIR) out.push_back(std::string(JOINTDYN_PLUGIN_INSTALL_DIR) + "/" + kPluginFile);
  return out;
}

LeastSquaresFactory load_factory() {
  std::vector<std::string> tried;
  if (const char* env = std::getenv("JOINTDYN_CERES_PLUGIN"); env && *env) tried.push_back(env);
  else tried = candidates();
  std::string why;
  for (const auto& path : tried) {
    if (access(path.c_str(), R_OK) != 0) continue;
    // Never unloaded: the factory's code stays mapped for the life of the process.
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      why += std::string("\n  ") + dlerror();
      continue;
    }
    if (auto* f = reinterpret_cast<LeastSquaresFactory>(dlsym(h, kLeastSquaresFactorySymbol))) return f;
    why += "\n  " + path + ": no symbol " + kLeastSquaresFactorySymbol;
  }
  std::string msg = "cannot load the Ceres solver plugin " + std::string(kPluginFile) +
                    " (fits need it; it is built beside jointdyn and installed in lib/jointdyn/). Looked in:";
  for (const auto& p : tried) msg += "\n  " + p;
  msg += why + "\nSet JOINTDYN_CERES_PLUGIN=/path/to/" + kPluginFile + " if it lives elsewhere.";
  throw std::runtime_error(msg);
}

}  // namespace

std::unique_ptr<LeastSquares> make_least_squares() {
  static std::once_flag once;
  static LeastSquaresFactory factory = nullptr;
  static std::string error;
  std::call_once(once, [] {
    try {
      factory = load_factory();
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  if (!factory) throw std::runtime_error(error);
  LeastSquares* p = factory(kLeastSquaresInterfaceVersion, sizeof(SolverSettings), sizeof(SolverReport));
  if (!p) throw std::runtime_error(std::string(kPluginFile) + " was built for another version of jointdyn");
  return std::unique_ptr<LeastSquares>(p);
}

}  // namespace jointdyn::identify::internal
