// `jointdyn fit ARM_CONFIG --data LOG.csv` and `jointdyn validate IDENTIFIED --data OTHER.csv`
// (issue 25) end to end: synthetic PUMA 560 logs (tests/arm_log_util.hpp) written as CSV, one
// joint logged as a current, the JSON parsed; bad input exits 2 naming the file and column.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "arm_log_util.hpp"
#include "cli_util.hpp"
#include "io/config/arm_config.hpp"

using namespace jointdyn;

namespace {

// time_s, per joint position and torque; joint3 as a current (tau / (n Kt)). friction: by default
// 5.8, 9.5, 4 N m s/rad viscous, 2, 3, 1.5 N m Coulomb, 0.5, -1, 0.3 N m offsets.
std::string write_log(const std::string& name, unsigned seed, const io::ArmConfig& cfg, const test::ArmFriction* friction = nullptr,
                      double noise_Nm = 0.5) {
  const model::ArmDynamics dyn(cfg.arm);
  test::ArmFriction fr;
  fr.fv = Eigen::Vector3d(5.8, 9.5, 4.0), fr.fc = Eigen::Vector3d(2.0, 3.0, 1.5), fr.offset = Eigen::Vector3d(0.5, -1.0, 0.3);
  if (friction) fr = *friction;
  test::ArmLogOptions lo;
  lo.seed = seed;
  lo.duration_s = 10.0;
  lo.noise_Nm = noise_Nm;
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
    EXPECT_TRUE(b["poorly_determined"].is_boolean()) << b["combination"];
    EXPECT_EQ(b["verdict"], b["poorly_determined"].get<bool>() ? "poorly determined" : "identifiable") << b["combination"];
    EXPECT_EQ(b["poorly_determined"].get<bool>(), b["relative_std_pct"].get<double>() > 10.0) << b["combination"];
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

// --evals spent before COBYLA's tolerance: not "solved" but stopped at the evaluation limit (the
// design command's max_evaluations), the best trajectory found kept, exit 0.
TEST(CliArmIdentify, ExciteSaysWhenItStoppedAtTheEvaluationLimit) {
  const std::string cmd = "excite configs/puma560.yaml --duration 10 --harmonics 4 --base-frequency 0.1 --evals 20";
  const test::RunResult t = test::run_jointdyn(cmd);
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("stopped at the evaluation limit (--evals 20)"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("solved"), std::string::npos) << t.out;
  const test::RunResult j = test::run_jointdyn(cmd + " --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto o = nlohmann::json::parse(j.out);
  EXPECT_EQ(o["status"], "max_evaluations");
  EXPECT_EQ(o["evaluations"].get<int>(), 20);
  EXPECT_NE(o["message"].get<std::string>().find("NLOPT_MAXEVAL_REACHED"), std::string::npos);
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

// Issue 25 item 6, the path from log to design: a log of the PUMA with catalogue motors and a
// 48 V / 10 A amplifier (configs/puma560_re40.yaml) -> `fit --arm-config` -> the identified arm read
// by `arm --workspace`, `design --robust workspace --move` and `arm --simulate --move`, each giving
// the truth's (the source config's) answer: the identified config keeps the motor and drive data.
TEST(CliArmIdentify, IdentifiedArmFeedsWorkspaceDesignAndSimulation) {
  const io::ArmConfig cfg = io::load_arm_config(test::source_dir() + "/configs/puma560_re40.yaml");
  test::ArmFriction fr;  // the config's: viscous n^2 Bm, no Coulomb friction, no offset
  fr.fv.resize(3), fr.fc = Eigen::Vector3d::Zero(), fr.offset = Eigen::Vector3d::Zero();
  for (int j = 0; j < 3; ++j) {
    const model::JointParams& m = cfg.arm.motors[static_cast<size_t>(j)];
    fr.fv[j] = m.gear_ratio * m.gear_ratio * m.motor_damping_Nms_per_rad;
  }
  const std::string log = write_log("re40.csv", 5, cfg, &fr, 0.05);  // a torque sensor's noise: joint 3's rotor to 1 %
  const std::string yaml = test::temp_dir() + "/re40_identified.yaml";
  const test::RunResult f = test::run_jointdyn("fit configs/puma560_re40.yaml --data " + log + " --arm-config " + yaml + " -q");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const io::ArmConfig id = io::load_arm_config(yaml);
  ASSERT_EQ(id.drives.size(), 3u);
  for (size_t j = 0; j < 3; ++j) {  // carried over from the source config
    EXPECT_EQ(id.drives[j].supply_voltage_V, 48.0);
    EXPECT_EQ(id.drives[j].peak_current_A, 10.0);
    EXPECT_EQ(id.drives[j].continuous_current_A, 3.0);
    EXPECT_EQ(id.drives[j].max_motor_speed_rad_s, 1256.6);
    EXPECT_EQ(id.arm.motors[j].loop_gain_V_per_rad, 100.0);
    EXPECT_EQ(id.arm.motors[j].gear_ratio, cfg.arm.motors[j].gear_ratio);
    EXPECT_EQ(id.arm.motors[j].resistance_ohm, 1.16);
  }
  auto json_of = [](const std::string& args) {
    const test::RunResult r = test::run_jointdyn(args + " --format json");
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return nlohmann::json::parse(r.out);
  };
  // Workspace: each joint's reflected-inertia range (n Jm + Jl / n) within 2 % of the truth's. (Jl
  // alone may differ: joint 1's rotor Ia regroups with link 1's Izz, and only their sum is determined.)
  const auto wt = json_of("arm configs/puma560_re40.yaml --workspace"), wi = json_of("arm " + yaml + " --workspace");
  for (size_t j = 0; j < 3; ++j)
    for (const char* k : {"reflected_inertia_min_kg_m2", "reflected_inertia_max_kg_m2"}) {
      const double t = wt["joints"][j][k].get<double>();
      EXPECT_NEAR(wi["joints"][j][k].get<double>(), t, 0.02 * t) << wt["joints"][j]["name"] << " " << k;
    }
  // Robust design with the drive check of a 1 rad / 1 s move of joint2: certified, and the gear
  // ratios its drive can execute it with within 1 % of the truth's ([194.9, 369.2]).
  const std::string design = " --robust workspace --move joint2=1:1 --tracking-tolerance 2";
  const auto dt = json_of("design configs/puma560_re40.yaml" + design), di = json_of("design " + yaml + design);
  EXPECT_TRUE(di["certified"].get<bool>());
  const auto& gt = dt["joints"][1]["drive"];
  const auto& gi = di["joints"][1]["drive"];
  for (const char* k : {"gear_ratio_min", "gear_ratio_max"})
    EXPECT_NEAR(gi[k].get<double>(), gt[k].get<double>(), 0.01 * gt[k].get<double>()) << k;
  EXPECT_TRUE(gi["simulated"]["tracks"].get<bool>());
  EXPECT_TRUE(gi["simulated"]["within_ratings"].get<bool>());
  // The simulated task: joint2's end error within 0.05 % of the move of the truth's.
  const std::string sim = " --simulate --move joint2=1:1 --duration 1.5 --sample-rate 1000";
  const auto st = json_of("arm configs/puma560_re40.yaml" + sim), si = json_of("arm " + yaml + sim);
  EXPECT_NEAR(si["joints"][1]["tracking"]["end_error_pct"].get<double>(),
              st["joints"][1]["tracking"]["end_error_pct"].get<double>(), 0.05);
  EXPECT_EQ(si["joints"][1]["drive"]["limits"]["supply_voltage_V"].get<double>(), 48.0);
}
