// fuzz/fuzz_arm_config.cpp: libFuzzer target for the rigid-body arm readers: io::load_arm_config
// (arm.dh or arm.urdf) and the URDF chain reader under it (io/config/urdf_reader.hpp, urdfdom). The input
// is the YAML config, optionally followed by "--- arm.urdf" and the URDF it names (fuzz_files.hpp).
// Invariants of an accepted config: one motor per moving joint, finite masses.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "fuzz_files.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/urdf_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 64 * 1024) return 0;
  static std::vector<std::string> written;
  const std::string path = jointdyn::fuzz::write_input(data, size, "arm.yaml", &written);
  try {
    const auto cfg = jointdyn::io::load_arm_config(path);
    if (static_cast<int>(cfg.arm.motors.size()) != cfg.arm.dof()) std::abort();
    for (const auto& s : cfg.arm.segments)
      if (!std::isfinite(s.mass_kg)) std::abort();
  } catch (const jointdyn::InputError& e) {
    // A URDF message names the URDF (in the folder) or the config; both start with the folder.
    jointdyn::fuzz::expect_named(e);
  }
  // The URDF alone, between its first and last link names if it has any (urdfdom straight on).
  try {
    (void)jointdyn::io::read_urdf_chain(jointdyn::fuzz::work_dir() + "/arm.urdf", "base_link", "tip");
  } catch (const jointdyn::InputError& e) {
    jointdyn::fuzz::expect_named(e);
  }
  return 0;
}
