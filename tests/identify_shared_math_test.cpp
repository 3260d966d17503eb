// tests/identify_shared_math_test.cpp: the combinations (model/combinations.hpp) and the fit
// percent (analysis/fit_metrics.hpp) are defined once; the fit reports exactly those.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>

#include "analysis/fit_metrics.hpp"
#include "identify/excitation.hpp"
#include "identify/fit.hpp"
#include "identify/idim.hpp"
#include "model/combinations.hpp"
#include "model/joint.hpp"

namespace jointdyn {
namespace {

TEST(IdentifySharedMath, CombinationsOfPaperJointIAreTheClosedForms) {
  const model::Lumped<double> p = model::lump(model::paper_joint1());
  const auto c = model::combinations(p);
  EXPECT_DOUBLE_EQ(c[model::kB0], p.Kt / (p.J * p.L));
  EXPECT_DOUBLE_EQ(c[model::kA1], p.R / p.L + p.B / p.J);
  EXPECT_DOUBLE_EQ(c[model::kA0], (p.B * p.R + p.Kb * p.Kt) / (p.J * p.L));
  EXPECT_DOUBLE_EQ(c[model::kDcGain], p.Kt / (p.B * p.R + p.Kb * p.Kt));
  // The time constants are the inverse pole magnitudes of s^2 + a1 s + a0, slow one first.
  EXPECT_GT(c[model::kTau1], c[model::kTau2]);
  EXPECT_NEAR(1.0 / c[model::kTau1] + 1.0 / c[model::kTau2], c[model::kA1], 1e-9 * c[model::kA1]);
  EXPECT_NEAR(1.0 / (c[model::kTau1] * c[model::kTau2]), c[model::kA0], 1e-9 * c[model::kA0]);
  EXPECT_STREQ(model::kCombinationTable[model::kDcGain].name, "dc_gain");
}

TEST(IdentifySharedMath, ComplexPolesHaveNoTimeConstants) {
  model::Lumped<double> p = model::lump(model::paper_joint1());
  p.L = 1.0;  // slow electrical pole: s^2 + a1 s + a0 with a1^2 < 4 a0
  const auto c = model::combinations(p);
  EXPECT_TRUE(std::isnan(c[model::kTau1]));
  EXPECT_TRUE(std::isnan(c[model::kTau2]));
  EXPECT_TRUE(std::isfinite(c[model::kB0]));
}

TEST(IdentifySharedMath, CombinationDerivativesFromJetsMatchDifferences) {
  using J1 = ceres::Jet<double, 1>;
  const model::Lumped<double> p = model::lump(model::paper_joint1());
  model::Lumped<J1> pj{J1(p.J), J1(p.B, 0), J1(p.R), J1(p.L), J1(p.Kt), J1(p.Kb)};  // d/dB
  const auto cj = model::combinations(pj);
  const double h = 1e-6 * p.B;
  model::Lumped<double> pp = p, pm = p;
  pp.B += h;
  pm.B -= h;
  const auto cp = model::combinations(pp), cm = model::combinations(pm);
  for (int k = 0; k < model::kNumCombinations; ++k) {
    EXPECT_DOUBLE_EQ(cj[static_cast<size_t>(k)].a, model::combinations(p)[static_cast<size_t>(k)]);
    const double num = (cp[static_cast<size_t>(k)] - cm[static_cast<size_t>(k)]) / (2 * h);
    EXPECT_NEAR(cj[static_cast<size_t>(k)].v[0], num, 1e-5 * std::abs(num) + 1e-12) << model::kCombinationTable[static_cast<size_t>(k)].name;
  }
}

TEST(IdentifySharedMath, FitPercentIsOneDefinition) {
  const std::vector<double> y{1.0, 2.0, 4.0, 3.0}, yhat{1.1, 1.9, 3.8, 3.1};
  const analysis::FitSums s = analysis::fit_sums(y, yhat);
  EXPECT_EQ(s.samples, 4u);
  EXPECT_NEAR(s.sse, 0.01 + 0.01 + 0.04 + 0.01, 1e-12);
  EXPECT_NEAR(s.sst, 2.25 + 0.25 + 2.25 + 0.25, 1e-12);
  const double expected = 100.0 * (1.0 - std::sqrt(s.sse / s.sst));
  EXPECT_DOUBLE_EQ(analysis::fit_percent(y, yhat), expected);
  EXPECT_DOUBLE_EQ(analysis::fit_percent(s.sse, s.sst), expected);
  EXPECT_DOUBLE_EQ(identify::fit_percent(y, yhat), expected);  // the forwarding name cli uses
  EXPECT_DOUBLE_EQ(analysis::fit_percent(y, y), 100.0);
  EXPECT_TRUE(std::isnan(analysis::fit_percent({2.0, 2.0}, {1.0, 3.0})));  // constant y
  EXPECT_TRUE(std::isnan(analysis::fit_percent({}, {})));
}

TEST(IdentifySharedMath, FitReportsTheSharedCombinationsAndFitPercent) {
  const model::JointParams joint = model::paper_joint1();
  identify::ExcitationOptions e;
  e.kind = identify::InputKind::Prbs;
  e.duration_s = 0.5;
  e.dt_s = 1e-3;
  e.amplitude_V = 5;
  e.prbs_bit_s = 0.01;
  const auto t = identify::time_grid(e.duration_s, e.dt_s);
  identify::SensorOptions so;
  so.current = true;
  so.position_noise_rad = 1e-4;
  so.current_noise_A = 1e-3;
  const identify::Measurement m = identify::synthesize(joint, t, identify::excitation(t, e), so);
  const identify::FitSummary s = identify::fit({m}, identify::FitOptions{});
  ASSERT_EQ(s.status, identify::FitStatus::Converged) << s.FullReport();
  const model::Lumped<double> fitted{s.params[identify::kJ], s.params[identify::kB], s.params[identify::kR],
                                     s.params[identify::kL], s.params[identify::kKt],
                                     s.gear_ratio * s.params[identify::kKe]};
  const auto c = model::combinations(fitted);
  ASSERT_GE(s.combinations.size(), static_cast<size_t>(model::kNumCombinations));
  for (int k = 0; k < model::kNumCombinations; ++k) {
    EXPECT_EQ(s.combinations[static_cast<size_t>(k)].name, model::kCombinationTable[static_cast<size_t>(k)].name);
    EXPECT_NEAR(s.combinations[static_cast<size_t>(k)].value, c[static_cast<size_t>(k)], 1e-12 * std::abs(c[static_cast<size_t>(k)]));
  }
  ASSERT_EQ(s.records.size(), 1u);
  for (const auto& ch : s.records[0].channels) {
    const auto& y = ch.channel == "position" ? m.position_rad : m.current_A;
    const auto& yhat = ch.channel == "position" ? s.records[0].position_rad : s.records[0].current_A;
    EXPECT_DOUBLE_EQ(ch.fit_percent, analysis::fit_percent(y, yhat)) << ch.channel;
  }
}

}  // namespace
}  // namespace jointdyn
