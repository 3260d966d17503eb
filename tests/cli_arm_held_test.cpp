// tests/cli_arm_held_test.cpp: `jointdyn arm` on a 7-joint arm with motors on two joints
// (configs/panda_shoulder_elbow.yaml): every output names the motorised and the held joints (JSON
// motorised_joints / held_joints, a table line), the workspace is searched over the motorised
// joints only, a --q of all seven joints holds the others there, and a task on a held joint is
// refused with exit 2.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

bool arms_present() { return std::ifstream(source_dir() + "/../shared/data/arms/panda.urdf").good(); }

void expect_held(const nlohmann::json& j, double q6) {
  ASSERT_EQ(j["motorised_joints"], nlohmann::json({"panda_joint2", "panda_joint4"})) << j.dump();
  ASSERT_EQ(j["held_joints"].size(), 5u);
  EXPECT_EQ(j["held_joints"][3]["name"], "panda_joint6");
  EXPECT_DOUBLE_EQ(j["held_joints"][3]["q_rad"].get<double>(), q6);
  EXPECT_EQ(j["held_joints"][0]["torque_Nm"].get<double>(), 0.0);  // the base: a vertical axis carries no weight
  EXPECT_GT(std::abs(j["held_joints"][3]["torque_Nm"].get<double>()), 0.1);  // the wrist holds the links after it
}

TEST(CliArmHeld, EveryOutputNamesTheMotorisedAndTheHeldJoints) {
  if (!arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const std::string c = "arm configs/panda_shoulder_elbow.yaml ";
  auto r = run_jointdyn(c + "--workspace --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  expect_held(j, 1.57);
  EXPECT_EQ(j["joints"].size(), 2u);
  EXPECT_EQ(j["grid_joints"].size(), 2u);

  r = run_jointdyn(c + "--q 0,-1.57 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_held(nlohmann::json::parse(r.out), 1.57);
  // Seven values: the held joints are held at theirs.
  r = run_jointdyn(c + "--q 0,0.1,0,-1.2,0,1.2,0 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  expect_held(j, 1.2);
  EXPECT_DOUBLE_EQ(j["q"][1].get<double>(), -1.2);

  r = run_jointdyn(c + "--simulate --step panda_joint4=-0.2 --q 0,-1.57 --duration 0.05 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  expect_held(j, 1.57);
  EXPECT_GT(j["held_joints"][3]["torque_max_abs_Nm"].get<double>(), 0.1);  // the run's, not at rest

  r = run_jointdyn(c + "--gear-range --move panda_joint4=0.3:1 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_held(nlohmann::json::parse(r.out), 1.57);

  r = run_jointdyn(c + "--workspace");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("motorised: panda_joint2, panda_joint4; held (no motor data, locked by the gearbox): "
                       "panda_joint1 at 0 rad"),
            std::string::npos)
      << r.out;
}

TEST(CliArmHeld, ATaskOnAHeldJointIsRefused) {
  if (!arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  for (const std::string task : {"--simulate --move panda_joint6=0.5:1", "--gear-range --move panda_joint6=0.5:1",
                                 "--simulate --step panda_joint1=0.5"}) {
    const auto r = run_jointdyn("arm configs/panda_shoulder_elbow.yaml " + task);
    EXPECT_EQ(r.exit_code, 2) << task << "\n" << r.err;
    EXPECT_NE(r.err.find("has no motor data, so its gearbox holds it at"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace jointdyn::test
