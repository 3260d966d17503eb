// `--set KEY=VALUE` takes every field of the joint table by short name and by YAML key, records it
// under the YAML key for --print-config, and refuses a component its config's total overrides;
// simulate's truth file keeps the back-EMF convention (it used to drop it).
#include <gtest/gtest.h>

#include <cmath>

#include "cli_util.hpp"
#include "io/config/model_config.hpp"
#include "io/text/text.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::test {
namespace {

const char* kComponents =
    "joint:\n"
    "  name: geared\n"
    "  motor_inertia_kg_m2: 2.5e-5\n"
    "  link_inertia_kg_m2: 0.01\n"
    "  motor_damping_Nms_per_rad: 1e-5\n"
    "  link_damping_Nms_per_rad: 0.003\n"
    "  resistance_ohm: 1.1\n"
    "  inductance_H: 7e-4\n"
    "  torque_constant_Nm_per_A: 0.043\n"
    "  back_emf_V_s_per_rad: 0.043\n"
    "  gear_ratio: 50\n"
    "  back_emf_convention: paper_eq21\n";

TEST(ConfigSetFields, EveryTableFieldIsAcceptedByNameAndKey) {
  const std::string components = write_temp("components.yaml", kComponents);
  for (const auto& f : model::joint_fields()) {
    const bool component = !f.total && std::string(f.key).find("inertia") != std::string::npos;
    const bool damping_component = !f.total && std::string(f.key).find("damping") != std::string::npos;
    const std::string cfg = (component || damping_component) ? components : "configs/paper_joint1.yaml";
    // The controller's gains (Kd, Ki, Tf) are set on a PID joint; a P joint refuses them.
    const std::string pid = model::field_applies(model::JointParams{}, f) ? "" : " --controller pid";
    for (const std::string name : {std::string(f.name), std::string(f.key)}) {
      const RunResult r = run_jointdyn("margins " + cfg + pid + " --set " + name + "=0.625 --print-config");
      ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
      EXPECT_NE(r.out.find("joint." + std::string(f.key) + " = 0.625"), std::string::npos) << name << "\n" << r.out;
    }
  }
}

TEST(ConfigSetFields, UnknownOrIneffectiveKeysAreRefused) {
  const RunResult typo = run_jointdyn("margins configs/paper_joint1.yaml --set resistanse_ohm=2");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_NE(typo.err.find("did you mean 'resistance_ohm'"), std::string::npos) << typo.err;
  // paper_joint1.yaml gives the total J: a motor inertia would change nothing.
  const RunResult jm = run_jointdyn("margins configs/paper_joint1.yaml --set Jm=1e-4");
  EXPECT_EQ(jm.exit_code, 2);
  EXPECT_NE(jm.err.find("--set Jm=1e-4"), std::string::npos) << jm.err;
  EXPECT_NE(jm.err.find("'inertia_kg_m2' (J)"), std::string::npos) << jm.err;
}

TEST(ConfigSetFields, SimulateTruthKeepsTheBackEmfConvention) {
  const std::string dir = temp_dir();
  const std::string cfg = write_temp("components.yaml", kComponents);
  const RunResult r = run_jointdyn("simulate " + cfg + " --input step --duration 0.01 --dt 1e-3 --out " + dir +
                                   "/s.csv --truth " + dir + "/s.truth.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string truth = slurp(dir + "/s.truth.yaml");
  EXPECT_NE(truth.find("back_emf_convention: paper_eq21"), std::string::npos) << truth;
  const auto a = model::lump(io::load_model_config(cfg).joints[0]);
  const auto b = model::lump(io::load_model_config(dir + "/s.truth.yaml").joints[0]);
  EXPECT_DOUBLE_EQ(a.J, b.J);
  EXPECT_DOUBLE_EQ(a.B, b.B);
  EXPECT_EQ(a.Kb, b.Kb);  // Ke, not n Ke: the convention survived
}

}  // namespace
}  // namespace jointdyn::test
