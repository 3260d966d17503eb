// tests/cli_arm_simulate_test.cpp: `jointdyn arm CONFIG --simulate` end to end on the PUMA 560
// config: bad input exits 2 with the flag named and writes nothing; a run's JSON and CSV agree
// with each other and with the physics they claim (gravity sags a held joint only when on).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

const char* kPuma = "configs/puma560.yaml";

TEST(CliArmSimulate, BadInputExits2AndWritesNothing) {
  const std::string dir = temp_dir();
  const std::string csv = dir + "/sim.csv";
  RunResult r = run_jointdyn(std::string("arm ") + kPuma + " --simulate --step wrist=0.5 --out " + csv);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--step wrist=0.5: unknown joint 'wrist'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joint1, joint2, joint3"), std::string::npos) << r.err;
  r = run_jointdyn(std::string("arm ") + kPuma + " --simulate --step joint2=0.5 --duration -1 --out " + csv);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--duration -1: need a simulated time > 0"), std::string::npos) << r.err;
  r = run_jointdyn(std::string("arm ") + kPuma + " --step joint2=0.5");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--step: belongs to --simulate"), std::string::npos) << r.err;
  r = run_jointdyn(std::string("arm ") + kPuma + " --simulate --workspace");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = run_jointdyn(std::string("arm ") + kPuma + " --simulate --gravity maybe");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = run_jointdyn(std::string("arm ") + kPuma + " --simulate --loop-gain 0 --out " + csv);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("Kp should be > 0"), std::string::npos) << r.err;
  r = run_jointdyn(std::string("arm ") + kPuma + " --simulate --loop-gain joint2=-3 --out " + csv);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = run_jointdyn(std::string("arm ") + kPuma + " --simulate --sample-rate 1000 --dt 0.002 --out " + csv);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("give one of them"), std::string::npos) << r.err;
  FILE* f = std::fopen(csv.c_str(), "r");
  EXPECT_EQ(f, nullptr) << "no output after a refused run";
  if (f) std::fclose(f);
}

TEST(CliArmSimulate, JsonAndCsvOfAPumaRun) {
  const std::string csv = temp_dir() + "/sim.csv";
  const std::string base = std::string("arm ") + kPuma +
                           " --simulate --q 0,0.3,-0.5 --step joint2=0.4 --duration 0.5 --sample-rate 1000 "
                           "--loop-gain 300 --format json";
  RunResult on = run_jointdyn(base + " --out " + csv);
  ASSERT_EQ(on.exit_code, 0) << on.err;
  const auto j = nlohmann::json::parse(on.out);
  ASSERT_EQ(j["joints"].size(), 3u);
  EXPECT_EQ(j["joints"][1]["name"], "joint2");
  EXPECT_DOUBLE_EQ(j["joints"][1]["q_ref_rad"].get<double>(), 0.7);
  EXPECT_EQ(j["integrator"]["method"], "runge_kutta_dopri5");
  for (const char* k : {"max_error_rad", "overshoot_pct", "settling_s"}) {
    EXPECT_TRUE(j["joints"][1]["coupled"].contains(k)) << k;
    EXPECT_TRUE(j["joints"][1]["independent"].contains(k)) << k;
  }
  EXPECT_TRUE(j["joints"][2].contains("coupling_torque_ratio_max"));
  EXPECT_EQ(j["joints"][2]["independent"]["max_error_rad"].get<double>(), 0.0) << "the held elbow, alone, stays";
  EXPECT_GT(j["joints"][2]["coupled"]["max_error_rad"].get<double>(), 1e-4) << "the arm pushes the held elbow";
  const std::string text = slurp(csv);
  EXPECT_EQ(text.rfind("time_s,joint1_position_rad,joint1_velocity_rad_s,joint1_current_A,joint1_voltage_V,joint2_position_rad", 0), 0u)
      << text.substr(0, 200);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 502) << "header + 501 samples at 1 kHz over 0.5 s";
}

// No step: without gravity the arm stays exactly at rest; with it every loop settles where its motor
// holds g: n Kt i = g_i(q) and V = R i = Kp (q_ref - q), so q = q_ref - R g_i(q) / (n Kt Kp), with
// g(q) from `arm --q` at the pose it settled in.
TEST(CliArmSimulate, HeldArmSagsByTheGravityTorqueOverTheLoopStiffness) {
  const std::string sim = std::string("arm ") + kPuma +
                          " --simulate --q 0,0.3,-0.5 --duration 1 --sample-rate 1000 --loop-gain 300 --format json";
  RunResult off = run_jointdyn(sim + " --gravity off");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const nlohmann::json off_json = nlohmann::json::parse(off.out);  // kept alive: the loop below reads into it
  for (const auto& jt : off_json["joints"]) EXPECT_EQ(jt["coupled"]["max_error_rad"].get<double>(), 0.0);
  const std::string csv = temp_dir() + "/held.csv";
  RunResult on = run_jointdyn(sim + " --out " + csv);
  ASSERT_EQ(on.exit_code, 0) << on.err;
  const std::string text = slurp(csv);
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  std::vector<double> row;
  std::stringstream ss(last);
  for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
  ASSERT_EQ(row.size(), 1u + 4 * 3 + 3 + 2 * 3);  // + each joint's reference and commanded voltage
  char qarg[128];
  std::snprintf(qarg, sizeof qarg, " --q %.17g,%.17g,%.17g", row[1], row[5], row[9]);
  RunResult g = run_jointdyn(std::string("arm ") + kPuma + qarg + " --format json");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const auto gravity = nlohmann::json::parse(g.out)["gravity"];
  const double q0[] = {0.0, 0.3, -0.5}, gear[] = {62.6111, 107.815, 53.7063};
  for (int j = 0; j < 3; ++j) {
    const double sag = 2.1 * gravity[j].get<double>() / (gear[j] * 0.228 * 300.0);
    EXPECT_NEAR(row[1 + 4 * j], q0[j] - sag, 1e-3 * std::abs(sag) + 1e-9) << "joint " << j + 1;
  }
  EXPECT_GT(std::abs(row[5] - q0[1]), 1e-3) << "the shoulder sags visibly";
}

// Coulomb friction from the config (arm.joints.NAME.coulomb_friction_Nm, link side) reaches the
// simulation (JSON echoes it, the held shoulder's response changes); a negative value is refused
// naming the key and the file.
TEST(CliArmSimulate, CoulombFrictionFromTheConfigHoldsTheShoulder) {
  std::string yaml = slurp(kPuma);
  const std::string at = "joint2: {";
  ASSERT_NE(yaml.find(at), std::string::npos);
  const std::string dir = temp_dir();
  auto with_fc = [&](const std::string& fc) {
    std::string y = yaml;
    y.insert(y.find(at) + at.size(), "coulomb_friction_Nm: " + fc + ", ");
    const std::string path = dir + "/puma_fc_" + fc + ".yaml";
    std::ofstream(path) << y;
    return path;
  };
  const std::string sim = " --simulate --q 0,0.3,-0.5 --duration 1 --sample-rate 1000 --loop-gain 300 --format json";
  RunResult plain = run_jointdyn(std::string("arm ") + kPuma + sim);
  RunResult held = run_jointdyn("arm " + with_fc("60") + sim);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  ASSERT_EQ(held.exit_code, 0) << held.err;
  const auto p = nlohmann::json::parse(plain.out)["joints"][1], h = nlohmann::json::parse(held.out)["joints"][1];
  EXPECT_EQ(h["coulomb_friction_Nm"].get<double>(), 60.0);
  EXPECT_EQ(p["coulomb_friction_Nm"].get<double>(), 0.0);
  const double sag = p["coupled"]["max_error_rad"].get<double>(), stuck = h["coupled"]["max_error_rad"].get<double>();
  // The friction is smooth (Fc tanh(q'/w_c), analysis/arm_simulation.hpp), so it cannot hold a
  // static load for ever, but it changes the held joint's transient: the value is used, not ignored.
  EXPECT_GT(sag, 1e-3);
  EXPECT_GT(std::abs(stuck - sag), 0.1 * sag) << "the config's friction changes the response";
  RunResult bad = run_jointdyn("arm " + with_fc("-1") + sim);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("coulomb_friction_Nm"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find(".yaml:"), std::string::npos) << bad.err;
}

// The run's own warnings: JSON `warnings` without the PUMA config's two load notes (its
// non-physical link inertias, which lead the list; tests/cli_new_user_trial_test.cpp).
nlohmann::json run_warnings(const nlohmann::json& j) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& w : j["warnings"])
    if (w.get<std::string>().rfind(kPuma, 0) != 0) out.push_back(w);
  return out;
}

// A trajectory that overshoots past a joint's range, and a reference outside it, are warned about
// (the simulation has no end stops): on stderr and in JSON `warnings`, never in the exit code.
TEST(CliArmSimulate, LeavingTheJointRangeIsWarnedAbout) {
  const std::string base = std::string("arm ") + kPuma + " --simulate --duration 2 --format json";
  // joint2's range is +-1.91986 rad (+-110 deg); from 1.8 a 0.1 rad step at Kp = 20 V/rad overshoots.
  RunResult r = run_jointdyn(base + " --q 0,1.8,0 --step joint2=0.1 --loop-gain joint2=20");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  const double overshoot = j["joints"][1]["coupled"]["overshoot_pct"];
  const double peak = 1.8 + 0.1 * (1.0 + overshoot / 100.0);
  ASSERT_GT(peak, 1.91986);  // the figures themselves say the range is left
  ASSERT_EQ(run_warnings(j).size(), 1u) << j["warnings"].dump();
  const std::string w = run_warnings(j)[0];
  EXPECT_NE(w.find("joint 'joint2' leaves its range [-1.91986, 1.91986] rad at t = "), std::string::npos) << w;
  EXPECT_NE(r.err.find("warning: joint 'joint2' leaves its range"), std::string::npos) << r.err;
  // Kp = 100: 12.5 % overshoot peaks at 1.9125 rad, inside: no warning.
  r = run_jointdyn(base + " --q 0,1.8,0 --step joint2=0.1 --loop-gain joint2=100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_LT(1.8 + 0.1 * (1.0 + j["joints"][1]["coupled"]["overshoot_pct"].get<double>() / 100.0), 1.91986);
  EXPECT_TRUE(run_warnings(j).empty()) << j["warnings"].dump();
  r = run_jointdyn(base + " --step joint2=2.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(run_warnings(j).empty());
  EXPECT_NE(run_warnings(j)[0].get<std::string>().find("the reference q_ref = 2.5 rad is outside its range"), std::string::npos)
      << j["warnings"].dump();
}

// A joint without a range (no range_rad in its DH row: a continuous joint) has no stops to leave:
// the same 4 rad step of the base is warned about with the range and not without it.
TEST(CliArmSimulate, AJointWithoutARangeIsNeverOutOfIt) {
  std::ifstream in("configs/paper_arm_dh.yaml");
  ASSERT_TRUE(in.good());
  std::string text, line;
  while (std::getline(in, line)) {
    const size_t at = line.find(" range_rad: [-3.14159, 3.14159],");
    if (at != std::string::npos) line.erase(at, std::string(" range_rad: [-3.14159, 3.14159],").size());
    text += line + "\n";
  }
  ASSERT_EQ(text.find("[-3.14159, 3.14159]"), std::string::npos) << "the base's range is in the config as expected";
  const std::string cfg = write_temp("arm_unlimited_base.yaml", text);
  const std::string step = " --simulate --step base=4 --duration 0.3 --format json";
  RunResult r = run_jointdyn("arm configs/paper_arm_dh.yaml" + step);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["warnings"].size(), 1u) << j["warnings"].dump();
  EXPECT_NE(j["warnings"][0].get<std::string>().find("joint 'base': the reference q_ref = 4 rad"), std::string::npos);
  r = run_jointdyn("arm " + cfg + step);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"].dump();
}

}  // namespace
}  // namespace jointdyn::test
