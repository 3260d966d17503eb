// fuzz/fuzz_yaml_config.cpp: libFuzzer target for the YAML config loader (io::load_model_config).
// It takes a path, so each input is written to one temp file per process (under /tmp).
// InputError is the expected outcome for bad input; anything else escaping is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "io/model_config.hpp"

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
  try {
    const auto cfg = jointdyn::io::load_model_config(path);
    if (cfg.joints.empty()) std::abort();  // an accepted config has at least one joint
    (void)cfg.sources.to_text();
  } catch (const jointdyn::InputError& e) {
    if (std::string(e.what()).rfind(path, 0) != 0) std::abort();  // every message names the file
  }
  return 0;
}
