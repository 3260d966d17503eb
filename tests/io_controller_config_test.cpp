// tests/io_controller_config_test.cpp: the `controller:` key per joint and for the arm. An arm's
// controller is every joint's default and a joint's own key overrides it, in the rod arm
// (configs/paper_arm.yaml) and in the rigid-body arm (configs/puma560.yaml); the gains are read
// with it, and an unknown controller word is refused at its line with the words it takes.
#include <gtest/gtest.h>

#include <string>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/model_config.hpp"

namespace jointdyn::test {
namespace {

std::string with(std::string text, const std::string& after, const std::string& insert) {
  const size_t at = text.find(after);
  EXPECT_NE(at, std::string::npos) << after;
  return text.insert(at + after.size(), insert);
}

TEST(ConfigController, ARodArmsControllerIsEveryJointsDefault) {
  std::string y = slurp(source_dir() + "/configs/paper_arm.yaml");
  y = with(y, "  payload_kg: 0.0\n", "  controller: pid\n");
  y = with(y, "    shoulder:               # the paper's joint I\n", "      integral_gain_V_per_rad_s: 2.5\n");
  y = with(y, "    elbow:                  # the paper's joint II\n", "      controller: p\n");
  const io::ModelConfig c = io::load_model_config(write_temp("arm.yaml", y));
  ASSERT_EQ(c.joints.size(), 3u);
  EXPECT_EQ(c.joints[0].controller, model::ControllerKind::PID);
  EXPECT_EQ(c.joints[1].controller, model::ControllerKind::PID);
  EXPECT_EQ(c.joints[1].integral_gain_V_per_rad_s, 2.5);
  EXPECT_EQ(c.joints[2].controller, model::ControllerKind::P);
}

TEST(ConfigController, ARigidArmsControllerReachesItsMotors) {
  std::string y = slurp(source_dir() + "/configs/puma560.yaml");
  y = with(y, "  name: puma560\n", "  controller: pd\n");
  y = with(y, "    joint2: {", "derivative_gain_V_s_per_rad: 3, derivative_filter_s: 0.001, ");
  const io::ArmConfig c = io::load_arm_config(write_temp("puma.yaml", y));
  ASSERT_EQ(c.arm.motors.size(), 3u);
  for (const auto& m : c.arm.motors) EXPECT_EQ(m.controller, model::ControllerKind::PD) << m.name;
  EXPECT_EQ(c.arm.motors[1].derivative_gain_V_s_per_rad, 3.0);
  EXPECT_EQ(c.arm.motors[1].derivative_filter_s, 0.001);
}

TEST(ConfigController, AnUnknownControllerIsRefusedAtItsLine) {
  std::string y = slurp(source_dir() + "/configs/paper_joint1.yaml");
  y = with(y, "joint:\n", "  controller: pi\n");
  try {
    io::load_model_config(write_temp("joint.yaml", y));
    FAIL() << "controller: pi was accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("joint.yaml:"), std::string::npos) << m;
    EXPECT_NE(m.find("pid"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace jointdyn::test
