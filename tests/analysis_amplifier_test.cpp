// tests/analysis_amplifier_test.cpp: the amplifier in the coupled simulation (supply clamp and
// ideal current limiter, analysis/arm_simulation.hpp), the reference profiles
// (analysis/reference.hpp) against their closed forms, and the drive and tracking figures.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/arm_simulation.hpp"
#include "one_link_servo.hpp"
#include "analysis/reference.hpp"

namespace jointdyn::analysis {
namespace {

// The issue's maxon RE 40 class motor with a 48 V / 10 A amplifier at gear ratio n.
JointServo re40(double n, double Kp, bool limited) {
  JointServo d;
  d.motor.name = "joint";
  d.motor.motor_inertia_kg_m2 = 1.42e-5;
  d.motor.resistance_ohm = 1.16;
  d.motor.inductance_H = 0.33e-3;
  d.motor.torque_constant_Nm_per_A = d.motor.back_emf_V_s_per_rad = 0.0603;
  d.motor.gear_ratio = n;
  d.loop_gain_V_per_rad = Kp;
  if (limited) {
    d.drive.supply_voltage_V = 48.0;
    d.drive.peak_current_A = 10.0;
    d.drive.continuous_current_A = 3.0;
    d.drive.max_motor_speed_rad_s = 1256.6;
  }
  return d;
}

TEST(Amplifier, AppliedVoltageClampsAndLimits) {
  model::DriveLimits lim;
  lim.supply_voltage_V = 48.0;
  lim.peak_current_A = 10.0;
  const double R = 1.16, Kb = 6.03;
  EXPECT_DOUBLE_EQ(applied_voltage(125.0, 0.0, 0.0, R, Kb, lim), 48.0);    // supply
  EXPECT_DOUBLE_EQ(applied_voltage(-125.0, 0.0, 0.0, R, Kb, lim), -48.0);
  EXPECT_DOUBLE_EQ(applied_voltage(20.0, 5.0, 1.0, R, Kb, lim), 20.0);     // inside both
  // At the limit and pushing on: the voltage of di/dt = 0, R i + Kb q'.
  EXPECT_DOUBLE_EQ(applied_voltage(125.0, 10.0, 2.0, R, Kb, lim), R * 10.0 + Kb * 2.0);
  EXPECT_DOUBLE_EQ(applied_voltage(-125.0, -10.0, -2.0, R, Kb, lim), -(R * 10.0 + Kb * 2.0));
  // At the limit but the voltage lowers |i|: untouched.
  EXPECT_DOUBLE_EQ(applied_voltage(0.0, 10.0, 2.0, R, Kb, lim), 0.0);
  // The hold voltage beyond the supply (fast backwards): the supply wins, and di/dt < 0.
  EXPECT_DOUBLE_EQ(applied_voltage(48.0, 10.0, -20.0, R, Kb, lim), std::max(R * 10.0 - Kb * 20.0, -48.0));
  // No limits given: the command passes.
  EXPECT_DOUBLE_EQ(applied_voltage(125.0, 50.0, 0.0, R, Kb, model::DriveLimits{}), 125.0);
}

// The issue's acceptance test: a step that asks for 125 V stays within the 48 V supply to 1e-9
// and within the 10 A limit, which it reaches and holds; without the amplifier it takes 125 V and
// far more current (the test can fail).
TEST(Amplifier, StepAskingFor125VStaysWithinSupplyAndCurrentLimit) {
  const test::OneLink arm(2.0, 0.0);
  ArmStart s;
  s.q_rad = Eigen::VectorXd::Zero(1);
  for (const double rate : {0.0, 1000.0}) {
    ArmSimulationOptions o;
    o.duration_s = 0.3;
    o.sample_rate_hz = rate;
    o.output_dt_s = 1e-4;
    const ArmTrajectory tr = simulate_coupled(arm, {re40(100.0, 250.0, true)}, s, Eigen::VectorXd::Constant(1, 0.5), o);
    ASSERT_EQ(tr.status, OdeStatus::Ok) << rate;
    const DriveFigures f = drive_figures(tr, 0, 100.0, re40(100.0, 250.0, true).drive);
    EXPECT_NEAR(f.peak_command_V, 125.0, 1e-9) << rate;
    EXPECT_LE(f.peak_voltage_V, 48.0 + 1e-9) << rate;
    EXPECT_LE(f.peak_current_A, 10.0 + 1e-9) << rate;
    EXPECT_NEAR(f.peak_current_A, 10.0, 1e-6) << rate;  // reached: the limiter acted
    EXPECT_GT(f.saturated_fraction, 0.05) << rate;
    EXPECT_NEAR(f.first_saturated_s, 0.0, 1e-12) << rate;
    // While held at the limit the current stays there (di/dt = 0): count instants at 10 A.
    int held = 0;
    for (Eigen::Index k = 0; k < tr.i_A.rows(); ++k) held += std::abs(tr.i_A(k, 0) - 10.0) < 1e-6;
    EXPECT_GT(held, 5) << rate;
    const ArmTrajectory free = simulate_coupled(arm, {re40(100.0, 250.0, false)}, s, Eigen::VectorXd::Constant(1, 0.5), o);
    const DriveFigures ff = drive_figures(free, 0, 100.0, model::DriveLimits{});
    EXPECT_NEAR(ff.peak_voltage_V, 125.0, 1e-9) << rate;
    EXPECT_GT(ff.peak_current_A, 50.0) << rate;
    EXPECT_EQ(ff.saturated_fraction, 0.0) << rate;
  }
}

TEST(Amplifier, BadDriveLimitsAreNamed) {
  JointServo d = re40(100.0, 1.0, true);
  d.drive.supply_voltage_V = -48.0;
  const auto issues = validate_servos({d});
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].find("supply_voltage_V = -48"), std::string::npos) << issues[0];
  EXPECT_TRUE(validate_servos({re40(100.0, 1.0, false)}).empty());
}

TEST(Reference, MinimumJerkClosedForm) {
  const JointProfile p = minimum_jerk_profile(0.2, 1.5, 2.0);
  const ReferencePoint mid = p.at(1.0);
  EXPECT_NEAR(mid.q_rad, 0.2 + 0.75, 1e-15);
  EXPECT_NEAR(mid.qd_rad_s, 1.875 * 1.5 / 2.0, 1e-14);
  EXPECT_NEAR(mid.qdd_rad_s2, 0.0, 1e-13);
  const double s_star = (3.0 - std::sqrt(3.0)) / 6.0;
  EXPECT_NEAR(p.at(2.0 * s_star).qdd_rad_s2, 10.0 / std::sqrt(3.0) * 1.5 / 4.0, 1e-13);
  EXPECT_EQ(p.at(-1.0).q_rad, 0.2);
  EXPECT_NEAR(p.at(2.0).q_rad, 1.7, 1e-15);
  EXPECT_EQ(p.at(5.0).qd_rad_s, 0.0);
  // Derivatives agree with central differences of the position.
  for (double t : {0.1, 0.7, 1.3, 1.9}) {
    const double h = 1e-5;
    EXPECT_NEAR(p.at(t).qd_rad_s, (p.at(t + h).q_rad - p.at(t - h).q_rad) / (2 * h), 1e-8) << t;
    EXPECT_NEAR(p.at(t).qdd_rad_s2, (p.at(t + h).qd_rad_s - p.at(t - h).qd_rad_s) / (2 * h), 1e-7) << t;
  }
}

TEST(Reference, TrapezoidClosedForm) {
  const JointProfile p = trapezoid_profile(0.0, 1.0, 3.0);  // ramps of 1 s, cruise 0.5 rad/s
  EXPECT_NEAR(p.at(1.5).qd_rad_s, 1.5 / 3.0, 1e-15);
  EXPECT_NEAR(p.at(0.5).qdd_rad_s2, 0.5, 1e-15);
  EXPECT_NEAR(p.at(2.5).qdd_rad_s2, -0.5, 1e-15);
  EXPECT_NEAR(p.at(1.0).q_rad, 0.25, 1e-15);
  EXPECT_NEAR(p.at(2.0).q_rad, 0.75, 1e-15);
  EXPECT_NEAR(p.at(3.0).q_rad, 1.0, 1e-15);
}

TEST(Reference, TableSplineInterpolatesAndIsExactOnLines) {
  const JointProfile line = table_profile({0.0, 0.3, 1.0, 1.2}, {1.0, 1.6, 3.0, 3.4});  // q = 1 + 2 t
  for (double t : {0.1, 0.5, 1.1}) {
    EXPECT_NEAR(line.at(t).q_rad, 1.0 + 2.0 * t, 1e-14) << t;
    EXPECT_NEAR(line.at(t).qd_rad_s, 2.0, 1e-13) << t;
    EXPECT_NEAR(line.at(t).qdd_rad_s2, 0.0, 1e-12) << t;
  }
  const JointProfile p = table_profile({0.0, 0.5, 1.0, 2.0}, {0.0, 0.4, -0.2, 0.3});
  EXPECT_NEAR(p.at(0.5).q_rad, 0.4, 1e-15);
  EXPECT_NEAR(p.at(1.0).q_rad, -0.2, 1e-15);
  EXPECT_EQ(p.at(3.0).q_rad, 0.3);   // held after the end
  EXPECT_EQ(p.at(3.0).qd_rad_s, 0.0);
  EXPECT_NEAR(p.move_size_rad(), 0.6, 1e-15);  // peak to peak, 0.4 - (-0.2): what tracking % are of
  // q' continuous at a knot.
  EXPECT_NEAR(p.at(1.0 - 1e-9).qd_rad_s, p.at(1.0 + 1e-9).qd_rad_s, 1e-6);
}

// Tracking a move with a stiff loop on one link: the coupled run follows the quintic; its end
// error is small and the figures are in % of the move.
TEST(Reference, CoupledRunTracksAMinimumJerkMove) {
  const test::OneLink arm(0.5);
  ArmStart s;
  s.q_rad = Eigen::VectorXd::Zero(1);
  ArmReference ref;
  ref.joints.push_back(minimum_jerk_profile(0.0, 1.0, 1.0));
  ArmSimulationOptions o;
  o.duration_s = 1.5;
  o.sample_rate_hz = 1000.0;
  const ArmTrajectory tr = simulate_coupled(arm, {re40(50.0, 200.0, false)}, s, ref, o);
  ASSERT_EQ(tr.status, OdeStatus::Ok);
  EXPECT_NEAR(tr.q_ref_rad(500, 0), 0.5, 1e-12);  // the recorded reference is the profile's
  const TrackingFigures f = tracking_figures(tr, 0, ref.joints[0]);
  EXPECT_EQ(f.move_rad, 1.0);
  EXPECT_GT(f.max_error_rad, 1e-3);  // a P loop lags a moving reference
  EXPECT_LT(f.max_error_pct, 20.0);
  EXPECT_LT(f.end_error_pct, 0.5);
  EXPECT_NEAR(f.end_error_pct, 100.0 * f.end_error_rad, 1e-12);
  // The independent prediction follows the same reference.
  const ArmTrajectory ind = predict_independent(arm, {re40(50.0, 200.0, false)}, s, ref, o);
  EXPECT_NEAR(ind.q_ref_rad(500, 0), 0.5, 1e-12);
  EXPECT_LT(std::abs(ind.q_rad(1500, 0) - 1.0), 0.01);
}

// drive_figures on a hand-made record: i = 2 A for the first half of a 1 s run, 0 after.
TEST(DriveFigures, RmsBudgetAndSpeedTimes) {
  ArmTrajectory tr;
  const int N = 1001;
  for (int k = 0; k < N; ++k) tr.t_s.push_back(k * 1e-3);
  tr.i_A = Eigen::MatrixXd::Zero(N, 1);
  tr.i_A.topRows(501).setConstant(2.0);
  tr.qd_rad_s = Eigen::MatrixXd::Zero(N, 1);
  tr.qd_rad_s(300, 0) = 20.0;
  tr.V_V = tr.V_command_V = Eigen::MatrixXd::Zero(N, 1);
  tr.V_command_V(10, 0) = 60.0;
  tr.V_V(10, 0) = 48.0;
  model::DriveLimits lim;
  lim.continuous_current_A = 1.0;      // budget 1 A^2 s: spent at t = 0.25 s (4 A^2 t)
  lim.max_motor_speed_rad_s = 1000.0;  // 100 x 20 = 2000 rad/s at t = 0.3 s
  const DriveFigures f = drive_figures(tr, 0, 100.0, lim);
  EXPECT_NEAR(f.rms_current_A, std::sqrt(4.0 * (0.5 + 0.0005)), 1e-12);  // trapezoid: half a step at 0.5 s
  EXPECT_NEAR(f.rms_budget_spent_s, 0.251, 1e-12);                        // first instant past 1 A^2 s
  EXPECT_NEAR(f.speed_exceeded_s, 0.3, 1e-12);
  EXPECT_EQ(f.peak_motor_speed_rad_s, 2000.0);
  EXPECT_EQ(f.peak_voltage_V, 48.0);
  EXPECT_EQ(f.peak_command_V, 60.0);
  EXPECT_NEAR(f.saturated_fraction, 1.0 / N, 1e-15);
  EXPECT_NEAR(f.first_saturated_s, 0.01, 1e-15);
}

}  // namespace
}  // namespace jointdyn::analysis
