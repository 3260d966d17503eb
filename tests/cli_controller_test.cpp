// tests/cli_controller_test.cpp: --controller p|pd|pid through the commands. margins of a PID
// loop equal analysis::open_loop's of the same LoopSpec; a gain the controller lacks is refused
// (exit 2, naming the flag); design varies Kd and reports it in JSON and in DESIGN.yaml, which
// margins reads back to the design's margins; --controller p changes nothing, bit for bit.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/loop_spec.hpp"
#include "cli_util.hpp"
#include "io/config/model_config.hpp"

namespace jointdyn::test {
namespace {
using Json = nlohmann::json;

TEST(CliController, PidMarginsAreTheLoopSpecsOpenLoop) {
  const RunResult r = run_jointdyn(
      "margins configs/paper_joint1.yaml --controller pid --set Kp=20 --set Kd=0.2 --set Ki=10 --set Tf=0.002 "
      "--format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  io::ModelConfig cfg = io::load_model_config(source_dir() + "/configs/paper_joint1.yaml");
  model::JointParams& p = cfg.joints[0];
  p.controller = model::ControllerKind::PID;
  p.loop_gain_V_per_rad = 20.0;
  p.derivative_gain_V_s_per_rad = 0.2;
  p.integral_gain_V_per_rad_s = 10.0;
  p.derivative_filter_s = 0.002;
  const analysis::Margins m = analysis::stability_margins(analysis::open_loop(io::loop_spec(cfg, 0)), cfg.analysis.margins);
  EXPECT_DOUBLE_EQ(j["gm_db"].get<double>(), m.gm_dB);
  EXPECT_DOUBLE_EQ(j["pm_deg"].get<double>(), m.pm_deg);
  EXPECT_DOUBLE_EQ(j["wp_rad_s"].get<double>(), m.wp_rad_s);
  EXPECT_EQ(j["transfer_function"]["den"].size(), 6u);  // s (Tf s + 1) s (J L s^2 + ...)
  EXPECT_EQ(j["controller"]["kind"], "pid");
  EXPECT_EQ(j["controller"]["integral_gain_V_per_rad_s"], 10.0);
  EXPECT_FALSE(Json::parse(run_jointdyn("margins configs/paper_joint1.yaml --format json").out).contains("controller"));
}

TEST(CliController, AGainTheControllerLacksIsRefused) {
  const RunResult r = run_jointdyn("margins configs/paper_joint1.yaml --set Kd=0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--set Kd=0.1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--controller"), std::string::npos) << r.err;
  const RunResult v = run_jointdyn("design configs/paper_joint1.yaml --vary Ki=0.1:10 --format json");
  EXPECT_EQ(v.exit_code, 2) << v.out;
  EXPECT_NE(v.err.find("'Ki'"), std::string::npos) << v.err;
  const RunResult bad = run_jointdyn("margins configs/paper_joint1.yaml --controller pi");
  EXPECT_EQ(bad.exit_code, 2);
}

TEST(CliController, PIsTheLoopAsBeforeBitForBit) {
  for (const std::string cmd : {"margins configs/paper_joint1.yaml --format json",
                                "bode configs/paper_joint2.yaml --format json --points 40",
                                "sweep configs/paper_joint1.yaml --format csv"}) {
    const RunResult a = run_jointdyn(cmd), b = run_jointdyn(cmd + " --controller p");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(a.out, b.out) << cmd;
  }
}

TEST(CliController, DesignVariesKdAndItsYamlReadsBack) {
  const std::string dir = temp_dir();
  const RunResult r = run_jointdyn("design configs/paper_joint1.yaml --controller pd --set Tf=0.001 --vary Kp=1:100 "
                                   "--vary Kd=1e-3:1 --objective crossover --crossover-band 1:300 --out " + dir +
                                   "/D.yaml --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const Json j = Json::parse(r.out)["joints"][0];
  ASSERT_TRUE(j["design"].contains("Kd")) << j.dump(2);
  EXPECT_EQ(j["design"]["controller"], "pd");
  EXPECT_FALSE(j["design"].contains("Ki"));
  EXPECT_TRUE(j["figures"]["Kv_per_s"].is_number());
  const double Kd = j["design"]["Kd"];
  EXPECT_GE(Kd, 1e-3);
  EXPECT_LE(Kd, 1.0);
  const std::string yaml = slurp(dir + "/D.yaml");
  EXPECT_NE(yaml.find("controller: pd"), std::string::npos) << yaml;
  const RunResult m = run_jointdyn("margins " + dir + "/D.yaml --format json");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const Json mj = Json::parse(m.out);
  EXPECT_NEAR(mj["pm_deg"].get<double>(), j["margins"]["pm_deg"].get<double>(), 1e-9);
  EXPECT_NEAR(mj["wp_rad_s"].get<double>(), j["figures"]["crossover_rad_s"].get<double>(),
              1e-9 * mj["wp_rad_s"].get<double>());
}

// The PUMA 560 held at q = (0, 0.3, -0.5) under P loops (Kp 250 V/rad, 1 kHz) sags at the shoulder
// by about 0.0106 rad (R g / (n Kt Kp)); with --feedforward gravity the loop starts from the holding
// voltage and the largest error is the brief transient while the current builds (< 1e-3 rad).
TEST(CliController, GravityFeedForwardHoldsThePumaShoulder) {
  const std::string base = "arm configs/puma560.yaml --simulate --q 0,0.3,-0.5 --duration 1 --loop-gain 250 "
                           "--sample-rate 1000 --format json";
  const RunResult p = run_jointdyn(base), g = run_jointdyn(base + " --feedforward gravity");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  ASSERT_EQ(g.exit_code, 0) << g.err;
  const Json jp = Json::parse(p.out), jg = Json::parse(g.out);
  EXPECT_FALSE(jp.contains("feedforward"));
  EXPECT_EQ(jg["feedforward"], "gravity");
  const double sag = jp["joints"][1]["coupled"]["max_error_rad"], held = jg["joints"][1]["coupled"]["max_error_rad"];
  EXPECT_GT(sag, 5e-3);
  EXPECT_LT(held, 1e-3);
  const RunResult bad = run_jointdyn("arm configs/puma560.yaml --feedforward gravity");
  EXPECT_EQ(bad.exit_code, 2);  // a --simulate flag without --simulate
}

// The value of column `name` in the last row of a CSV.
double last_value(const std::string& csv, const std::string& name) {
  auto cells = [](const std::string& line) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    return v;
  };
  const std::vector<std::string> head = cells(csv.substr(0, csv.find('\n')));
  std::string last = csv.substr(0, csv.find_last_not_of('\n') + 1);
  const std::vector<std::string> row = cells(last.substr(last.rfind('\n') + 1));
  for (size_t k = 0; k < head.size() && k < row.size(); ++k)
    if (head[k] == name) return std::stod(row[k]);
  return std::nan("");
}

// A PID on every joint (arm.controller: pid, Ki = 1250 V/(rad s)) holds the PUMA at q = 0, the
// shoulder horizontal under its largest gravity torque: after 3 s its error is below 1e-6 rad where
// the P loop alone (Kp 250 V/rad) sags by 0.0109 rad.
TEST(CliController, PidHoldsThePumaShoulderWithNoStaticError) {
  std::string y = slurp(source_dir() + "/configs/puma560.yaml");
  y.insert(y.find("  name: puma560\n") + 16, "  controller: pid\n");
  for (const std::string j : {"joint1", "joint2", "joint3"}) {
    const size_t at = y.find("    " + j + ": {") + j.size() + 7;
    y.insert(at, "integral_gain_V_per_rad_s: 1250, ");
  }
  const std::string dir = temp_dir(), cfg = write_temp("puma_pid.yaml", y);
  const std::string run = " --simulate --q 0,0,0 --duration 3 --loop-gain 250 --sample-rate 1000 --out ";
  const RunResult pid = run_jointdyn("arm " + cfg + run + dir + "/pid.csv");
  ASSERT_EQ(pid.exit_code, 0) << pid.err;
  const RunResult p = run_jointdyn("arm configs/puma560.yaml" + run + dir + "/p.csv");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const double sag = last_value(slurp(dir + "/p.csv"), "joint2_position_rad");
  const double held = last_value(slurp(dir + "/pid.csv"), "joint2_position_rad");
  EXPECT_NEAR(sag, -0.0109, 2e-4);
  EXPECT_LT(std::abs(held), 1e-6);
  // The integral carries the holding current: the same 1.30 A the P loop needs at its sagged pose.
  EXPECT_NEAR(last_value(slurp(dir + "/pid.csv"), "joint2_current_A"), 1.30, 0.01);
}

}  // namespace
}  // namespace jointdyn::test
