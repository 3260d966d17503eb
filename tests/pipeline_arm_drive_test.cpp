// tests/pipeline_arm_drive_test.cpp: the issue-22 trial config (configs/puma560_re40.yaml: PUMA
// 560 links 1-3, a maxon RE 40 class motor per joint, 48 V / 10 A amplifiers) through
// `arm --simulate` (amplifier limits, drive figures and warnings, moves, a trajectory file) and
// through the gear-ratio check (pipeline/drive_design.hpp), plus the drive keys' config errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/design_task_run.hpp"
#include "pipeline/drive_design.hpp"

namespace jointdyn::pipeline {
namespace {

const char* kTrial = "configs/puma560_re40.yaml";

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

bool contains_any(const std::vector<std::string>& v, const std::string& a, const std::string& b) {
  for (const auto& s : v)
    if (s.find(a) != std::string::npos && s.find(b) != std::string::npos) return true;
  return false;
}

TEST(ArmDrive, TrialConfigLoadsTheDriveOfEveryJoint) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  ASSERT_EQ(cfg.drives.size(), 3u);
  for (const auto& d : cfg.drives) {
    EXPECT_EQ(d.supply_voltage_V, 48.0);
    EXPECT_EQ(d.peak_current_A, 10.0);
    EXPECT_EQ(d.continuous_current_A, 3.0);
    EXPECT_NEAR(d.max_motor_speed_rad_s, 12000.0 * 2.0 * 3.14159265358979 / 60.0, 0.1);
  }
  for (const auto& w : cfg.warnings) EXPECT_EQ(w.find("_A'"), std::string::npos) << w;  // the URDF's link notes only
}

// The README's step with Kp 250 asks 125 V of a 48 V supply: the coupled run stays within the
// supply (1e-9) and the 10 A limit on every joint, and says the amplifier limited it.
TEST(ArmDrive, StepAskingFor125VStaysWithinTheAmplifier) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  ArmSimulateRequest req;
  req.steps = {"joint2=0.5", "joint3=-0.5"};
  req.loop_gains = {"250"};
  req.sample_rate_hz = 1000.0;
  req.duration_s = 0.5;
  req.gravity = false;
  const ArmSimulateResult r = simulate_arm(cfg, req);
  ASSERT_TRUE(r.ok()) << r.message;
  for (int j = 1; j < 3; ++j) {
    const auto& f = r.joints[static_cast<size_t>(j)].drive;
    EXPECT_NEAR(f.peak_command_V, 125.0, 1e-9) << j;
    EXPECT_LE(f.peak_voltage_V, 48.0 + 1e-9) << j;
    EXPECT_LE(r.coupled.V_V.col(j).cwiseAbs().maxCoeff(), 48.0 + 1e-9) << j;
    EXPECT_LE(f.peak_current_A, 10.0 + 1e-9) << j;
    EXPECT_GT(f.saturated_fraction, 0.0) << j;
  }
  EXPECT_TRUE(contains_any(r.warnings, "joint 'joint2'", "the amplifier limits the loop")) << r.warnings.size();
  const io::Json j = arm_simulation_json(r);
  const io::Json& d = j["joints"][1]["drive"];
  for (const char* k : {"peak_voltage_V", "peak_current_A", "rms_current_A", "peak_motor_speed_rad_s", "saturated_fraction"})
    EXPECT_TRUE(d.contains(k)) << k;
  EXPECT_EQ(d["limits"]["supply_voltage_V"], 48.0);
  EXPECT_TRUE(d["unchecked"].empty());
  const std::string text = arm_simulation_text(r, units::DisplayUnits::parse("rpm"));
  EXPECT_NE(text.find("motor_speed_rpm"), std::string::npos) << text;
  EXPECT_NE(text.find("12000"), std::string::npos) << text;  // the rating, shown in rpm
}

// Minimum-jerk moves of 1 rad in 1 s on the trial arm: tracked, with the figures per joint; the
// reference recorded is the quintic's.
TEST(ArmDrive, MovesAreTrackedAndReported) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  ArmSimulateRequest req;
  req.moves = {"joint1=1:1", "joint3=-0.5:1"};
  req.sample_rate_hz = 1000.0;
  req.duration_s = 1.5;
  req.gravity = false;
  const ArmSimulateResult r = simulate_arm(cfg, req);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR(r.coupled.q_ref_rad(500, 0), 0.5, 1e-12);
  EXPECT_NEAR(r.coupled.q_ref_rad(500, 2), -0.25, 1e-12);
  EXPECT_EQ(r.joints[0].tracking.move_rad, 1.0);
  EXPECT_LT(r.joints[0].tracking.end_error_pct, 5.0);
  EXPECT_GT(r.joints[0].tracking.max_error_rad, 0.0);
  EXPECT_TRUE(std::isnan(r.joints[1].tracking.max_error_pct));  // held, no move
  const io::Json j = arm_simulation_json(r);
  EXPECT_EQ(j["joints"][0]["reference"]["profile"], "minimum-jerk");
  EXPECT_EQ(j["joints"][0]["reference"]["duration_s"], 1.0);
  EXPECT_TRUE(j["joints"][0]["tracking"].contains("end_error_pct"));
  EXPECT_NE(arm_simulation_text(r).find("tracking"), std::string::npos);
  req.profile = "trapezoid";
  const ArmSimulateResult t = simulate_arm(cfg, req);
  EXPECT_NEAR(t.coupled.q_ref_rad(500, 0), 0.5, 1e-12);  // symmetric: half way at T/2 too
  EXPECT_NEAR(t.coupled.q_ref_rad(250, 0), 0.5 * 4.5 * 0.25 * 0.25, 1e-12);  // a = 1.5 / (T/3) on the first ramp
}

TEST(ArmDrive, TrajectoryFileIsTheReferenceAndItsErrorsNameTheLine) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  ArmSimulateRequest req;
  req.trajectory = write_file("traj_ok.csv", "time_s,joint2_position_rad\n0,0\n0.5,0.2\n1,0.4\n");
  req.duration_s = 1.0;
  req.sample_rate_hz = 1000.0;
  req.gravity = false;
  const ArmSimulateResult r = simulate_arm(cfg, req);
  EXPECT_NEAR(r.coupled.q_ref_rad(500, 1), 0.2, 1e-12);
  EXPECT_NEAR(r.coupled.q_ref_rad(250, 1), 0.1, 1e-12);  // a line stays a line
  EXPECT_EQ(r.coupled.q_ref_rad(500, 0), 0.0);           // joints not named are held
  const auto error_of = [&](const std::string& name, const std::string& text) {
    ArmSimulateRequest bad = req;
    bad.trajectory = write_file(name, text);
    try {
      simulate_arm(cfg, bad);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e = error_of("traj_back.csv", "time_s,joint2_position_rad\n0,0\n0.5,0.2\n0.4,0.4\n");
  EXPECT_NE(e.find("traj_back.csv:4"), std::string::npos) << e;
  EXPECT_NE(e.find("does not increase"), std::string::npos) << e;
  e = error_of("traj_name.csv", "time_s,jiont2_position_rad\n0,0\n1,0.4\n");
  EXPECT_NE(e.find("traj_name.csv:1"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'joint2_position_rad'"), std::string::npos) << e;
  e = error_of("traj_time.csv", "t,joint2_position_rad\n0,0\n1,0.4\n");
  EXPECT_NE(e.find("no 'time_s' column"), std::string::npos) << e;
  ArmSimulateRequest both = req;
  both.moves = {"joint1=1:1"};
  try {
    simulate_arm(cfg, both);
    ADD_FAILURE() << "a trajectory with --move was accepted";
  } catch (const InputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("without --step/--move"), std::string::npos) << ex.what();
  }
}

// A task outside joint2's range [-1.91986, 1.91986] rad: one warning, the same text in --simulate,
// --gear-range and design (pipeline::reference_out_of_range); a trajectory that leaves the range
// and comes back is named at the knot where it is outside.
TEST(ArmDrive, TaskOutsideARangeIsOneWarningForEveryCommand) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  ArmTaskRequest task;
  task.moves = {"joint2=5:1"};
  const std::vector<std::string> w = task_out_of_range(cfg, task);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "joint 'joint2': the reference q_ref = 5 rad is outside its range [-1.91986, 1.91986] rad");
  DriveDesignRequest req;
  req.task = task;
  req.holding = "task";
  const DriveDesignResult g = drive_gear_intervals(cfg, req);
  EXPECT_NE(std::find(g.warnings.begin(), g.warnings.end(), w[0]), g.warnings.end());
  ArmTaskRequest out_and_back;
  out_and_back.trajectory = write_file("traj_out.csv", "time_s,joint2_position_rad\n0,0\n0.5,2.5\n1,0\n");
  const std::vector<std::string> t = task_out_of_range(cfg, out_and_back);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], "joint 'joint2': the reference reaches q = 2.5 rad at t = 0.5 s, outside its range [-1.91986, 1.91986] rad");
  task.moves = {"joint2=1:1"};
  EXPECT_TRUE(task_out_of_range(cfg, task).empty());
}

// The task no ratio can do: 1 rad in 0.1 s on the shoulder with the RE 40 and 48 V / 10 A.
TEST(ArmDrive, GearRangeOfATaskNoRatioCanDoNamesTheLimit) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  DriveDesignRequest req;
  req.task.moves = {"joint2=1:0.1"};
  req.holding = "task";
  const DriveDesignResult r = drive_gear_intervals(cfg, req);
  EXPECT_FALSE(r.feasible());
  const auto& g = r.joints[1].interval;
  EXPECT_FALSE(g.feasible);
  EXPECT_NE(g.message.find("peak_current"), std::string::npos) << g.message;
  const io::Json j = drive_design_json(r);
  EXPECT_EQ(j["feasible"], false);
  EXPECT_FALSE(j["joints"][1]["violations"].empty());
  EXPECT_TRUE(j["joints"][1]["gear_ratio_min"].is_null());
}

TEST(ArmDrive, GearRangeOfTheTrialMovesContainsTheConfigRatios) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  DriveDesignRequest req;
  req.task.moves = {"joint1=1:1", "joint2=1:1", "joint3=1:1"};
  req.task.q0_rad = {0.0, 0.0, 0.0};
  const DriveDesignResult r = drive_gear_intervals(cfg, req);
  std::cout << drive_design_text(r);
  for (const auto& d : r.joints) {
    ASSERT_TRUE(d.interval.feasible) << d.name << ": " << d.interval.message;
    EXPECT_LE(d.interval.n_min, d.config_gear_ratio) << d.name;
    EXPECT_GE(d.interval.n_max, d.config_gear_ratio) << d.name;
    EXPECT_LE(d.at_config.holding_current_A, 3.0) << d.name;
  }
}

// A design's ratios checked against the drive: the n = 44 shoulder cannot hold the arm.
TEST(ArmDrive, DesignDriveCheckNamesARatioOutsideTheRange) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  DriveDesignRequest req;
  req.task.moves = {"joint1=1:1", "joint2=1:1", "joint3=1:1"};
  const DesignDriveCheck ok = design_drive_check(cfg, req, {{0, 120.0}, {1, 300.0}, {2, 120.0}});
  EXPECT_TRUE(ok.ok()) << ok.errors.front();
  EXPECT_EQ(ok.drive[1]["inside"], true);
  EXPECT_EQ(ok.drive[1]["gear_ratio"], 300.0);
  EXPECT_EQ(ok.drive[1]["binding_min"], "holding_current");
  const DesignDriveCheck low = design_drive_check(cfg, req, {{1, 44.0}});
  ASSERT_EQ(low.errors.size(), 1u);
  EXPECT_NE(low.errors[0].find("joint joint2: n = 44 is below the drive's range"), std::string::npos) << low.errors[0];
  EXPECT_NE(low.errors[0].find("holding_current"), std::string::npos) << low.errors[0];
  // The holding current at n = 44 is the "13 A needed against 3 A continuous".
  EXPECT_NEAR(low.drive[0]["holding_current_A"].get<double>(), 13.3, 0.5);
  EXPECT_EQ(low.drive[0]["inside"], false);
}

// The certificate's run (issue 22 item 6) at the config's own design: the shoulder's P loop ends
// 1.5 % of the move below its reference under gravity (a P loop always sags), so it is not
// certified at the default 1 % and is at 2 %; a ratio outside the drive's range is not either.
TEST(ArmDrive, DesignCertificateSimulatesTheTaskAtTheDesign) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  DriveDesignRequest drive;
  drive.task.moves = {"joint1=1:1", "joint2=1:1", "joint3=1:1"};
  DesignRun run;
  for (size_t j = 0; j < 3; ++j) {
    JointDesign d;
    d.joint_index = j;
    d.problem.name = cfg.arm.motors[j].name;
    d.summary.status = design::DesignStatus::Converged;
    d.summary.joint = cfg.arm.motors[j];
    run.joints.push_back(d);
  }
  io::Json joints = io::Json::array({io::Json::object(), io::Json::object(), io::Json::object()});
  std::string text;
  const auto c1 = design_drive_certificate(cfg, drive, 1.0, 1000.0, run, &joints, &text);
  EXPECT_FALSE(c1.certified);
  EXPECT_EQ(joints[0]["certified"], true);
  EXPECT_EQ(joints[1]["certified"], false);
  const double end_pct = joints[1]["drive"]["simulated"]["end_error_pct"].get<double>();
  EXPECT_GT(end_pct, 1.0);
  EXPECT_LT(end_pct, 2.0);
  EXPECT_EQ(joints[1]["drive"]["simulated"]["within_ratings"], true);
  EXPECT_LE(joints[1]["drive"]["simulated"]["peak_voltage_V"].get<double>(), 48.0 + 1e-9);
  ASSERT_EQ(c1.errors.size(), 1u);
  EXPECT_NE(c1.errors[0].find("joint joint2: the simulated task ends"), std::string::npos) << c1.errors[0];
  const auto c2 = design_drive_certificate(cfg, drive, 2.0, 1000.0, run, &joints, &text);
  EXPECT_TRUE(c2.certified) << (c2.errors.empty() ? "" : c2.errors.front());
  run.joints[1].summary.joint.gear_ratio = 44.0;  // the shoulder
  const auto c3 = design_drive_certificate(cfg, drive, 2.0, 1000.0, run, &joints, &text);
  EXPECT_FALSE(c3.certified);
  EXPECT_EQ(joints[1]["drive"]["inside"], false);
}

}  // namespace
}  // namespace jointdyn::pipeline
