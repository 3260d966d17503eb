// `jointdyn margins ARM_CONFIG` and `jointdyn arm --set` (issue 23 item 6): the PUMA's margins JSON
// (per joint the worst GM and PM with their poses, the nominal pose's) and table; --set
// joint2.gear_ratio=80 gives what the same value written in the file gives, in margins and in
// every arm mode (state, workspace, simulate), and differs from the file's own value; the report
// on the arm config carries the same worst margins; a bad key is refused with exit 2 naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli_json_util.hpp"

namespace jointdyn::test {
namespace {

using nlohmann::json;

// The PUMA with joint 2's gear ratio 80 written in the file (beside the original, so its includes resolve).
std::string puma_geared_file() {
  std::string text = slurp(source_dir() + "/configs/puma560.yaml");
  const std::string from = "gear_ratio: 107.815";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, from.size(), "gear_ratio: 80");
  return write_temp("puma560_n80.yaml", text);
}

TEST(CliArmMargins, PumaWorstMarginsWithPoses) {
  const json j = run_json("margins configs/puma560.yaml --set Kp=250");
  EXPECT_EQ(j["kind"], "arm_workspace_margins");
  EXPECT_EQ(j["pose_joints"], json({"joint1", "joint2", "joint3"}));
  ASSERT_EQ(j["joints"].size(), 3u);
  for (const auto& m : j["joints"]) {
    SCOPED_TRACE(m["name"].get<std::string>());
    ASSERT_EQ(m["gain_margin_pose_rad"].size(), 3u);
    ASSERT_EQ(m["phase_margin_pose_rad"].size(), 3u);
    EXPECT_EQ(m["gain_margin_dB"], m["worst_gain_margin"]["loop"]["gm_db"]);
    EXPECT_EQ(m["phase_margin_deg"], m["worst_phase_margin"]["loop"]["pm_deg"]);
    EXPECT_LE(m["phase_margin_deg"].get<double>(), m["nominal"]["loop"]["pm_deg"].get<double>());
    EXPECT_LE(m["gain_margin_dB"].get<double>(), m["nominal"]["loop"]["gm_db"].get<double>());
    EXPECT_TRUE(m["worst_phase_margin"]["loop"].contains("Kv_per_s"));
  }
  // Joint 1's worst PM: the heaviest base inertia, 3.259 kg m^2 with the arm stretched (q3 ~ -pi/2).
  const auto& b = j["joints"][0];
  EXPECT_NEAR(b["phase_margin_link_inertia_kg_m2"].get<double>(), 3.259, 1e-3);
  EXPECT_NEAR(b["phase_margin_pose_rad"][2].get<double>(), -1.566, 0.01);
  EXPECT_NEAR(b["phase_margin_deg"].get<double>(), 60.175, 0.01);
  const auto t = run_jointdyn("margins configs/puma560.yaml --set Kp=250");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("worst PM"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("[0, -0.004689, -1.566]"), std::string::npos) << t.out;
  const auto one = run_json("margins configs/puma560.yaml --joint joint3 --rate 1000 --computation-delay");
  ASSERT_EQ(one["joints"].size(), 1u);
  EXPECT_GT(one["joints"][0]["worst_gain_margin"]["loop"]["transfer_function"]["dt_s"].get<double>(), 0.0);
}

TEST(CliArmMargins, SetEqualsTheValueWrittenInTheFile) {
  const std::string file = puma_geared_file();
  const json set = run_json("margins configs/puma560.yaml --set Kp=250 --set joint2.gear_ratio=80");
  const json written = run_json("margins '" + file + "' --set Kp=250");
  const json plain = run_json("margins configs/puma560.yaml --set Kp=250");
  EXPECT_EQ(set["joints"], written["joints"]);
  EXPECT_NE(set["joints"][1], plain["joints"][1]);
  EXPECT_EQ(set["joints"][0], plain["joints"][0]);
  const auto pc = run_jointdyn("margins configs/puma560.yaml --set joint2.gear_ratio=80 --print-config");
  EXPECT_NE(pc.out.find("arm.joints.joint2.gear_ratio"), std::string::npos) << pc.out;
  EXPECT_NE(pc.out.find("cli (--set)"), std::string::npos) << pc.out;
}

TEST(CliArmMargins, ArmSetEqualsTheFileInEveryMode) {
  const std::string file = puma_geared_file();
  for (const std::string mode : {"--q 0,0.5,-1 --qd 1,0,0", "--workspace --grid 25",
                                 "--simulate --step joint2=0.5 --duration 0.05 --loop-gain 250"}) {
    SCOPED_TRACE(mode);
    const json set = run_json("arm configs/puma560.yaml " + mode + " --set joint2.gear_ratio=80");
    const json written = run_json("arm '" + file + "' " + mode);
    const json plain = run_json("arm configs/puma560.yaml " + mode);
    const std::string key = mode.rfind("--q", 0) == 0 ? "M" : "joints";
    EXPECT_EQ(set[key], written[key]);
    EXPECT_NE(set[key], plain[key]);
  }
  const auto bad = run_jointdyn("arm configs/puma560.yaml --workspace --set joint2.gear_ration=80");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown joint parameter 'gear_ration' (did you mean 'gear_ratio'?)"), std::string::npos) << bad.err;
}

TEST(CliArmMargins, ReportOnTheArmCarriesTheSameWorstMargins) {
  const json m = run_json("margins configs/puma560.yaml");
  const std::string out = temp_dir() + "/r.html";
  const json r = run_json("report configs/puma560.yaml -q --out '" + out + "'");
  ASSERT_EQ(r["joints"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(r["joints"][i]["workspace_margins"], m["joints"][i]) << i;
  const std::string html = slurp(out);
  EXPECT_NE(html.find("Margins over the workspace"), std::string::npos);
  EXPECT_NE(html.find("joints.1.workspace_margins.gain_margin_dB"), std::string::npos);
}

TEST(CliArmMargins, CheckJudgesTheWorstPosesAndCsvHasEveryCase) {
  EXPECT_EQ(run_jointdyn("margins configs/puma560.yaml --set Kp=250 --check").exit_code, 0);
  // Joint 1's PM is 62.06 deg at the nominal pose but 60.18 deg at its worst: --min-pm 61 fails it alone.
  const auto f = run_jointdyn("margins configs/puma560.yaml --set Kp=250 --min-pm 61 --check --format json");
  EXPECT_EQ(f.exit_code, 1) << f.err;
  const json j = json::parse(f.out);
  EXPECT_FALSE(j["all_met"].get<bool>());
  EXPECT_FALSE(j["joints"][0]["margins_met"].get<bool>());
  EXPECT_TRUE(j["joints"][1]["margins_met"].get<bool>());
  EXPECT_TRUE(j["joints"][0]["nominal"]["loop"]["verdict"]["engineering"].get<bool>());
  const auto c = run_jointdyn("margins configs/puma560.yaml --format csv");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.out.rfind("joint,case,gm_db,wg_rad_s,pm_deg,wp_rad_s,Kv_per_s,bandwidth_rad_s,stable,link_inertia_kg_m2,q_rad\n", 0), 0u) << c.out;
  EXPECT_EQ(std::count(c.out.begin(), c.out.end(), '\n'), 10);  // the header and 3 cases of 3 joints
  EXPECT_NE(c.out.find("joint2,worst_pm,"), std::string::npos) << c.out;
}

TEST(CliArmMargins, HelpHasTheArmExample) {
  const auto h = run_jointdyn("margins --help");
  EXPECT_NE(h.out.find("jointdyn margins configs/puma560.yaml"), std::string::npos);
  const auto a = run_jointdyn("arm --help");
  EXPECT_NE(a.out.find("--set joint2.gear_ratio=80"), std::string::npos);
}

// The PUMA's joint3 sees the same link inertia at every pose (M_33 = 0.10952 kg m^2): its worst
// rows name no pose, where a search would name an arbitrary one.
TEST(CliArmMargins, AConstantInertiaJointNamesNoWorstPose) {
  const RunResult r = run_jointdyn("margins configs/puma560.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto at = r.out.find("\njoint3  nominal");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string rows = r.out.substr(at, r.out.find("\n\n", at) - at);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 3) << rows;  // nominal, worst GM, worst PM
  size_t n = 0;
  for (size_t p = rows.find("any pose (Jl constant)"); p != std::string::npos; p = rows.find("any pose (Jl constant)", p + 1)) ++n;
  EXPECT_EQ(n, 2u) << rows;
  EXPECT_EQ(r.out.find("any pose", 0) , r.out.find("any pose", at)) << "only joint3's rows: " << r.out;
}

}  // namespace
}  // namespace jointdyn::test
