// fuzz/fuzz_fit_result.cpp: libFuzzer target for the FIT.yaml reader used by design and margins
// on a fit result (io::load_fit_result_info) and the joint config reader under it
// (io::load_model_config reads FIT.yaml's joint: section). Invariants of an accepted file: every
// parameter named, no negative standard deviation.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_files.hpp"
#include "io/config/fit_result_info.hpp"
#include "io/config/model_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 64 * 1024) return 0;
  static std::vector<std::string> written;
  const std::string path = jointdyn::fuzz::write_input(data, size, "FIT.yaml", &written);
  try {
    const auto info = jointdyn::io::load_fit_result_info(path);
    if (info)
      for (const auto& p : info->parameters)
        if (p.stddev < 0) std::abort();
  } catch (const jointdyn::InputError& e) {
    jointdyn::fuzz::expect_named(e);
  }
  try {
    const auto cfg = jointdyn::io::load_model_config(path);
    if (cfg.joints.empty()) std::abort();
  } catch (const jointdyn::InputError& e) {
    jointdyn::fuzz::expect_named(e);
  }
  return 0;
}
