// tests/cli_arm_workspace_test.cpp: `jointdyn arm --workspace` on 6- and 7-joint arms (issue 24):
// the default search's JSON (method, evaluations, time, confirmation), a grid over the budget
// refused with exit 2 before it starts, --grid and --evaluations exclusive, the PUMA's default
// still its 73-point grid, and a continuous joint at q = 4 rad without a range warning.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

bool arms_present() { return std::ifstream(source_dir() + "/../shared/data/arms/ur5_robot.urdf").good(); }

TEST(CliArmWorkspace, Ur5DefaultSearchReportsMethodEvaluationsTimeAndConfirmation) {
  if (!arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const auto r = run_jointdyn("arm configs/ur5.yaml --workspace --evaluations 40000 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "halton_search");
  EXPECT_TRUE(j["grid"].is_null());
  EXPECT_LE(j["evaluations"].get<long>(), 40000);
  EXPECT_EQ(j["sample_evaluations"].get<long>(), 20000);  // half the budget
  EXPECT_GT(j["time_s"].get<double>(), 0.0);
  EXPECT_EQ(j["grid_joints"].size(), 5u);  // the UR5's base axis is vertical
  EXPECT_EQ(j["confirmation"]["extremes"], 24);
  EXPECT_TRUE(j["confirmation"]["confirmed"].is_boolean());
  ASSERT_EQ(j["joints"].size(), 6u);
  EXPECT_EQ(j["joints"][2]["checks"]["link_inertia_max"]["refinements"], 4);
  // The +-2 pi joints are searched over one period: every pose lies in [lo, lo + 2 pi).
  for (const auto& q : j["joints"][1]["q_at_max"]) EXPECT_LT(q.get<double>(), 3.2) << j["joints"][1]["q_at_max"].dump();
  const auto t = run_jointdyn("arm configs/ur5.yaml --workspace --evaluations 5000");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("Halton sample of 2500 poses"), std::string::npos) << t.out;
}

TEST(CliArmWorkspace, GridOverTheBudgetIsRefusedBeforeItStarts) {
  if (!arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  auto r = run_jointdyn("arm configs/ur5.yaml --workspace --grid 73");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--grid: 2.07e+09 evaluations"), std::string::npos) << r.err;  // 73^5
  EXPECT_NE(r.err.find("--grid 73 over 5 joints is 73^5"), std::string::npos) << r.err;
  r = run_jointdyn("arm configs/ur5.yaml --workspace --grid 5 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["method"], "grid");
  r = run_jointdyn("arm configs/ur5.yaml --workspace --grid 5 --evaluations 5000");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("either --grid"), std::string::npos) << r.err;
  r = run_jointdyn("arm configs/ur5.yaml --workspace --evaluations 100000000 --budget 1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--evaluations"), std::string::npos) << r.err;
}

TEST(CliArmWorkspace, PumaDefaultStaysTheFullGridAndFlagsNeedWorkspace) {
  const auto r = run_jointdyn("arm configs/puma560.yaml --workspace --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "grid");
  EXPECT_EQ(j["grid"], 73);
  EXPECT_GE(j["sample_evaluations"].get<long>(), 73 * 73);
  EXPECT_TRUE(j["confirmation"].is_null());
  for (const char* flag : {"--evaluations 5000", "--budget 3"}) {
    const auto b = run_jointdyn(std::string("arm configs/puma560.yaml --q 0,0,0 ") + flag);
    EXPECT_EQ(b.exit_code, 2) << flag;
    EXPECT_NE(b.err.find("belongs to --workspace"), std::string::npos) << b.err;
  }
}

TEST(CliArmWorkspace, ContinuousJointAtFourRadiansHasNoRangeWarning) {
  auto r = run_jointdyn("arm tests/data/continuous_arm.yaml --q 4,4,0 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["warnings"].empty()) << r.out;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  r = run_jointdyn("arm tests/data/continuous_arm.yaml --q 4,4,3 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["warnings"][0], "q[3] = 3 rad is outside the range [-2.5, 2.5] of joint 'elbow'");
}

}  // namespace
}  // namespace jointdyn::test
