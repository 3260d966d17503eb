// tests/analysis_arm_anti_windup_test.cpp: the PID's conditional integration (anti-windup,
// analysis/arm_simulation.hpp) on one linear link whose 1 rad step saturates a 24 V supply: the
// coupled run equals, sample for sample, an independent exact ZOH loop of the documented law
// (with and without anti-windup), and the overshoot values are pinned.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analysis/arm_simulation.hpp"
#include "model/state_space.hpp"
#include "one_link_servo.hpp"

namespace jointdyn::analysis {
namespace {

constexpr double kLink = 0.05, kSupply = 24.0, kRate = 1000.0, kStep = 1.0;

JointServo saturating_pid() {
  JointServo d = test::puma_like_shoulder(model::ControllerKind::PID, 60.0, 3.0, 400.0, 0.002);
  d.drive.supply_voltage_V = kSupply;  // 60 V/rad x 1 rad asks for 60 V: clamped for ~0.1 s
  return d;
}

// The sampled loop of the header, written out: exact ZOH of the lumped linear joint (eq. 19-20,
// J = lump().J + link / n), backward-Euler I and r, V clamped to the supply, and with anti-windup
// I_k = I_(k-1) when the command of the unchanged integral is clamped and e pushes into the clamp.
std::vector<double> reference_loop(const JointServo& d, bool anti_windup, size_t samples) {
  model::JointParams p = d.motor;
  p.link_inertia_kg_m2 = kLink;
  const double h = 1.0 / kRate, Kp = d.loop_gain_V_per_rad, Kd = p.derivative_gain_V_s_per_rad,
               Ki = p.integral_gain_V_per_rad_s, Tf = p.derivative_filter_s;
  const model::DiscreteSS<double> z = model::discretize_zoh(model::state_space(model::lump(p)), h);
  model::Vec3<double> x(0.0, 0.0, 0.0);
  double I = 0.0, r = 0.0, q_prev = 0.0;
  std::vector<double> q(samples);
  const auto clamp = [](double V) { return std::clamp(V, -kSupply, kSupply); };
  for (size_t k = 0; k < samples; ++k) {
    q[k] = x(0);
    const double e = kStep - x(0);
    r = (Tf * r + (x(0) - q_prev)) / (Tf + h);
    q_prev = x(0);
    const double V_hold = Kp * e + Ki * I - Kd * r;
    if (!(anti_windup && clamp(V_hold) != V_hold && e * (V_hold - clamp(V_hold)) > 0.0)) I += h * e;
    x = z.Ad * x + z.bd * clamp(Kp * e + Ki * I - Kd * r);
  }
  return q;
}

double overshoot_pct(const std::vector<double>& q) {
  return 100.0 * std::max(0.0, *std::max_element(q.begin(), q.end()) - kStep) / kStep;
}

TEST(ArmAntiWindup, SaturatedStepOvershootsAsTheExactLoopWithAndWithout) {
  const test::OneLink arm(kLink);
  ArmSimulationOptions o;
  o.duration_s = 1.0;
  o.sample_rate_hz = kRate;
  o.gravity = false;
  const Eigen::VectorXd ref = Eigen::VectorXd::Constant(1, kStep);
  double over[2] = {0.0, 0.0};
  for (const bool aw : {true, false}) {
    o.anti_windup = aw;
    const ArmTrajectory c = simulate_coupled(arm, {saturating_pid()}, test::at_rest(0.0), ref, o);
    ASSERT_EQ(c.status, OdeStatus::Ok);
    const std::vector<double> q_ref = reference_loop(saturating_pid(), aw, c.samples());
    double worst = 0.0;
    for (size_t k = 0; k < c.samples(); ++k) worst = std::max(worst, std::abs(c.q_rad(static_cast<Eigen::Index>(k), 0) - q_ref[k]));
    EXPECT_LT(worst, 1e-6) << "anti_windup " << aw;
    over[aw ? 0 : 1] = overshoot_pct(q_ref);
    const StepFigures f = step_figures(c.t_s, c.q_rad.col(0), 0.0, kStep);
    EXPECT_NEAR(f.overshoot_pct, over[aw ? 0 : 1], 1e-4) << "anti_windup " << aw;
    EXPECT_GT(drive_figures(c, 0, 50.0, saturating_pid().drive).saturated_fraction, 0.05) << "the step saturates";
  }
  // The reference values of this joint (the exact loop above): 17.29 % with anti-windup, 70.87 %
  // without (the integral wound up over the ~0.1 s at the supply), four times as far past the step.
  EXPECT_NEAR(over[0], 17.2881, 1e-3);
  EXPECT_NEAR(over[1], 70.8673, 1e-3);
}

}  // namespace
}  // namespace jointdyn::analysis
