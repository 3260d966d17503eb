// tests/cli_arm_test.cpp: `jointdyn arm` end to end (issue 12): the JSON keys, torque =
// M qdd + coriolis + gravity, M = M_link + n^2 Jm, the workspace table, the PUMA's warnings, the
// --plot transaction, and bad configs/flags exiting 2 with the file and element named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "plot_util.hpp"

namespace jointdyn::test {
namespace {

nlohmann::json parse(const RunResult& r) {
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(CliArm, StateJsonHoldsTheIssueKeysAndTorqueIsTheirSum) {
  const auto j = parse(run_jointdyn("arm configs/puma560.yaml --q 0.1,0.5,-1 --qd 1,-0.5,0.3 --qdd 2,1,-1 --format json"));
  for (const char* k : {"M", "M_link", "coriolis", "gravity", "torque"}) ASSERT_TRUE(j.contains(k)) << k;
  const double n[3] = {62.6111, 107.815, 53.7063}, qdd[3] = {2, 1, -1};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["M"][i][i].get<double>() - j["M_link"][i][i].get<double>(), n[i] * n[i] * 200e-6, 1e-12);
    double t = j["coriolis"][i].get<double>() + j["gravity"][i].get<double>();
    for (int k = 0; k < 3; ++k) t += j["M"][i][k].get<double>() * qdd[k];
    EXPECT_NEAR(j["torque"][i].get<double>(), t, 1e-9 * (1 + std::abs(t)));
  }
  EXPECT_NEAR(j["gravity"][0].get<double>(), 0.0, 1e-9);  // vertical base axis
}

TEST(CliArm, UrdfTwinPrintsTheSameNumbers) {
  const auto a = parse(run_jointdyn("arm configs/paper_arm_dh.yaml --q 0.2,0.3,0.5 --qd 1,1,1 --format json"));
  const auto b = parse(run_jointdyn("arm configs/paper_arm_urdf.yaml --q 0.2,0.3,0.5 --qd 1,1,1 --format json"));
  for (const char* k : {"coriolis", "gravity", "torque"})
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[k][i].get<double>(), b[k][i].get<double>(), 1e-12) << k;
  // Shoulder gravity of the rods at q1 = 0.3, q2 = 0.5: (m1 L1/2 + m2 L1) g cos q1 + m2 L2/2 g cos(q1 + q2).
  const double g1 = (0.5 + 0.06) * 9.81 * std::cos(0.3) + 0.06 * 0.45 * 9.81 * std::cos(0.8);
  EXPECT_NEAR(std::abs(a["gravity"][1].get<double>()), g1, 1e-12);
}

TEST(CliArm, WorkspaceJsonAndPumaWarnings) {
  const auto r = run_jointdyn("arm configs/puma560.yaml --workspace --grid 25 --format json");
  const auto j = parse(r);
  EXPECT_NE(r.err.find("warning: "), std::string::npos);
  EXPECT_NE(r.err.find("link 'link1'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("link 'link3'"), std::string::npos) << r.err;
  ASSERT_EQ(j["joints"].size(), 3u);
  for (const char* k : {"name", "link_inertia_min_kg_m2", "link_inertia_max_kg_m2", "q_at_min", "q_at_max",
                        "reflected_inertia_min_kg_m2", "reflected_inertia_max_kg_m2", "gravity_max_abs_Nm",
                        "coupling_max"})
    EXPECT_TRUE(j["joints"][0].contains(k)) << k;
  const auto& base = j["joints"][0];
  // The base's link inertia roughly doubles across the PUMA's workspace (issue 12's "why").
  EXPECT_GT(base["link_inertia_max_kg_m2"].get<double>() / base["link_inertia_min_kg_m2"].get<double>(), 1.8);
  // Reflected inertia J = n Jm + Jl / n.
  EXPECT_NEAR(base["reflected_inertia_max_kg_m2"].get<double>(),
              62.6111 * 200e-6 + base["link_inertia_max_kg_m2"].get<double>() / 62.6111, 1e-12);
  EXPECT_GT(j["joints"][1]["gravity_max_abs_Nm"].get<double>(), 10.0);
}

TEST(CliArm, PlotFailureWritesNothingAndGoodPlotWritesBoth) {
  const std::string d = temp_dir();
  {
    ScopedEnv gp("JOINTDYN_GNUPLOT", "false");
    const auto r = run_jointdyn("arm configs/paper_arm_dh.yaml --workspace --grid 9 --out " + d + "/w.txt --plot " +
                                d + "/w.svg");
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d + "/w.txt"));
    EXPECT_FALSE(std::filesystem::exists(d + "/w.svg"));
  }
  const auto r = run_jointdyn("arm configs/paper_arm_dh.yaml --workspace --grid 9 --out " + d + "/w.txt --plot " + d +
                              "/w.svg");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d + "/w.txt"));
  EXPECT_NE(slurp(d + "/w.svg").find("<svg"), std::string::npos);
}

TEST(CliArm, BadInputExits2NamingFileAndElement) {
  auto r = run_jointdyn("arm configs/puma560.yaml --q 0,1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--q"), std::string::npos) << r.err;
  r = run_jointdyn("arm configs/paper_arm.yaml --q 0,0,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("configs/paper_arm.yaml:9:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("convert"), std::string::npos) << r.err;
  r = run_jointdyn("arm configs/puma560.yaml --q 0,0,0 --grid 5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--grid"), std::string::npos) << r.err;
  r = run_jointdyn("bode configs/puma560.yaml");  // margins takes it (worst over the workspace); bode does not
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("jointdyn arm"), std::string::npos) << r.err;
  const std::string bad = write_temp("arm.yaml", slurp(source_dir() + "/configs/puma560.yaml") + "    joint4: {}\n");
  r = run_jointdyn("arm " + bad + " --q 0,0,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad + ":"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("arm.joints.joint4"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace jointdyn::test
