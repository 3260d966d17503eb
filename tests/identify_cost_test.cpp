// tests/identify_cost_test.cpp: the whole-record residual's autodiff Jacobian against central
// differences (ceres::GradientChecker), with and without initial-state columns and robust loss.
// GradientChecker differentiates by Ridders' extrapolation (NumericDiffOptions::relative_step_size is
// not used); its default first step, 1 % of each parameter, is too coarse for the robustified
// residuals (sqrt(rho(r^2)) curves strongly where r is many sigmas), so the first step is 1e-5 (at 1e-4 one residual 1.6 % beyond the Huber kink still
// differed by 5e-5; a hand-made central difference agrees with the Jets there to 8 digits).
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>

#include "identify/excitation.hpp"
#include "identify/record_cost.hpp"

namespace jointdyn::identify {
namespace {

Measurement small_record(bool current, unsigned seed) {
  model::JointParams p;
  p.total_inertia_kg_m2 = 0.001;
  p.total_damping_Nms_per_rad = 0.001;
  p.resistance_ohm = 2.5;
  p.inductance_H = 0.004;
  ExcitationOptions e;
  e.kind = InputKind::Prbs;
  e.duration_s = 0.2;
  e.dt_s = 1e-3;
  e.amplitude_V = 5;
  e.prbs_bit_s = 0.005;
  const auto t = time_grid(e.duration_s, e.dt_s);
  SensorOptions s;
  s.current = current;
  s.velocity = true;
  s.position_noise_rad = 1e-3;
  s.velocity_noise_rad_s = 0.01;
  s.current_noise_A = 0.01;
  s.seed = seed;
  return synthesize(p, t, excitation(t, e), s);
}

void check(LossKind loss, bool tie, int case_index, bool profile = false, double c = 2.0) {
  const Measurement m = small_record(true, static_cast<unsigned>(case_index + 1));
  std::vector<internal::ChannelData> ch{{0, &m.position_rad, 1e-3}, {1, &m.velocity_rad_s, 0.01},
                                        {2, &m.current_A, 0.01}};
  internal::RecordCost cost(m, ch, tie, 1.0, internal::Robust{loss, c}, profile);
  // Start away from the truth so residuals are not all small.
  double theta[6] = {std::log(0.0013), std::log(0.0008), std::log(2.0), std::log(0.005), std::log(0.09),
                     std::log(0.11)};
  double extra[6] = {0.01, 0.2, 0.05, 0.001, -0.01, 0.002};
  std::vector<double*> params{theta, extra};
  ceres::NumericDiffOptions nd;
  nd.ridders_relative_initial_step_size = 1e-5;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(&cost, no_manifolds, nd);
  ceres::GradientChecker::ProbeResults res;
  const bool ok = checker.Probe(params.data(), 1e-5, &res);
  EXPECT_TRUE(ok) << "case " << case_index << ": max relative error " << res.maximum_relative_error << "\n"
                  << res.error_log.substr(0, 2000);
}

TEST(IdentifyCost, AutodiffJacobianMatchesNumericSquaredLoss) { check(LossKind::Squared, true, 0); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericSquaredLoss2) { check(LossKind::Squared, true, 2); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericUntiedKe) { check(LossKind::Squared, false, 1); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericProfiledQ0) { check(LossKind::Squared, true, 4, true); }

// Robust loss: residuals here are 0.5 to 100 sigmas, so c = 2 puts most of them beyond Huber's
// kink and c = 20 puts them on both sides of it.
TEST(IdentifyCost, AutodiffJacobianMatchesNumericHuber) { check(LossKind::Huber, true, 0); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericHuberBothSidesOfKink) { check(LossKind::Huber, true, 5, false, 20.0); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericHuberProfiledQ0) { check(LossKind::Huber, true, 4, true); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericCauchy) { check(LossKind::Cauchy, true, 1); }
TEST(IdentifyCost, AutodiffJacobianMatchesNumericCauchyProfiledUntied) { check(LossKind::Cauchy, false, 3, true); }

TEST(IdentifyCost, ResidualIsZeroAtTheTruthForNoiselessData) {
  model::JointParams p;
  p.total_inertia_kg_m2 = 0.001;
  p.total_damping_Nms_per_rad = 0.001;
  p.resistance_ohm = 2.5;
  p.inductance_H = 0.004;
  const auto t = time_grid(0.1, 1e-3);
  ExcitationOptions e;
  const Measurement m = synthesize(p, t, excitation(t, e), SensorOptions{});
  std::vector<internal::ChannelData> ch{{0, &m.position_rad, 1e-3}, {2, &m.current_A, 1e-2}};
  internal::RecordCost cost(m, ch, true, 1.0, internal::Robust{});
  double theta[6] = {std::log(0.001), std::log(0.001), std::log(2.5), std::log(0.004), std::log(0.1), 0.0};
  double extra[6] = {0, 0, 0, 0, 0, 0};
  const double* params[2] = {theta, extra};
  std::vector<double> r(static_cast<size_t>(cost.num_residuals()));
  ASSERT_TRUE(cost.Evaluate(params, r.data(), nullptr));
  double worst = 0;
  for (double v : r) worst = std::max(worst, std::abs(v));
  EXPECT_LT(worst, 1e-9);
  // Step response current at t = 0.1 s: i -> V / R as the motor speeds up only for large B;
  // here check the first sample after the step exactly: i(dt) from the ZOH model is > 0.
  EXPECT_GT(m.current_A[1], 0.0);
}

}  // namespace
}  // namespace jointdyn::identify
