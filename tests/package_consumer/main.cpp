// The paper's joint I through the installed jointdyn libraries: its margins from the model
// built in code (model + analysis) and from the installed config (io), printed one per line.
// Usage: paper_margins [CONFIG.yaml]   (default: the installed configs/paper_joint1.yaml)
#include <cstdio>
#include <exception>
#include <string>

#include "analysis/loop_report.hpp"
#include "core/error.hpp"
#include "io/config/model_config.hpp"
#include "model/joint.hpp"
#include "model/transfer_function.hpp"

using namespace jointdyn;

namespace {
void print(const char* source, const analysis::Margins& m) {
  std::printf("%s gm_dB=%.6f pm_deg=%.6f wg_rad_s=%.6f wp_rad_s=%.6f\n", source, m.gm_dB, m.pm_deg,
              m.wg_rad_s, m.wp_rad_s);
}
}  // namespace

int main(int argc, char** argv) {
  const std::string config = argc > 1 ? argv[1] : std::string(CONSUMER_CONFIGS_DIR) + "/paper_joint1.yaml";
  try {
    const model::JointParams p = model::paper_joint1();  // B = 0.001 N m s/rad, as the config
    print("model", analysis::stability_margins(model::voltage_to_position(model::lump(p))));

    const io::ModelConfig c = io::load_model_config(config);
    const auto r = analysis::analyze(analysis::open_loop({c.joints[0], c.analysis}), c.analysis.margins, c.analysis.peak);
    print("config", r.margins);
    std::printf("config paper_rule=%s\n", analysis::paper_rule(r) ? "true" : "false");
  } catch (const std::exception& e) {  // InputError carries file:line
    std::fprintf(stderr, "paper_margins: %s\n", e.what());
    return 2;
  }
  return 0;
}
