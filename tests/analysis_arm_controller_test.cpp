// tests/analysis_arm_controller_test.cpp: the controllers in the coupled arm simulation
// (analysis/arm_simulation.hpp, control_voltage) on a one-link arm under gravity: the P loop
// sags by the closed form e = R g(q) / (n Kt Kp); a PID's integral removes the sag (end error ->
// 0), continuous and sampled; gravity feed-forward with P removes it too; and without gravity a PD
// or PID coupled run equals the exact independent prediction of the same linear loop.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/arm_simulation.hpp"
#include "one_link_servo.hpp"
#include "analysis/loop_spec.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::analysis {
namespace {
// The shared shoulder drive and start (tests/one_link_servo.hpp), by this file's names.
const auto& drive = jointdyn::test::puma_like_shoulder;
const auto& at = jointdyn::test::at_rest;

// One link of mass m, centre of mass lc from the joint, inertia I about it; gravity
// g(q) = m g lc cos q (horizontal at q = 0, where the load is largest) or none.
class Pendulum : public model::RigidBodyDynamics {
 public:
  Pendulum(double m, double lc, double I, bool gravity) : m_(m), lc_(lc), I_(I), on_(gravity) {}
  int dof() const override { return 1; }
  void mass_matrix(const Eigen::VectorXd&, Eigen::MatrixXd& M) const override { M = Eigen::MatrixXd::Constant(1, 1, I_); }
  void coriolis(const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& c) const override { c = Eigen::VectorXd::Zero(1); }
  void gravity(const Eigen::VectorXd& q, Eigen::VectorXd& g) const override {
    g = Eigen::VectorXd::Constant(1, on_ ? m_ * 9.81 * lc_ * std::cos(q[0]) : 0.0);
  }
  double torque(double q) const { return on_ ? m_ * 9.81 * lc_ * std::cos(q) : 0.0; }

 private:
  double m_, lc_, I_;
  bool on_;
};



double end_error(const ArmTrajectory& tr, double q_ref) {
  return q_ref - tr.q_rad(tr.q_rad.rows() - 1, 0);
}

// The P loop's static error at the horizontal: Kp e = R m g lc cos(q_ref - e) / (n Kt), solved by
// fixed-point iteration (a contraction: the right side changes by < 1e-2 per rad).
double p_sag(const Pendulum& arm, const JointServo& d, double q_ref) {
  double e = 0.0;
  for (int k = 0; k < 100; ++k)
    e = d.motor.resistance_ohm * arm.torque(q_ref - e) /
        (d.motor.gear_ratio * d.motor.torque_constant_Nm_per_A * d.loop_gain_V_per_rad);
  return e;
}

TEST(ArmController, PSagsByTheClosedFormAndPidRemovesIt) {
  const Pendulum arm(2.0, 0.3, 0.18, true);
  const double q_ref = 0.0;
  ArmSimulationOptions o;
  o.duration_s = 3.0;
  o.output_dt_s = 1e-2;
  const JointServo p = drive(model::ControllerKind::P, 100.0, 0.0, 0.0, 0.0);
  const ArmTrajectory tp = simulate_coupled(arm, {p}, at(q_ref), Eigen::VectorXd::Constant(1, q_ref), o);
  ASSERT_EQ(tp.status, OdeStatus::Ok);
  const double sag = p_sag(arm, p, q_ref);
  EXPECT_NEAR(sag, 0.01084, 1e-4);  // R m g lc / (n Kt Kp) = 2.1 * 5.886 / 1140
  EXPECT_NEAR(end_error(tp, q_ref), sag, 1e-6 * sag);
  // PID: Ki = 500 V/(rad s) puts the slowest closed-loop pole near -5 /s; after 3 s the integral
  // has taken the whole gravity load (the error is below 1e-4 of the P sag).
  const JointServo pid = drive(model::ControllerKind::PID, 100.0, 0.5, 500.0, 2e-3);
  for (double rate : {0.0, 1000.0}) {
    o.sample_rate_hz = rate;
    const ArmTrajectory t = simulate_coupled(arm, {pid}, at(q_ref), Eigen::VectorXd::Constant(1, q_ref), o);
    ASSERT_EQ(t.status, OdeStatus::Ok) << "rate " << rate;
    EXPECT_LT(std::abs(end_error(t, q_ref)), 1e-4 * sag) << "rate " << rate;
    // The integral is then the holding voltage R g / (n Kt): V at the end = 2.1 * 5.886 / 11.4.
    EXPECT_NEAR(t.V_V(t.V_V.rows() - 1, 0), 2.1 * arm.torque(q_ref) / 11.4, 1e-3) << "rate " << rate;
  }
}

TEST(ArmController, GravityFeedForwardWithPRemovesTheSag) {
  const Pendulum arm(2.0, 0.3, 0.18, true);
  const double q_ref = 0.3;  // stepped from the horizontal
  ArmSimulationOptions o;
  o.duration_s = 3.0;  // the P loop's slow pole is near -8.9 /s: settled to 1e-9 by then
  o.output_dt_s = 1e-2;
  o.feedforward = Feedforward::Gravity;
  const JointServo p = drive(model::ControllerKind::P, 100.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(feedforward_voltage(p.motor, arm.torque(q_ref), 0.0), 2.1 * arm.torque(q_ref) / 11.4, 1e-12);
  for (double rate : {0.0, 1000.0}) {
    o.sample_rate_hz = rate;
    const ArmTrajectory t = simulate_coupled(arm, {p}, at(0.0), Eigen::VectorXd::Constant(1, q_ref), o);
    ASSERT_EQ(t.status, OdeStatus::Ok);
    EXPECT_LT(std::abs(end_error(t, q_ref)), 1e-6) << "rate " << rate;  // P alone sags by ~0.0104 rad
  }
  o.feedforward = Feedforward::None;
  const ArmTrajectory t = simulate_coupled(arm, {p}, at(0.0), Eigen::VectorXd::Constant(1, q_ref), o);
  EXPECT_NEAR(end_error(t, q_ref), p_sag(arm, p, q_ref), 1e-6);
}

TEST(ArmController, CoupledPdAndPidEqualTheExactLinearPrediction) {
  const Pendulum arm(2.0, 0.3, 0.18, false);  // no gravity: the loop is linear
  ArmSimulationOptions o;
  o.duration_s = 0.5;
  o.output_dt_s = 1e-3;
  o.ode.abs_tol = o.ode.rel_tol = 1e-11;
  for (const JointServo& d : {drive(model::ControllerKind::PD, 100.0, 0.5, 0.0, 2e-3),
                              drive(model::ControllerKind::PD, 100.0, 0.5, 0.0, 0.0),
                              drive(model::ControllerKind::PID, 100.0, 0.5, 500.0, 2e-3)}) {
    for (double rate : {0.0, 1000.0}) {
      o.sample_rate_hz = rate;
      const Eigen::VectorXd ref = Eigen::VectorXd::Constant(1, 0.5);
      const ArmTrajectory c = simulate_coupled(arm, {d}, at(0.0), ref, o);
      const ArmTrajectory p = predict_independent(arm, {d}, at(0.0), ref, o);
      ASSERT_EQ(c.status, OdeStatus::Ok);
      ASSERT_EQ(c.samples(), p.samples());
      const double dq = (c.q_rad - p.q_rad).cwiseAbs().maxCoeff();
      const double dV = (c.V_V - p.V_V).cwiseAbs().maxCoeff();
      EXPECT_LT(dq, 1e-7) << model::to_string(d.motor.controller) << " Tf " << d.motor.derivative_filter_s
                          << " rate " << rate;
      EXPECT_LT(dV, 1e-5 * c.V_V.cwiseAbs().maxCoeff()) << "rate " << rate;
      EXPECT_GT(c.q_rad(c.q_rad.rows() - 1, 0), 0.45);  // the step is taken
    }
  }
}

// The sampled simulation runs the difference equations of loop_spec.hpp's C(z): the coupled run of
// a linear one-link joint under a 1 kHz PI loop (PID with Kd = 0) equals, sample for sample, the
// step response of T(z) = L/(1 + L) with L = C(z) Gzoh(z) = analysis::open_loop of the same joint.
TEST(ArmController, SampledPidIsTheLoopSpecsDigitalLoop) {
  const Pendulum arm(2.0, 0.3, 0.18, false);
  const JointServo d = drive(model::ControllerKind::PID, 100.0, 0.0, 500.0, 0.0);
  ArmSimulationOptions o;
  o.duration_s = 0.3;
  o.sample_rate_hz = 1000.0;
  o.ode.abs_tol = o.ode.rel_tol = 1e-12;
  const double ref = 0.5;
  const ArmTrajectory c = simulate_coupled(arm, {d}, at(0.0), Eigen::VectorXd::Constant(1, ref), o);
  ASSERT_EQ(c.status, OdeStatus::Ok);
  LoopSpec spec;
  spec.joint = d.motor;
  spec.joint.link_inertia_kg_m2 = 0.18;  // the link, reflected by lump() as the arm's M does
  spec.joint.loop_gain_V_per_rad = d.loop_gain_V_per_rad;
  spec.settings.sample_rate_hz = 1000.0;
  const model::TransferFunction L = open_loop(spec);
  // T = N / (D + N) in powers of z^-1 (D monic after open_loop's normalisation, deg N < deg D).
  const Poly A = add(L.den, L.num);
  Poly B = L.num;
  B.insert(B.begin(), A.size() - B.size(), 0.0);
  const size_t n = A.size() - 1;
  std::vector<double> y(c.samples(), 0.0);
  double worst = 0.0;
  for (size_t k = 0; k < y.size(); ++k) {
    double v = 0.0;
    for (size_t i = 1; i <= n && i <= k; ++i) v += B[i] * ref - A[i] * y[k - i];
    y[k] = v / A[0];
    worst = std::max(worst, std::abs(y[k] - c.q_rad(static_cast<Eigen::Index>(k), 0)));
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_GT(y.back(), 0.4);  // the step is taken
}

TEST(ArmController, ControlVoltageUsesOnlyTheControllersTerms) {
  const ControlTerms t{0.1, 2.0, 3.0, 0.5};
  EXPECT_EQ(control_voltage(drive(model::ControllerKind::P, 10.0, 1.0, 1.0, 0.0), t), 10.0 * 0.1 + 0.5);
  EXPECT_DOUBLE_EQ(control_voltage(drive(model::ControllerKind::PD, 10.0, 1.0, 1.0, 0.0), t), 1.0 - 3.0 + 0.5);
  EXPECT_DOUBLE_EQ(control_voltage(drive(model::ControllerKind::PID, 10.0, 1.0, 1.0, 0.0), t), 1.0 - 3.0 + 2.0 + 0.5);
  for (const std::string& w : feedforward_names()) {
    Feedforward f;
    ASSERT_TRUE(parse_feedforward(w, &f));
    EXPECT_EQ(w, to_string(f));
  }
}

}  // namespace
}  // namespace jointdyn::analysis
