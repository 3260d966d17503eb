// The arm workflow unbroken (issue 23 item 6): `design` on a rigid-body arm config writes --out
// D.yaml as an arm config with the designed values, which `arm --simulate`, `arm --workspace` and
// `design` read back; `--set JOINT.KEY=VALUE` sets one joint of an arm in every command that takes it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_json_util.hpp"

namespace jointdyn::test {
namespace {
using nlohmann::json;

TEST(CliArmWorkflow, DesignOutWritesAnArmConfigThatIsReadBack) {
  const std::string dir = temp_dir();
  const std::string d = dir + "/sub/D.yaml";
  ASSERT_EQ(std::system(("mkdir -p '" + dir + "/sub'").c_str()), 0);
  // B named too: only the named variables are free (B would stay at the config's n Bm + Bl/n), and the
  // read-back design below frees B by default.
  const json des = run_json("design configs/puma560_urdf.yaml --robust workspace --vary B=1e-5:10 --vary n=10:200 --out '" +
                            d + "'");
  ASSERT_EQ(des["joints"].size(), 3u);
  const std::string text = slurp(d);
  EXPECT_NE(text.find("# Designed by `jointdyn design` from configs/puma560_urdf.yaml"), std::string::npos) << text;
  // The URDF path is relative to the new file (two folders down from the source's folder).
  EXPECT_NE(text.find("urdf: "), std::string::npos);
  // Read back: the designed ratios are the arm's, and designing the designed arm with n fixed at its
  // values finds the same ratios.
  const json again = run_json("design '" + d + "' --robust workspace");
  for (size_t j = 0; j < 3; ++j) {
    const double n = des["joints"][j]["design"]["n"].get<double>();
    EXPECT_GE(n, 10.0 - 1e-9);
    EXPECT_LE(n, 200.0 + 1e-9);
    EXPECT_DOUBLE_EQ(again["joints"][j]["design"]["n"].get<double>(), n) << j;
    EXPECT_DOUBLE_EQ(again["joints"][j]["design"]["B"].get<double>(), des["joints"][j]["design"]["B"].get<double>());
  }
  const RunResult sim = run_jointdyn("arm '" + d + "' --simulate --step joint2=0.1 --duration 0.2 --format json");
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
  const RunResult ws = run_jointdyn("arm '" + d + "' --workspace --grid 5 --format json");
  EXPECT_EQ(ws.exit_code, 0) << ws.err;
}

TEST(CliArmWorkflow, SetOneJointOfAnArm) {
  // paper_arm.yaml's joints are identical but for the arm's inertia: Kp = 4 on the shoulder alone
  // lowers its GM by exactly 20 log10 4 dB and leaves the others as they were.
  const json base = run_json("margins configs/paper_arm.yaml");
  const json set = run_json("margins configs/paper_arm.yaml --set shoulder.Kp=4");
  for (size_t j = 0; j < 3; ++j) {
    const double drop = base["joints"][j]["gm_db"].get<double>() - set["joints"][j]["gm_db"].get<double>();
    if (set["joints"][j]["name"] == "shoulder")
      EXPECT_NEAR(drop, 20.0 * std::log10(4.0), 1e-9);
    else
      EXPECT_EQ(drop, 0.0) << set["joints"][j]["name"];
  }
  // On a rigid-body arm config: the one joint's ratio, recorded as from the command line.
  const RunResult pc = run_jointdyn("design configs/puma560.yaml --set joint2.gear_ratio=80 --print-config");
  ASSERT_EQ(pc.exit_code, 0) << pc.err;
  EXPECT_NE(pc.out.find("arm.joints.joint2.gear_ratio = 80"), std::string::npos) << pc.out;
  EXPECT_NE(pc.out.find("arm.joints.joint1.gear_ratio = 62.6111"), std::string::npos) << pc.out;
  // A joint that is not there is named with the ones that are (exit 2).
  const RunResult bad = run_jointdyn("design configs/puma560.yaml --set joint9.n=80");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("no joint named 'joint9' (did you mean 'joint1'?); joints: joint1, joint2, joint3"),
            std::string::npos)
      << bad.err;
}

}  // namespace
}  // namespace jointdyn::test
