// fuzz/fuzz_yaml_config.cpp: libFuzzer target for the YAML config loaders: io::load_model_config,
// the experiment/mechanical-fit reader (io/config/experiment_config.hpp) and, when present, the
// voltage-driven fit config (io/config/fit_config.hpp). They take a path, so each input is written to
// one temp file per process (under /tmp).
// InputError is the expected outcome for bad input; anything else escaping is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "io/config/experiment_config.hpp"
#include "io/config/model_config.hpp"
#if __has_include("io/config/fit_config.hpp")
#include "io/config/fit_config.hpp"
#define JOINTDYN_FUZZ_FIT_CONFIG 1
#endif

namespace {
const std::string& temp_path() {
  static const std::string p = "/tmp/jointdyn_fuzz_yaml_" + std::to_string(getpid()) + ".yaml";
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 64 * 1024) return 0;  // configs are small; deep YAML is yaml-cpp's own business
  const std::string& path = temp_path();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  // Every message names the file (InputError is the expected outcome for bad input).
  auto named = [&](const jointdyn::InputError& e) {
    if (std::string(e.what()).rfind(path, 0) != 0) std::abort();
  };
  try {
    const auto cfg = jointdyn::io::load_model_config(path);
    if (cfg.joints.empty()) std::abort();  // an accepted config has at least one joint
    (void)cfg.sources.to_text();
  } catch (const jointdyn::InputError& e) {
    named(e);
  }
  try {
    const auto exp = jointdyn::io::load_experiment_config(path);
    if (exp) {
      std::string err;
      if (!exp->idim.IsValid(&err)) std::abort();  // the reader must reject what IDIM-LS cannot run
    }
  } catch (const jointdyn::InputError& e) {
    named(e);
  }
  try {
    const auto fit = jointdyn::io::load_mechanical_fit(path);
    if (fit && fit->values.size() != fit->names.size()) std::abort();
    if (fit) (void)jointdyn::io::mechanical_fit_yaml(*fit, "fuzz", 1.0, 1.0);
  } catch (const jointdyn::InputError& e) {
    named(e);
  }
#ifdef JOINTDYN_FUZZ_FIT_CONFIG
  try {
    (void)jointdyn::io::load_fit_config(path);
  } catch (const jointdyn::InputError& e) {
    named(e);
  }
#endif
  return 0;
}
