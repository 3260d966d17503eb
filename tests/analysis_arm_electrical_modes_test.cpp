// tests/analysis_arm_electrical_modes_test.cpp: the held periods integrated less their electrical
// fast modes (analysis/arm_simulation_modes.hpp) against dopri5 on the state itself, on the
// closed-form two-link arm with gravity: motors whose fast modes are real (R/L far above the
// back-EMF coupling, the usual case) and motors with a large inductance whose electrical and
// mechanical modes form a complex pair (the complex path), each with a supply clamp and a current
// limit that act during the steps.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/arm_simulation.hpp"
#include "analysis/arm_simulation_modes.hpp"
#include "two_link_closed_form.hpp"

namespace jointdyn::analysis {
namespace {

std::vector<JointServo> drives(double L_H, double Kp, double supply_V) {
  std::vector<JointServo> d(2);
  for (size_t j = 0; j < 2; ++j) {
    d[j].motor.name = "joint" + std::to_string(j + 1);
    d[j].motor.motor_inertia_kg_m2 = 1e-4;
    d[j].motor.motor_damping_Nms_per_rad = 1e-4;
    d[j].motor.resistance_ohm = 1.0;
    d[j].motor.inductance_H = L_H;
    d[j].motor.torque_constant_Nm_per_A = d[j].motor.back_emf_V_s_per_rad = 0.1;
    d[j].motor.gear_ratio = 50.0;
    d[j].loop_gain_V_per_rad = Kp;
    d[j].drive.supply_voltage_V = supply_V;
    d[j].drive.peak_current_A = 8.0;
  }
  return d;
}

void expect_agree(const std::vector<JointServo>& d) {
  const test::TwoLinkClosedForm arm(test::TwoLinkParams{});
  ArmSimulationOptions o;
  o.duration_s = 0.6;
  o.sample_rate_hz = 1000.0;
  ArmStart s;
  s.q_rad = Eigen::Vector2d(-1.2, 0.4);
  const Eigen::VectorXd ref = Eigen::Vector2d(-0.7, -0.1);
  o.electrical_modes = false;
  const ArmTrajectory a = simulate_coupled(arm, d, s, ref, o);
  o.electrical_modes = true;
  const ArmTrajectory b = simulate_coupled(arm, d, s, ref, o);
  ASSERT_EQ(a.status, OdeStatus::Ok);
  ASSERT_EQ(b.status, OdeStatus::Ok);
  EXPECT_LT((a.q_rad - b.q_rad).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((a.i_A - b.i_A).cwiseAbs().maxCoeff(), 1e-6 * a.i_A.cwiseAbs().maxCoeff());
  EXPECT_LT((a.V_V - b.V_V).cwiseAbs().maxCoeff(), 1e-6 * a.V_V.cwiseAbs().maxCoeff());
  for (int j = 0; j < 2; ++j) {
    const DriveFigures fa = drive_figures(a, j, 50.0, d[static_cast<size_t>(j)].drive);
    const DriveFigures fb = drive_figures(b, j, 50.0, d[static_cast<size_t>(j)].drive);
    EXPECT_NEAR(fb.rms_current_A, fa.rms_current_A, 1e-6 * fa.rms_current_A) << "joint " << j;
    EXPECT_GT(fa.saturated_fraction, 0.0) << "joint " << j << ": the amplifier acts";
  }
  EXPECT_LE(b.steps, a.steps);
}

// 24 V into 1 ohm can pass the 8 A limit: the limiter acts, and those periods integrate x itself.
TEST(ArmElectricalModes, RealFastModesAgreeWithTheReference) { expect_agree(drives(0.5e-3, 200.0, 24.0)); }

// L = 0.5 H: R/L = 2 /s, (R/L)^2 < 4 (Kb/L)(n Kt/J): the electrical mode and the mechanical one
// form a complex pair, fast by the cut (Re mu < -0.3 R/L). 6 V: clamped, never at the current limit.
TEST(ArmElectricalModes, ComplexPairAgreesWithTheReference) { expect_agree(drives(0.5, 200.0, 6.0)); }

// The modes' closed form: x_f is the fast part of z' = A z + f, z(0) = 0, so in [q', i]
// x_f'(s) - A x_f(s) = x_f'(0) (the fast projection of f) at every s, x_f(0) = 0, and the q part
// integrates the q' part. Two joints with real fast modes, one with a complex pair.
void expect_closed_form(const Eigen::MatrixXd& B, const Eigen::VectorXd& kb_L, const Eigen::VectorXd& r_L,
                        const Eigen::VectorXd& f) {
  const int n = static_cast<int>(B.rows());
  ElectricalModes m(kb_L, r_L);
  ASSERT_TRUE(m.start(B, f, 0.0, std::vector<bool>(static_cast<size_t>(n), false)));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n) = B;
  A.bottomLeftCorner(n, n) = (-kb_L).asDiagonal();
  A.bottomRightCorner(n, n) = (-r_L).asDiagonal();
  Eigen::VectorXd x, xd, xd0;
  m.at(0.0, &x, &xd0);
  EXPECT_LT(x.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(xd0.tail(2 * n).cwiseAbs().maxCoeff(), 1e-3 * f.cwiseAbs().maxCoeff()) << "a fast part";
  const double scale = f.cwiseAbs().maxCoeff();
  for (const double s : {1e-5, 1e-4, 3e-4, 1e-3, 1e-2}) {
    m.at(s, &x, &xd);
    EXPECT_LT((xd.tail(2 * n) - A * x.tail(2 * n) - xd0.tail(2 * n)).cwiseAbs().maxCoeff(), 1e-9 * scale) << "s = " << s;
    EXPECT_LT((xd.head(n) - x.segment(n, n)).cwiseAbs().maxCoeff(), 1e-12 * scale) << "s = " << s;
    // The q part against composite Simpson (400 panels) on the q' part over [0, s].
    const int N = 400;
    double integral = 0.0;
    Eigen::VectorXd p;
    for (int k = 0; k <= N; ++k) {
      m.at(s * k / N, &p, nullptr);
      integral += (k == 0 || k == N ? 1.0 : (k % 2 ? 4.0 : 2.0)) * p[n];
    }
    integral *= s / (3.0 * N);
    EXPECT_NEAR(x[0], integral, 1e-6 * std::abs(x[0]) + 1e-18) << "s = " << s;
  }
}

TEST(ArmElectricalModes, ClosedFormOfTheFastPart) {
  Eigen::Matrix2d B;
  B << 20.0, -3.0, -3.0, 40.0;  // (M + D)^-1 diag(n Kt): symmetric positive here
  expect_closed_form(B, Eigen::Vector2d(1.8e4, 1.8e4), Eigen::Vector2d(3.5e3, 3.0e3), Eigen::Vector4d(1.0, -2.0, 300.0, 50.0));
  // One joint, L = 0.5 H: mu = -1 +- 6.1i (complex pair).
  expect_closed_form(Eigen::MatrixXd::Constant(1, 1, 3.8), Eigen::VectorXd::Constant(1, 10.0), Eigen::VectorXd::Constant(1, 2.0),
                     Eigen::Vector2d(0.5, 40.0));
}

}  // namespace
}  // namespace jointdyn::analysis
