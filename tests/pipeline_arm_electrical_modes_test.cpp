// tests/pipeline_arm_electrical_modes_test.cpp: the sampled loop's integration with the electrical
// fast modes taken out (analysis/arm_simulation_modes.hpp, the default) against the reference,
// dopri5 on the state itself (ArmSimulationOptions::electrical_modes = false), on the issue-22
// trial (PUMA 560 links 1-3, RE 40 motors, 48 V / 10 A amplifiers, 1 kHz): the PID task of the
// README with gravity+task feed-forward, and 1 rad steps under P loops that saturate the supply and
// the current limiter. Both runs at the default tolerance (1e-8); the figures agree to 1e-6 relative
// (measured: about 4e-9 on the PID task).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "analysis/arm_simulation.hpp"
#include "io/config/arm_config.hpp"
#include "model/arm_dynamics.hpp"

namespace jointdyn::analysis {
namespace {

struct Trial {
  io::ArmConfig cfg;
  std::vector<JointServo> drives;
};

Trial trial(const std::string& file) {
  Trial t{io::load_arm_config(std::string(JOINTDYN_SOURCE_DIR) + "/configs/" + file), {}};
  for (size_t j = 0; j < t.cfg.arm.motors.size(); ++j) {
    JointServo d;
    d.motor = t.cfg.arm.motors[j];
    d.loop_gain_V_per_rad = d.motor.loop_gain_V_per_rad;
    d.drive = t.cfg.drives[j];
    t.drives.push_back(d);
  }
  return t;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// The figures the design's task check judges, per joint: the fast-modes run against the reference.
void expect_same_figures(const Trial& t, const ArmReference& ref, ArmSimulationOptions o, double tol_rel) {
  const model::ArmDynamics arm(t.cfg.arm);
  ArmStart s;
  s.q_rad = Eigen::VectorXd::Zero(3);
  o.electrical_modes = false;
  const ArmTrajectory a = simulate_coupled(arm, t.drives, s, ref, o);
  o.electrical_modes = true;
  const ArmTrajectory b = simulate_coupled(arm, t.drives, s, ref, o);
  ASSERT_EQ(a.status, OdeStatus::Ok);
  ASSERT_EQ(b.status, OdeStatus::Ok);
  ASSERT_EQ(a.samples(), b.samples());
  for (int j = 0; j < 3; ++j) {
    const DriveFigures fa = drive_figures(a, j, t.drives[j].motor.gear_ratio, t.drives[j].drive);
    const DriveFigures fb = drive_figures(b, j, t.drives[j].motor.gear_ratio, t.drives[j].drive);
    EXPECT_LT(rel(fb.peak_current_A, fa.peak_current_A), tol_rel) << "joint " << j;
    EXPECT_LT(rel(fb.rms_current_A, fa.rms_current_A), tol_rel) << "joint " << j;
    EXPECT_LT(rel(fb.peak_voltage_V, fa.peak_voltage_V), tol_rel) << "joint " << j;
    EXPECT_EQ(fb.saturated_fraction, fa.saturated_fraction) << "joint " << j;
    const TrackingFigures ta = tracking_figures(a, j, ref.joints[static_cast<size_t>(j)]);
    const TrackingFigures tb = tracking_figures(b, j, ref.joints[static_cast<size_t>(j)]);
    // The end error is small (a settled loop): agreement relative to it, or to 1e-6 of the move.
    EXPECT_LT(std::abs(tb.end_error_rad - ta.end_error_rad), tol_rel * std::max(ta.end_error_rad, 1e-2)) << "joint " << j;
  }
  EXPECT_LT((a.q_rad - b.q_rad).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((a.i_A - b.i_A).cwiseAbs().maxCoeff(), 1e-4 * a.i_A.cwiseAbs().maxCoeff());
  EXPECT_LE(b.steps, a.steps) << "never more steps than the reference";
  std::cout << "steps: reference " << a.steps << " (+" << a.rejected << " rejected), modes " << b.steps << " (+" << b.rejected << ")\n";
}

TEST(ArmElectricalModes, PidTaskWithFeedForwardAgreesWithTheReference) {
  const Trial t = trial("puma560_re40_pid.yaml");
  ArmReference ref;
  for (int j = 0; j < 3; ++j) ref.joints.push_back(minimum_jerk_profile(0.0, 1.0, 1.0));
  ArmSimulationOptions o;
  o.duration_s = 1.5;
  o.sample_rate_hz = 1000.0;
  o.feedforward = Feedforward::GravityTask;
  expect_same_figures(t, ref, o, 1e-6);
}

TEST(ArmElectricalModes, SaturatedStepsAgreeWithTheReference) {
  const Trial t = trial("puma560_re40.yaml");  // P, Kp = 100 V/rad: a 1 rad step asks 100 V, > 48 V and > 10 A
  ArmReference ref;
  for (int j = 0; j < 3; ++j) ref.joints.push_back(step_profile(0.0, 1.0));
  ArmSimulationOptions o;
  o.duration_s = 0.5;
  o.sample_rate_hz = 1000.0;
  expect_same_figures(t, ref, o, 1e-6);
}

}  // namespace
}  // namespace jointdyn::analysis
