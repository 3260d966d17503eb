// tests/analysis_arm_controller_drive_test.cpp: the controllers (control_voltage, the controller
// states) together with the amplifier and the sampled references of analysis/arm_simulation.hpp:
// the commanded voltage of a sampled P loop on a minimum-jerk move is Kp e + the gravity+task
// feed-forward of the reference at each instant (the closed form of the header); the task
// feed-forward shrinks the tracking error; a continuous PID (a 5n state) keeps its current within the
// amplifier's peak and its voltage within the supply (its integral winds up meanwhile: no
// anti-windup); a sampled PID on a move equals the exact independent prediction sample for sample.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/arm_simulation.hpp"
#include "one_link_servo.hpp"
#include "analysis/reference.hpp"

namespace jointdyn::analysis {
namespace {
// The shared shoulder drive and start (tests/one_link_servo.hpp), by this file's names.
const auto& shoulder = jointdyn::test::puma_like_shoulder;
const auto& rest = jointdyn::test::at_rest;



ArmReference one(const JointProfile& p) {
  ArmReference r;
  r.joints.push_back(p);
  return r;
}

double max_tracking_error(const ArmTrajectory& t) { return (t.q_ref_rad - t.q_rad).cwiseAbs().maxCoeff(); }

TEST(ArmControllerDrive, SampledCommandIsKpErrorPlusTheTaskFeedForwardOfTheReference) {
  const double I = 0.18, mglc = 2.0 * 9.81 * 0.3;
  const test::OneLink arm(I, mglc, true);
  const JointServo p = shoulder(model::ControllerKind::P, 100.0, 0.0, 0.0, 0.0);
  const JointProfile move = minimum_jerk_profile(0.0, 1.0, 1.0);
  ArmSimulationOptions o;
  o.duration_s = 1.5;
  o.sample_rate_hz = 500.0;
  o.feedforward = Feedforward::GravityTask;
  const ArmTrajectory t = simulate_coupled(arm, {p}, rest(0.0), one(move), o);
  ASSERT_EQ(t.status, OdeStatus::Ok);
  // The header's V_ff: R (g(q_ref) + (M + D) q''_ref + n B q'_ref) / (n Kt) + Kb q'_ref, with
  // D = n^2 Jm, n B = n^2 Bm, Kb = n Ke (no link inertia or damping in the motor data).
  const double n = 50.0, R = 2.1, nKt = n * 0.228, Kb = n * 0.228, D = n * n * 200e-6, Bv = n * n * 1.48e-3;
  double worst = 0.0;
  for (size_t k = 0; k < t.samples(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    const ReferencePoint ref = move.at(t.t_s[k]);
    ASSERT_DOUBLE_EQ(t.q_ref_rad(r, 0), ref.q_rad);
    const double ff = R * (mglc * std::cos(ref.q_rad) + (I + D) * ref.qdd_rad_s2 + Bv * ref.qd_rad_s) / nKt + Kb * ref.qd_rad_s;
    worst = std::max(worst, std::abs(t.V_command_V(r, 0) - (100.0 * (ref.q_rad - t.q_rad(r, 0)) + ff)));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(t.V_command_V, t.V_V);  // no drive limits given: the amplifier passes the command
}

TEST(ArmControllerDrive, TaskFeedForwardShrinksTheTrackingErrorOfAMove) {
  const test::OneLink arm(0.18, 2.0 * 9.81 * 0.3, true);
  const JointServo p = shoulder(model::ControllerKind::P, 100.0, 0.0, 0.0, 0.0);
  const ArmReference ref = one(minimum_jerk_profile(0.0, 1.0, 1.0));
  ArmSimulationOptions o;
  o.duration_s = 3.0;  // 2 s after the move: the P loop's slow pole (-8.9 /s) has settled
  o.output_dt_s = 1e-3;
  double err[2];
  int i = 0;
  for (Feedforward f : {Feedforward::Gravity, Feedforward::GravityTask}) {
    o.feedforward = f;
    const ArmTrajectory t = simulate_coupled(arm, {p}, rest(0.0), ref, o);
    ASSERT_EQ(t.status, OdeStatus::Ok);
    err[i++] = max_tracking_error(t);
    EXPECT_LT(std::abs(t.q_ref_rad(t.q_rad.rows() - 1, 0) - t.q_rad(t.q_rad.rows() - 1, 0)), 1e-6)
        << to_string(f);  // gravity held: no sag at the end
  }
  // Gravity only: the P loop lags the move (0.21 rad, 21 % of it); the task terms leave what the
  // feed-forward does not model (the inductance's L i', below 1e-4 rad).
  EXPECT_GT(err[0], 1e-2);
  EXPECT_LT(err[1], 1e-3 * err[0]);  // 0.21 rad against 8.7e-5 rad
}

TEST(ArmControllerDrive, ContinuousPidStaysWithinTheAmplifiersLimits) {
  const test::OneLink arm(0.18, 0.0, true);
  // A PID with a filtered derivative: the continuous state is [q, q', i, I, r] (5 per joint).
  JointServo d = shoulder(model::ControllerKind::PID, 100.0, 0.5, 50.0, 2e-3);
  d.drive.supply_voltage_V = 24.0;
  d.drive.peak_current_A = 3.0;
  ArmSimulationOptions o;
  o.duration_s = 1.0;
  o.output_dt_s = 1e-3;
  const ArmTrajectory t = simulate_coupled(arm, {d}, rest(0.0), Eigen::VectorXd::Constant(1, 0.5), o);
  ASSERT_EQ(t.status, OdeStatus::Ok);
  // The step commands 50 V (20 A into 2.1 ohm at rest): the supply and the limiter both act.
  EXPECT_GT(t.V_command_V.cwiseAbs().maxCoeff(), 24.0);
  EXPECT_LE(t.V_V.cwiseAbs().maxCoeff(), 24.0);
  EXPECT_LE(t.i_A.cwiseAbs().maxCoeff(), 3.0 * (1.0 + 1e-12));
  EXPECT_GT(t.i_A.cwiseAbs().maxCoeff(), 3.0 * (1.0 - 1e-6));  // it reaches the limit
  const DriveFigures f = drive_figures(t, 0, 50.0, d.drive);
  EXPECT_GT(f.saturated_fraction, 0.0);
  // The step is taken. With the default anti-windup (conditional integration) the limited run
  // overshoots less than the same PID without limits (2.3 % against 4.9 % of the step here: the
  // held integral and the slower, limited rise); without it the integral winds up while the
  // amplifier limits and the limited run overshoots more (7.0 %).
  JointServo unlimited = d;
  unlimited.drive = model::DriveLimits();
  const ArmTrajectory u = simulate_coupled(arm, {unlimited}, rest(0.0), Eigen::VectorXd::Constant(1, 0.5), o);
  ASSERT_EQ(u.status, OdeStatus::Ok);
  EXPECT_NEAR(t.q_rad(t.q_rad.rows() - 1, 0), 0.5, 0.05);
  EXPECT_LT(t.q_rad.maxCoeff(), u.q_rad.maxCoeff() - 0.005);
  o.anti_windup = false;
  const ArmTrajectory w = simulate_coupled(arm, {d}, rest(0.0), Eigen::VectorXd::Constant(1, 0.5), o);
  ASSERT_EQ(w.status, OdeStatus::Ok);
  EXPECT_GT(w.q_rad.maxCoeff(), u.q_rad.maxCoeff() + 0.005);
}

TEST(ArmControllerDrive, SampledPidOnAMoveEqualsTheExactPrediction) {
  const test::OneLink arm(0.18, 0.0, true);  // no gravity: the loop is linear
  const JointServo d = shoulder(model::ControllerKind::PID, 100.0, 0.5, 500.0, 2e-3);
  const ArmReference ref = one(trapezoid_profile(0.0, 0.5, 0.4));
  ArmSimulationOptions o;
  o.duration_s = 0.6;
  o.sample_rate_hz = 1000.0;
  o.ode.abs_tol = o.ode.rel_tol = 1e-11;
  const ArmTrajectory c = simulate_coupled(arm, {d}, rest(0.0), ref, o);
  const ArmTrajectory p = predict_independent(arm, {d}, rest(0.0), ref, o);
  ASSERT_EQ(c.status, OdeStatus::Ok);
  ASSERT_EQ(c.samples(), p.samples());
  EXPECT_LT((c.q_rad - p.q_rad).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_EQ(c.q_ref_rad, p.q_ref_rad);
  EXPECT_GT(c.q_rad(c.q_rad.rows() - 1, 0), 0.45);
}

}  // namespace
}  // namespace jointdyn::analysis
