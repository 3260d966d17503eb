// tests/cli_controller_drive_test.cpp: the controllers with the drives and motion tasks on the trial
// config (PUMA 560 + RE 40, 48 V / 10 A): --feedforward gravity+task takes the reference's q' and
// q'' of a --move, and cuts the P loop's lag of the quintic from 14 % of the move to 0.02 %, inside
// the amplifier; --controller and --set of a gain are checked on a rigid-body arm (exit 2).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

const std::string kMove = "arm configs/puma560_re40.yaml --simulate --move joint2=1:1 --duration 1.5 --sample-rate 1000 "
                          "--loop-gain 250 --format json --feedforward ";

TEST(CliControllerDrive, TaskFeedForwardTracksTheMove) {
  double max_pct[3];
  int k = 0;
  for (const char* ff : {"none", "gravity", "gravity+task"}) {
    const RunResult r = run_jointdyn(kMove + ff);
    ASSERT_EQ(r.exit_code, 0) << ff << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& joint2 = j["joints"][1];
    ASSERT_EQ(joint2["name"], "joint2");
    max_pct[k++] = joint2["tracking"]["max_error_pct"].get<double>();
    EXPECT_LE(joint2["drive"]["peak_voltage_V"].get<double>(), 48.0 + 1e-9) << ff;
    EXPECT_EQ(joint2["drive"]["saturated_fraction"].get<double>(), 0.0) << ff;  // the loop stays linear
  }
  EXPECT_NEAR(max_pct[0], 13.95, 0.05);  // README: the P loop lags the quintic by up to 14 %
  EXPECT_NEAR(max_pct[1], 13.28, 0.05);  // gravity alone removes the sag, not the lag
  EXPECT_LT(max_pct[2], 0.05);           // 0.022 %: what is left is the inductance's L i'
}

TEST(CliControllerDrive, ControllerAndGainsOnARigidBodyArm) {
  const RunResult c = run_jointdyn("design configs/puma560_re40.yaml --controller pid");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("give its arm.controller key instead"), std::string::npos) << c.err;
  const RunResult s = run_jointdyn("design configs/puma560_re40.yaml --set joint2.Kd=0.1");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("'Kd' is a gain of a PD or PID controller and joint joint2's controller is p"), std::string::npos)
      << s.err;
  EXPECT_EQ(run_jointdyn("arm configs/puma560_re40.yaml --gear-range --move joint2=1:1 --feedforward gravity").exit_code, 2);
}

}  // namespace
}  // namespace jointdyn::test
