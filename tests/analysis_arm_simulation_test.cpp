// tests/analysis_arm_simulation_test.cpp: the coupled arm simulation (analysis/arm_simulation.hpp)
// against closed forms: energy of the unpowered frictionless two-link arm, one link under the loop
// equal to the exact single-joint ZOH simulation, Coulomb stopping distance, step figures of
// known responses, and the independent-joint prediction converging as the gear ratio grows.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "analysis/arm_simulation.hpp"
#include "analysis/simulate.hpp"
#include "one_link_servo.hpp"
#include "two_link_closed_form.hpp"

namespace jointdyn::analysis {
namespace {

// A PUMA-like motor (Jm = 200e-6 kg m^2, the issue's electrical data) at gear ratio n.
JointServo puma_like_drive(const std::string& name, double n, double Kp) {
  JointServo d;
  d.motor.name = name;
  d.motor.motor_inertia_kg_m2 = 200e-6;
  d.motor.motor_damping_Nms_per_rad = 1.48e-3;
  d.motor.resistance_ohm = 2.1;
  d.motor.inductance_H = 2e-3;
  d.motor.torque_constant_Nm_per_A = 0.228;
  d.motor.back_emf_V_s_per_rad = 0.228;
  d.motor.gear_ratio = n;
  d.loop_gain_V_per_rad = Kp;
  return d;
}

ArmStart at(std::initializer_list<double> q, std::initializer_list<double> qd = {}) {
  ArmStart s;
  s.q_rad = Eigen::Map<const Eigen::VectorXd>(q.begin(), static_cast<Eigen::Index>(q.size()));
  if (qd.size() > 0) s.qd_rad_s = Eigen::Map<const Eigen::VectorXd>(qd.begin(), static_cast<Eigen::Index>(qd.size()));
  return s;
}

// Potential energy of the closed-form two-link arm (g = grad P), zero at q = (-pi/2, 0) (hanging).
double two_link_potential(const test::TwoLinkParams& p, const Eigen::VectorXd& q) {
  const double a = (p.m1 * p.lc1 + p.m2 * p.l1) * p.g, b = p.m2 * p.lc2 * p.g;
  return a * (std::sin(q[0]) + 1.0) + b * (std::sin(q[0] + q[1]) + 1.0);
}

TEST(ArmSimulation, UnpoweredFrictionlessTwoLinkConservesEnergy) {
  const test::TwoLinkParams p;
  const test::TwoLinkClosedForm arm(p);
  std::vector<JointServo> drives = {puma_like_drive("shoulder", 5.0, 0.0), puma_like_drive("elbow", 3.0, 0.0)};
  for (auto& d : drives) d.motor.motor_damping_Nms_per_rad = 0.0;  // frictionless; Fc = 0 by default
  ArmSimulationOptions o;
  o.duration_s = 10.0;
  o.output_dt_s = 1e-2;
  o.open_circuit = true;
  o.ode.abs_tol = o.ode.rel_tol = 1e-11;
  const ArmStart s = at({0.3, 0.5}, {1.0, -2.0});
  const ArmTrajectory tr = simulate_coupled(arm, drives, s, s.q_rad, o);
  ASSERT_EQ(tr.status, OdeStatus::Ok);
  ASSERT_EQ(tr.samples(), 1001u);
  const Eigen::Vector2d D(25.0 * 200e-6, 9.0 * 200e-6);  // n^2 Jm on the diagonal
  double E0 = 0.0, worst = 0.0, swing = 0.0;
  for (size_t k = 0; k < tr.samples(); ++k) {
    const Eigen::VectorXd q = tr.q_rad.row(static_cast<Eigen::Index>(k)).transpose();
    const Eigen::VectorXd qd = tr.qd_rad_s.row(static_cast<Eigen::Index>(k)).transpose();
    Eigen::MatrixXd M;
    arm.mass_matrix(q, M);
    M.diagonal() += D;
    const double E = 0.5 * qd.dot(M * qd) + two_link_potential(p, q);
    if (k == 0) E0 = E;
    worst = std::max(worst, std::abs(E - E0));
    swing = std::max(swing, std::abs(q[1] - s.q_rad[1]));
    EXPECT_EQ(tr.i_A(static_cast<Eigen::Index>(k), 0), 0.0);
  }
  EXPECT_GT(swing, 1.0) << "the arm should swing, not sit still";
  EXPECT_LE(worst / E0, 1e-6) << "relative energy drift over 10 s, E0 = " << E0 << " J";
}

// One link under a sampled loop: the dopri5 run, fed its own held voltages, equals the exact ZOH
// simulation of the lumped third-order joint (analysis::simulate, eq. 19-20).
TEST(ArmSimulation, OneLinkSampledLoopEqualsExactZohSimulation) {
  const double Jl = 0.05;
  const test::OneLink arm(Jl);
  const std::vector<JointServo> drives = {puma_like_drive("j", 20.0, 40.0)};
  ArmSimulationOptions o;
  o.duration_s = 0.5;
  o.sample_rate_hz = 1000.0;
  o.ode.abs_tol = o.ode.rel_tol = 1e-12;
  const Eigen::VectorXd ref = Eigen::VectorXd::Constant(1, 0.4);
  const ArmTrajectory cpl = simulate_coupled(arm, drives, at({0.1}), ref, o);
  ASSERT_EQ(cpl.status, OdeStatus::Ok);
  model::JointParams lumped = drives[0].motor;
  lumped.link_inertia_kg_m2 = Jl;
  std::vector<double> V(cpl.V_V.col(0).data(), cpl.V_V.col(0).data() + cpl.samples());
  SimulateOptions so;
  so.q0_rad = 0.1;
  const Trajectory zoh = simulate(model::lump(lumped), cpl.t_s, V, so);
  double dq = 0.0, dqd = 0.0, di = 0.0;
  for (size_t k = 0; k < cpl.samples(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    dq = std::max(dq, std::abs(cpl.q_rad(r, 0) - zoh.position_rad[k]));
    dqd = std::max(dqd, std::abs(cpl.qd_rad_s(r, 0) - zoh.velocity_rad_s[k]));
    di = std::max(di, std::abs(cpl.i_A(r, 0) - zoh.current_A[k]));
  }
  EXPECT_LT(dq, 1e-9);
  EXPECT_LT(dqd, 1e-8);
  EXPECT_LT(di, 1e-8);
  EXPECT_NEAR(cpl.q_rad(static_cast<Eigen::Index>(cpl.samples() - 1), 0), 0.4, 0.01) << "the loop reaches its reference";
  // The independent prediction of one link is the same exact model: it agrees too.
  const ArmTrajectory ind = predict_independent(arm, drives, at({0.1}), ref, o);
  EXPECT_LT((ind.q_rad - cpl.q_rad).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((ind.V_V - cpl.V_V).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(coupling_torque_ratio_max(cpl, 0), 0.0);
}

TEST(ArmSimulation, OneLinkContinuousLoopEqualsIndependentPrediction) {
  const test::OneLink arm(0.02);
  const std::vector<JointServo> drives = {puma_like_drive("j", 10.0, 15.0)};
  ArmSimulationOptions o;
  o.duration_s = 0.5;
  o.output_dt_s = 5e-4;
  o.ode.abs_tol = o.ode.rel_tol = 1e-12;
  const Eigen::VectorXd ref = Eigen::VectorXd::Constant(1, -0.3);
  const ArmTrajectory cpl = simulate_coupled(arm, drives, at({0.0}), ref, o);
  const ArmTrajectory ind = predict_independent(arm, drives, at({0.0}), ref, o);
  ASSERT_EQ(cpl.samples(), 1001u);
  EXPECT_LT((ind.q_rad - cpl.q_rad).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((ind.i_A - cpl.i_A).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((ind.V_V - cpl.V_V).cwiseAbs().maxCoeff(), 1e-8);
}

// Coulomb friction alone (open circuit, no viscous term) stops a link spinning at w0 after
// J w0^2 / (2 Fc); the tanh smoothing adds a creep of order w_c * J w_c / Fc.
TEST(ArmSimulation, CoulombFrictionStopsAtTheClosedFormDistance) {
  const double Jl = 0.1, Fc = 0.5, w0 = 2.0;
  const test::OneLink arm(Jl);
  std::vector<JointServo> drives = {puma_like_drive("j", 1.0, 0.0)};
  drives[0].motor.motor_damping_Nms_per_rad = 0.0;
  drives[0].coulomb_friction_Nm = Fc;
  drives[0].coulomb_smoothing_rad_s = 1e-4;
  ArmSimulationOptions o;
  o.duration_s = 1.5;  // the stop comes at J w0 / Fc = 0.4 s
  o.open_circuit = true;
  const ArmTrajectory tr = simulate_coupled(arm, drives, at({0.0}, {w0}), Eigen::VectorXd::Zero(1), o);
  ASSERT_EQ(tr.status, OdeStatus::Ok);
  const double J = Jl + 200e-6;  // link + n^2 Jm at n = 1
  const double distance = J * w0 * w0 / (2.0 * Fc);
  EXPECT_NEAR(tr.q_rad(static_cast<Eigen::Index>(tr.samples() - 1), 0), distance, 1e-3 * distance);
  EXPECT_NEAR(tr.qd_rad_s(200, 0), w0 - Fc / J * 0.2, 1e-3) << "constant deceleration Fc / J at t = 0.2 s";
}

TEST(StepFigures, FirstOrderAndSecondOrderClosedForms) {
  std::vector<double> t;
  Eigen::VectorXd q1(20001), q2(20001);
  const double tau = 0.1, zeta = 0.3, wn = 20.0, wd = wn * std::sqrt(1.0 - zeta * zeta);
  for (int k = 0; k <= 20000; ++k) {
    const double tk = k * 1e-4;
    t.push_back(tk);
    q1[k] = 1.0 + 2.0 * (1.0 - std::exp(-tk / tau));  // from 1 to 3
    const double phi = std::atan2(std::sqrt(1.0 - zeta * zeta), zeta);
    q2[k] = -0.5 * (1.0 - std::exp(-zeta * wn * tk) * std::sin(wd * tk + phi) / std::sqrt(1.0 - zeta * zeta));
  }
  const StepFigures f1 = step_figures(t, q1, 1.0, 3.0);
  EXPECT_NEAR(f1.settling_s, tau * std::log(50.0), 1e-4);
  EXPECT_EQ(f1.overshoot_pct, 0.0);
  EXPECT_NEAR(f1.max_error_rad, 2.0, 1e-12);
  const StepFigures f2 = step_figures(t, q2, 0.0, -0.5);  // a negative step
  EXPECT_NEAR(f2.overshoot_pct, 100.0 * std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta)), 1e-3);
  const StepFigures f0 = step_figures(t, q1, 3.0, 3.0);  // no step: settling and overshoot undefined
  EXPECT_TRUE(std::isnan(f0.settling_s) && std::isnan(f0.overshoot_pct));
  EXPECT_NEAR(f0.max_error_rad, 2.0, 1e-12);
  Eigen::VectorXd far = Eigen::VectorXd::Constant(20001, 1.0);
  EXPECT_TRUE(std::isinf(step_figures(t, far, 1.0, 3.0).settling_s)) << "never within the band";
}

// The independent-joint model ignores M_ij, C q', g and the change of M_ii with q; all of them
// enter reflected through 1/n (eq. 19), so its prediction approaches the coupled run as n grows.
// The loop gain Kp = 10 n Ke keeps the outer time constant n Ke / Kp = 0.1 s at every n.
TEST(ArmSimulation, IndependentPredictionConvergesAsGearRatioGrows) {
  const test::TwoLinkClosedForm arm(test::TwoLinkParams{});
  const Eigen::Vector2d ref(0.3 + 0.8, 0.5 - 0.6);
  for (bool gravity : {false, true}) {
    double previous = std::numeric_limits<double>::infinity(), previous_ratio = previous;
    for (double n : {10.0, 30.0, 100.0, 300.0}) {
      const double Kp = 10.0 * n * 0.228;
      const std::vector<JointServo> drives = {puma_like_drive("shoulder", n, Kp), puma_like_drive("elbow", n, Kp)};
      ArmSimulationOptions o;
      o.duration_s = 1.0;
      o.sample_rate_hz = 1000.0;
      o.gravity = gravity;
      const ArmTrajectory cpl = simulate_coupled(arm, drives, at({0.3, 0.5}), ref, o);
      const ArmTrajectory ind = predict_independent(arm, drives, at({0.3, 0.5}), ref, o);
      ASSERT_EQ(cpl.status, OdeStatus::Ok);
      const double err = (ind.q_rad - cpl.q_rad).cwiseAbs().maxCoeff();
      const double ratio = std::max(coupling_torque_ratio_max(cpl, 0), coupling_torque_ratio_max(cpl, 1));
      std::cout << "gravity " << gravity << "  n " << n << "  max |q_ind - q_coupled| " << err << " rad  coupling ratio "
                << ratio << "\n";
      EXPECT_LT(err, 0.7 * previous) << "n = " << n << ", gravity " << gravity;
      EXPECT_LT(ratio, previous_ratio) << "n = " << n << ", gravity " << gravity;
      previous = err;
      previous_ratio = ratio;
    }
    EXPECT_LT(previous, 0.01 * 0.8) << "at n = 300 within 1 % of the largest step";
  }
}

TEST(ArmSimulation, OptionsAndDrivesAreChecked) {
  ArmSimulationOptions o;
  std::string e;
  EXPECT_TRUE(o.IsValid(&e)) << e;
  o.duration_s = -1.0;
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("duration_s"), std::string::npos) << e;
  o.duration_s = 1.0;
  o.sample_rate_hz = -5.0;
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("sample_rate_hz"), std::string::npos) << e;
  std::vector<JointServo> d = {puma_like_drive("elbow", 10.0, 1.0)};
  EXPECT_TRUE(validate_servos(d).empty());
  d[0].coulomb_friction_Nm = -0.1;
  d[0].motor.resistance_ohm = 0.0;
  const auto issues = validate_servos(d);
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_NE(issues[0].find("joint elbow: resistance_ohm"), std::string::npos) << issues[0];
  EXPECT_NE(issues[1].find("coulomb_friction_Nm"), std::string::npos) << issues[1];
}

}  // namespace
}  // namespace jointdyn::analysis
