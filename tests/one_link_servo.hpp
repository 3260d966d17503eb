// tests/one_link_servo.hpp: the PUMA-like shoulder drive (Jm = 200e-6 kg m^2, Kt = Ke = 0.228, R = 2.1
// ohm, L = 2 mH, n = 50: n Kt = 11.4 N m/A) under a P, PD or PID controller, and a start at rest,
// shared by the one-link controller tests (analysis_arm_controller*_test.cpp), and the one rigid
// link they drive (OneLink).
#pragma once
#include <Eigen/Core>

#include <cmath>

#include "analysis/arm_simulation.hpp"
#include "model/rigid_body.hpp"

namespace jointdyn::test {

//! One rigid link of constant inertia I [kg m^2] about its joint, no Coriolis; gravity torque a
//! constant g0 [N m], or with pendulum g0 cos(q) (g0 = m g l_c).
class OneLink : public model::RigidBodyDynamics {
 public:
  explicit OneLink(double I, double g0 = 0.0, bool pendulum = false) : I_(I), g0_(g0), pendulum_(pendulum) {}
  int dof() const override { return 1; }
  void mass_matrix(const Eigen::VectorXd&, Eigen::MatrixXd& M) const override { M = Eigen::MatrixXd::Constant(1, 1, I_); }
  void coriolis(const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& c) const override { c = Eigen::VectorXd::Zero(1); }
  void gravity(const Eigen::VectorXd& q, Eigen::VectorXd& g) const override {
    g = Eigen::VectorXd::Constant(1, pendulum_ ? g0_ * std::cos(q[0]) : g0_);
  }

 private:
  double I_, g0_;
  bool pendulum_;
};

inline analysis::JointServo puma_like_shoulder(model::ControllerKind k, double Kp, double Kd, double Ki, double Tf) {
  analysis::JointServo d;
  d.motor.name = "shoulder";
  d.motor.motor_inertia_kg_m2 = 200e-6;
  d.motor.motor_damping_Nms_per_rad = 1.48e-3;
  d.motor.resistance_ohm = 2.1;
  d.motor.inductance_H = 2e-3;
  d.motor.torque_constant_Nm_per_A = 0.228;
  d.motor.back_emf_V_s_per_rad = 0.228;
  d.motor.gear_ratio = 50.0;
  d.motor.controller = k;
  d.motor.derivative_gain_V_s_per_rad = Kd;
  d.motor.integral_gain_V_per_rad_s = Ki;
  d.motor.derivative_filter_s = Tf;
  d.loop_gain_V_per_rad = Kp;
  return d;
}

//! One joint at rest at q [rad].
inline analysis::ArmStart at_rest(double q) {
  analysis::ArmStart s;
  s.q_rad = Eigen::VectorXd::Constant(1, q);
  return s;
}

}  // namespace jointdyn::test
