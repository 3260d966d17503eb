// tests/cli_yaml_duplicate_test.cpp: a config with a repeated key exits 2 naming both lines
// (issue 10 item 6), instead of running with one of the two values.
#include <gtest/gtest.h>

#include <string>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

TEST(CliYaml, DuplicateKeyExitsTwoNamingBothLines) {
  const std::string p = write_temp("dup.yaml",
                                   "joint:\n"
                                   "  name: dup\n"
                                   "  inertia_kg_m2: 0.001\n"
                                   "  damping_Nms_per_rad: 0.001\n"
                                   "  resistance_ohm: 2.5\n"
                                   "  inductance_H: 0.004\n"
                                   "  torque_constant_Nm_per_A: 0.1\n"
                                   "  back_emf_V_s_per_rad: 0.1\n"
                                   "  resistance_ohm: 3.5\n");
  const auto r = run_jointdyn("margins " + p);
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(p + ":9:3: duplicate key 'resistance_ohm' (first at line 5)"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

}  // namespace
}  // namespace jointdyn::test
