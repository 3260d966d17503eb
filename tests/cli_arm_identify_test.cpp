// `jointdyn fit ARM_CONFIG --data LOG.csv` and `jointdyn validate IDENTIFIED --data OTHER.csv`
// (issue 25) end to end: synthetic PUMA 560 logs (tests/arm_log_util.hpp) written as CSV, one
// joint logged as a current, the JSON parsed; bad input exits 2 naming the file and column.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "arm_log_util.hpp"
#include "cli_util.hpp"
#include "io/arm_config.hpp"

using namespace jointdyn;

namespace {

// time_s, per joint position and torque; joint3 as a current (tau / (n Kt)).
std::string write_log(const std::string& name, unsigned seed, const io::ArmConfig& cfg) {
  const model::ArmDynamics dyn(cfg.arm);
  test::ArmFriction fr;
  fr.fv = Eigen::Vector3d(5.8, 9.5, 4.0), fr.fc = Eigen::Vector3d(2.0, 3.0, 1.5), fr.offset = Eigen::Vector3d(0.5, -1.0, 0.3);
  test::ArmLogOptions lo;
  lo.seed = seed;
  lo.duration_s = 10.0;
  lo.noise_Nm = 0.5;
  const identify::ArmRecord r = test::synthetic_arm_log(dyn, fr, lo);
  const double gain3 = cfg.arm.motors[2].gear_ratio * cfg.arm.motors[2].torque_constant_Nm_per_A;
  std::string csv = "time_s,joint1_position_rad,joint1_torque_Nm,joint2_position_rad,joint2_torque_Nm,joint3_position_rad,joint3_current_A\n";
  char buf[512];
  for (size_t k = 0; k < r.t_s.size(); ++k) {
    const Eigen::Index i = static_cast<Eigen::Index>(k);
    std::snprintf(buf, sizeof buf, "%.9f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", r.t_s[k], r.q_rad(i, 0), r.tau_Nm(i, 0),
                  r.q_rad(i, 1), r.tau_Nm(i, 1), r.q_rad(i, 2), r.tau_Nm(i, 2) / gain3);
    csv += buf;
  }
  return test::write_temp(name, csv);
}

}  // namespace

TEST(CliArmIdentify, FitsThenValidatesOnAnotherLog) {
  const io::ArmConfig cfg = io::load_arm_config(test::source_dir() + "/configs/puma560.yaml");
  const std::string fit_log = write_log("fit.csv", 1, cfg), other = write_log("other.csv", 2, cfg);
  const std::string out = test::temp_dir() + "/arm_fit.json";
  const test::RunResult r = test::run_jointdyn("fit configs/puma560.yaml --data " + fit_log + " --format json --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out.substr(0, 2000);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["input"], "mixed");
  EXPECT_EQ(j["base_parameter_count"], 25);
  EXPECT_EQ(j["full_parameter_count"], 42);
  ASSERT_EQ(j["base_parameters"].size(), 25u);
  for (const auto& b : j["base_parameters"]) {
    EXPECT_TRUE(b["identifiable"].get<bool>()) << b["combination"];
    EXPECT_GT(b["std"].get<double>(), 0.0);
  }
  // joint1.Fc: the truth, 2 N m, within 4 sigma.
  const auto& fc1 = j["base_parameters"][16];
  EXPECT_EQ(fc1["combination"], "joint1.Fc");
  EXPECT_NEAR(fc1["value"].get<double>(), 2.0, 4.0 * fc1["std"].get<double>());
  EXPECT_GT(j["condition_number"].get<double>(), 1.0);
  EXPECT_EQ(j["joints"].size(), 3u);
  // The published PUMA set is not physical; the consistent set nearest to the fit is.
  const auto& cp = j["consistent_parameters"];
  EXPECT_LT(cp["torque_difference_pct"].get<double>(), 1.0);
  ASSERT_EQ(cp["links"].size(), 3u);
  for (const auto& l : cp["links"]) EXPECT_TRUE(l["physical"].get<bool>()) << l["link"];

  // Both logs together: the same parameters from twice the rows.
  const test::RunResult two = test::run_jointdyn("fit configs/puma560.yaml --data " + fit_log + " --data " + other + " --format json");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto j2 = nlohmann::json::parse(two.out);
  EXPECT_NEAR(j2["signal_processing"]["rows_per_joint"].get<double>(), 2.0 * j["signal_processing"]["rows_per_joint"].get<double>(), 4.0);
  EXPECT_LT(j2["base_parameters"][16]["std"].get<double>(), fc1["std"].get<double>());

  const test::RunResult refused = test::run_jointdyn("validate " + out + " --data " + other + " --max-error 5");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("--max-error"), std::string::npos) << refused.err;
  const test::RunResult v = test::run_jointdyn("validate " + out + " --data " + other + " --format json");
  ASSERT_EQ(v.exit_code, 0) << v.err << v.out;
  const auto vj = nlohmann::json::parse(v.out);
  ASSERT_EQ(vj["joints"].size(), 3u);
  for (const auto& jt : vj["joints"]) {
    EXPECT_GT(jt["fit_pct"].get<double>(), 95.0) << jt["name"];
    EXPECT_GT(jt["max_error_Nm"].get<double>(), jt["rms_error_Nm"].get<double>());
  }
}

TEST(CliArmIdentify, MissingColumnAndJointFlagsAreInputErrors) {
  const std::string bad = test::write_temp("bad.csv", "time_s,joint1_position_rad\n0,0\n0.001,0\n");
  const test::RunResult r = test::run_jointdyn("fit configs/puma560.yaml --data " + bad);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(bad + ":1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joint1_torque_Nm"), std::string::npos) << r.err;
  const test::RunResult f = test::run_jointdyn("fit configs/puma560.yaml --data " + bad + " --fix J=1");
  EXPECT_EQ(f.exit_code, 2);
  EXPECT_NE(f.err.find("--fix"), std::string::npos) << f.err;
  const test::RunResult c = test::run_jointdyn("fit configs/emps.yaml --data " + bad + " --cutoff-hz 5");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("--cutoff-hz"), std::string::npos) << c.err;
}

TEST(CliArmIdentify, ExciteWritesATrajectoryAtRestAtBothEnds) {
  const std::string csv = test::temp_dir() + "/excite.csv";
  const test::RunResult r = test::run_jointdyn("excite configs/puma560.yaml --duration 10 --harmonics 4 --base-frequency 0.1 "
                                               "--evals 300 --rate 100 --format json --out " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["condition_number"].get<double>(), j["initial_condition_number"].get<double>());
  EXPECT_EQ(j["joints"].size(), 3u);
  std::ifstream in(csv);
  std::string header, line, first, last;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("time_s,joint1_position_rad,joint1_velocity_rad_s,joint1_acceleration_rad_s2", 0), 0u);
  int rows = 0;
  while (std::getline(in, line)) (rows++ == 0 ? first : last) = line;
  EXPECT_EQ(rows, 1001);
  for (const std::string* row : {&first, &last}) {
    double v[10];
    ASSERT_EQ(std::sscanf(row->c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                          &v[6], &v[7], &v[8], &v[9]), 10);
    for (int k : {2, 3, 5, 6, 8, 9}) EXPECT_NEAR(v[k], 0.0, 1e-9) << *row;  // at rest
  }
  const test::RunResult bad = test::run_jointdyn("excite configs/puma560.yaml --duration 15 --base-frequency 0.1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("whole number of periods"), std::string::npos) << bad.err;
}

// The consistent set written as an arm config and its URDF: it loads without a warning (physical)
// and `jointdyn arm` reads it.
TEST(CliArmIdentify, ConsistentSetWrittenAsArmConfig) {
  const io::ArmConfig cfg = io::load_arm_config(test::source_dir() + "/configs/puma560.yaml");
  const std::string log = write_log("fit.csv", 3, cfg);
  const std::string yaml = test::temp_dir() + "/puma_identified.yaml";
  const test::RunResult r =
      test::run_jointdyn("fit configs/puma560.yaml --data " + log + " --arm-config " + yaml + " -q --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const io::ArmConfig id = io::load_arm_config(yaml);
  EXPECT_TRUE(id.warnings.empty()) << id.warnings[0];
  ASSERT_EQ(id.arm.dof(), 3);
  // The links read back are the JSON's consistent set (the URDF's numbers round trip).
  for (int l = 0; l < 3; ++l) {
    const auto& jl = j["consistent_parameters"]["links"][static_cast<size_t>(l)];
    EXPECT_NEAR(id.arm.segments[static_cast<size_t>(l)].mass_kg, jl["mass_kg"].get<double>(), 1e-12);
    EXPECT_NEAR(id.arm.segments[static_cast<size_t>(l)].com_m.x(), jl["com_m"][0].get<double>(), 1e-12);
    EXPECT_NEAR(id.arm.segments[static_cast<size_t>(l)].inertia_kg_m2(2, 2), jl["inertia_kg_m2"][2].get<double>(), 1e-12);
  }
  EXPECT_NEAR(id.arm.coulomb_friction_Nm[0], 2.0, 0.2);
  // Joint 1's rotor: Ia1 regroups with link 1's Izz, so only the sum is determined; joint 3's is its own.
  EXPECT_GT(id.arm.motors[2].motor_inertia_kg_m2, 0.0);
  const test::RunResult a = test::run_jointdyn("arm " + yaml + " --q 0,0.5,-1 --format json");
  EXPECT_EQ(a.exit_code, 0) << a.err;
}
