// tests/identify_fit_test.cpp: identify::fit on synthetic records with known truth.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "identify/excitation.hpp"
#include "identify/fit.hpp"
#include "model/joint.hpp"
#include "heavy_joint.hpp"

namespace jointdyn::identify {
namespace {

using model::paper_joint1;
using test::heavy_joint;
using test::truth_of;

Measurement record(const model::JointParams& p, InputKind kind, double duration, double dt, double amp,
                   const SensorOptions& s) {
  ExcitationOptions e;
  e.kind = kind;
  e.duration_s = duration;
  e.dt_s = dt;
  e.amplitude_V = amp;
  e.prbs_bit_s = 0.02;
  e.chirp_f0_hz = 0.2;
  e.chirp_f1_hz = 40;
  const auto t = time_grid(duration, dt);
  return synthesize(p, t, excitation(t, e), s);
}

void expect_close(const FitSummary& s, const ParamArray& truth, double rel, const std::string& what) {
  for (int i = 0; i < kNumParams; ++i)
    EXPECT_NEAR(s.params[i], truth[i], rel * truth[i]) << what << ": " << param_name(i) << "\n" << s.FullReport();
}

TEST(IdentifyFit, NoiselessStepRecoversPaperJointI) {
  const auto p = paper_joint1();
  SensorOptions s;
  const Measurement m = record(p, InputKind::Step, 1.0, 1e-4, 12.0, s);
  const FitSummary r = fit({m}, FitOptions{});
  ASSERT_EQ(r.status, FitStatus::Converged) << r.FullReport();
  expect_close(r, truth_of(p), 1e-5, "noiseless step");
  EXPECT_TRUE(r.all_identifiable) << r.FullReport();
  EXPECT_GT(r.totals[0].fit_percent, 99.99);
}

TEST(IdentifyFit, NoisyPrbsWithinOnePercentOrThreeSigma) {
  const auto p = paper_joint1();
  SensorOptions s;
  s.position_noise_rad = 1e-3;
  s.current_noise_A = 0.01;
  s.seed = 7;
  const Measurement m = record(p, InputKind::Prbs, 2.0, 5e-4, 6.0, s);
  const FitSummary r = fit({m}, FitOptions{});
  ASSERT_NE(r.status, FitStatus::NumericalFailure) << r.FullReport();
  EXPECT_TRUE(r.all_identifiable) << r.FullReport();
  const auto t = truth_of(p);
  for (int i = 0; i < kNumParams; ++i) {
    const double err = std::abs(r.params[i] - t[i]);
    EXPECT_TRUE(err <= 0.01 * t[i] || err <= 3 * r.stddev[i])
        << param_name(i) << " = " << r.params[i] << " +- " << r.stddev[i] << ", truth " << t[i];
    EXPECT_GT(r.stddev[i], 0.0) << param_name(i);
  }
}

TEST(IdentifyFit, SameAnswerFromStartsOffByFactorThree) {
  const auto p = paper_joint1();
  SensorOptions s;
  s.position_noise_rad = 1e-4;
  s.current_noise_A = 1e-3;
  const Measurement m = record(p, InputKind::Chirp, 2.0, 5e-4, 6.0, s);
  const FitSummary ref = fit({m}, FitOptions{});
  const auto t = truth_of(p);
  for (int pattern = 0; pattern < 4; ++pattern) {
    FitOptions o;
    for (int i = 0; i < kNumParams; ++i) {
      const bool up = ((i + pattern) % 2 == 0) != (pattern >= 2);
      o.initial[i] = up ? 3.0 * t[i] : t[i] / 3.0;
    }
    o.initial[kKe] = o.initial[kKt];
    const FitSummary r = fit({m}, o);
    for (int i = 0; i < kNumParams; ++i) {
      EXPECT_NEAR(r.params[i], ref.params[i], 1e-4 * ref.params[i]) << "pattern " << pattern << " " << param_name(i);
      EXPECT_NEAR(r.params[i], t[i], 0.01 * t[i]) << "pattern " << pattern << " " << param_name(i);
    }
  }
}

TEST(IdentifyFit, PositionOnlyIsNotIdentifiableButCombinationsAre) {
  const auto p = paper_joint1();
  SensorOptions s;
  s.current = false;
  s.position_noise_rad = 1e-4;
  const Measurement m = record(p, InputKind::Prbs, 2.0, 5e-4, 6.0, s);
  const FitSummary r = fit({m}, FitOptions{});
  EXPECT_FALSE(r.all_identifiable) << r.FullReport();
  for (int i : {kJ, kB, kR, kL, kKt}) EXPECT_FALSE(r.identifiable[i]) << param_name(i) << "\n" << r.FullReport();
  for (int i : {kJ, kB, kR, kL, kKt}) EXPECT_TRUE(std::isnan(r.stddev[i])) << param_name(i);
  EXPECT_NE(r.advice.find("current"), std::string::npos) << r.advice;
  // b0 = Kt/(J L), a1 = R/L + B/J, a0 = (B R + Ke Kt)/(J L)
  const double b0 = 0.1 / (0.001 * 0.004), a1 = 2.5 / 0.004 + 1.0, a0 = (0.001 * 2.5 + 0.01) / (0.001 * 0.004);
  std::map<std::string, double> want{{"b0", b0}, {"a1", a1}, {"a0", a0}, {"dc_gain", 0.1 / (0.0025 + 0.01)}};
  for (const auto& c : r.combinations) {
    if (!want.count(c.name)) continue;
    EXPECT_TRUE(c.determined) << c.name << "\n" << r.FullReport();
    EXPECT_NEAR(c.value, want[c.name], 0.01 * want[c.name]) << c.name;
  }
}

TEST(IdentifyFit, PositionOnlyWithRAndLFixedIsIdentified) {
  const auto p = heavy_joint();
  SensorOptions s;
  s.current = false;
  s.position_noise_rad = 1e-4;
  const Measurement m = record(p, InputKind::Prbs, 2.0, 1e-3, 24.0, s);
  FitOptions o;
  o.fixed[kR] = 1.2;
  o.fixed[kL] = 0.01;
  const FitSummary r = fit({m}, o);
  EXPECT_EQ(r.status, FitStatus::Converged) << r.FullReport();
  EXPECT_TRUE(r.all_identifiable) << r.FullReport();
  const auto t = truth_of(p);
  for (int i : {kJ, kB, kKt}) {
    const double err = std::abs(r.params[i] - t[i]);
    EXPECT_TRUE(err <= 0.01 * t[i] || err <= 3 * r.stddev[i]) << param_name(i) << "\n" << r.FullReport();
  }
  EXPECT_EQ(r.params[kR], 1.2);
  EXPECT_TRUE(std::isnan(r.stddev[kR]));
}

// Over 60 seeded noise realisations the truth lies within 2 reported sigma in ~95 % of fits.
TEST(IdentifyFit, StandardDeviationsAreHonest) {
  const auto p = paper_joint1();
  const auto t = truth_of(p);
  int inside[kNumParams] = {0};
  const int N = 60;
  for (int seed = 1; seed <= N; ++seed) {
    SensorOptions s;
    s.position_noise_rad = 2e-3;
    s.current_noise_A = 0.02;
    s.seed = static_cast<unsigned>(seed);
    const Measurement m = record(p, InputKind::Prbs, 1.0, 1e-3, 6.0, s);
    const FitSummary r = fit({m}, FitOptions{});
    for (int i = 0; i < kNumParams; ++i)
      if (std::abs(r.params[i] - t[i]) <= 2 * r.stddev[i]) ++inside[i];
  }
  for (int i = 0; i < kNumParams; ++i) {
    const double pct = 100.0 * inside[i] / N;
    std::cout << param_name(i) << ": truth within 2 sigma in " << pct << " % of " << N << " fits\n";
    EXPECT_GE(pct, 85.0) << param_name(i);
    EXPECT_LE(pct, 100.0) << param_name(i);
  }
}

// ceres::Covariance (small problems) and the QR/Gram path (large ones) give the same std.
TEST(IdentifyFit, CeresCovarianceAndGramPathAgree) {
  const auto p = paper_joint1();
  SensorOptions s;
  s.position_noise_rad = 1e-3;
  s.current_noise_A = 0.01;
  const Measurement m = record(p, InputKind::Prbs, 1.0, 1e-3, 6.0, s);
  FitOptions a, b;
  a.covariance_max_residuals = 1 << 30;
  b.covariance_max_residuals = 0;
  const FitSummary ra = fit({m}, a), rb = fit({m}, b);
  EXPECT_EQ(ra.covariance_source, "ceres");
  EXPECT_EQ(rb.covariance_source, "qr");
  // White (unquantized) noise: the classical (J^T J)^-1 chi^2, whichever factorization.
  EXPECT_EQ(ra.covariance_estimator, "classical");
  EXPECT_EQ(rb.covariance_estimator, "classical");
  for (int i = 0; i < kNumParams; ++i) {
    EXPECT_NEAR(ra.stddev[i], rb.stddev[i], 1e-6 * ra.stddev[i]) << param_name(i);
    for (int j = 0; j < kNumParams; ++j)
      if (!std::isnan(ra.correlation[i][j])) EXPECT_NEAR(ra.correlation[i][j], rb.correlation[i][j], 1e-6);
  }
}

// The compressed residuals (13 per record) must give the fit that every per-sample row gives:
// same optimum, standard deviations and figures, with q0 profiled and with x0 and offsets fitted.
TEST(IdentifyFit, CompressedResidualsGiveThePerSampleFit) {
  const auto p = paper_joint1();
  SensorOptions s;
  s.position_noise_rad = 1e-3;
  s.velocity = true;
  s.velocity_noise_rad_s = 0.02;
  s.current_noise_A = 0.01;
  s.seed = 11;
  const Measurement m = record(p, InputKind::Prbs, 3.0, 5e-4, 6.0, s);  // 6001 samples, 3 channels
  for (const bool x0 : {false, true}) {
    FitOptions a, b;
    a.estimate_x0 = b.estimate_x0 = x0;
    a.estimate_offsets = b.estimate_offsets = x0;
    b.compress_residuals = false;
    const FitSummary ra = fit({m}, a), rb = fit({m}, b);
    ASSERT_EQ(ra.status, FitStatus::Converged) << ra.FullReport();
    ASSERT_EQ(rb.status, FitStatus::Converged) << rb.FullReport();
    EXPECT_EQ(ra.num_residuals, rb.num_residuals);
    EXPECT_NEAR(ra.final_cost, rb.final_cost, 1e-9 * rb.final_cost);
    for (int i = 0; i < kNumParams; ++i) {
      EXPECT_NEAR(ra.params[i], rb.params[i], 1e-3 * rb.stddev[i]) << "x0 " << x0 << " " << param_name(i);
      EXPECT_NEAR(ra.stddev[i], rb.stddev[i], 1e-4 * rb.stddev[i]) << "x0 " << x0 << " " << param_name(i);
    }
    for (size_t c = 0; c < ra.records[0].channels.size(); ++c)
      EXPECT_NEAR(ra.records[0].channels[c].fit_percent, rb.records[0].channels[c].fit_percent, 1e-6);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(ra.records[0].x0[static_cast<size_t>(i)], rb.records[0].x0[static_cast<size_t>(i)], 1e-6);
  }
}

// Coarse to fine (FitOptions::coarse_min_samples): a 100 000-sample record starts from a fit of its
// first 10 000 samples and lands on the optimum the direct fit finds, in a few iterations there.
//! Position and current with the bench's noise (1e-4 rad, 1e-3 A).
SensorOptions position_and_current(unsigned seed) {
  SensorOptions s;
  s.position_noise_rad = 1e-4;
  s.current_noise_A = 1e-3;
  s.seed = seed;
  return s;
}

TEST(IdentifyFit, CoarseToFineLandsOnTheDirectOptimum) {
  const auto p = paper_joint1();
  const SensorOptions s = position_and_current(5);
  const Measurement m = record(p, InputKind::Prbs, 50.0, 5e-4, 6.0, s);  // 100 001 samples
  FitOptions direct;
  direct.coarse_min_samples = 0;
  const FitSummary staged = fit({m}, FitOptions{}), ref = fit({m}, direct);
  ASSERT_EQ(staged.status, FitStatus::Converged) << staged.FullReport();
  ASSERT_EQ(ref.status, FitStatus::Converged) << ref.FullReport();
  EXPECT_TRUE(ref.stages.empty());
  ASSERT_EQ(staged.stages.size(), 1u);
  EXPECT_EQ(staged.stages[0].samples, 10001u);
  EXPECT_TRUE(staged.stages[0].used);
  const int full_iterations = staged.iterations - staged.stages[0].iterations;
  // A few there, plus the solve with the residual-based noise levels (issue 11), when they moved.
  EXPECT_LE(full_iterations, 4 + 2 * staged.noise_refits) << staged.FullReport();
  EXPECT_LT(full_iterations, ref.iterations);
  EXPECT_NEAR(staged.final_cost, ref.final_cost, 1e-8 * ref.final_cost);
  const auto t = truth_of(p);
  for (int i = 0; i < kNumParams; ++i) {
    EXPECT_NEAR(staged.params[i], ref.params[i], 0.01 * ref.stddev[i]) << param_name(i);
    EXPECT_NEAR(staged.stddev[i], ref.stddev[i], 1e-3 * ref.stddev[i]) << param_name(i);
    EXPECT_NEAR(staged.params[i], t[i], 3 * ref.stddev[i]) << param_name(i);
  }
}

// A prefix with no excitation (the input starts late) determines nothing: its result must not be
// used as the start, and the full record is fitted from its own data-derived guess.
TEST(IdentifyFit, CoarseStageWithoutExcitationIsNotUsed) {
  const auto p = paper_joint1();
  const SensorOptions s = position_and_current(6);
  ExcitationOptions e;
  e.kind = InputKind::Prbs;
  e.duration_s = 20.0;
  e.dt_s = 5e-4;
  e.amplitude_V = 6.0;
  e.prbs_bit_s = 0.02;
  const auto t = time_grid(e.duration_s, e.dt_s);
  std::vector<double> u = excitation(t, e);
  for (size_t k = 0; k < u.size() / 5; ++k) u[k] = 0.0;  // at rest for the first 4 s
  const Measurement m = synthesize(p, t, u, s);           // 40 001 samples: one stage of 4001
  const FitSummary r = fit({m}, FitOptions{});
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_FALSE(r.stages[0].used);
  ASSERT_EQ(r.status, FitStatus::Converged) << r.FullReport();
  EXPECT_TRUE(r.all_identifiable) << r.FullReport();
  expect_close(r, truth_of(p), 0.01, "late excitation");
}

TEST(IdentifyFit, SpeedOnlyDeterminesDcGainAndTimeConstantsOnly) {
  const auto p = paper_joint1();
  SensorOptions s;
  s.position = false;
  s.current = false;
  s.velocity = true;
  s.velocity_noise_rad_s = 0.05;
  const Measurement m = record(p, InputKind::Prbs, 2.0, 5e-4, 6.0, s);
  FitOptions o;
  o.estimate_x0 = true;
  const FitSummary r = fit({m}, o);
  for (int i = 0; i < kNumParams; ++i) EXPECT_FALSE(r.identifiable[i]) << param_name(i);
  for (const auto& c : r.combinations) {
    if (c.name == "dc_gain") {  // Kt / (B R + Ke Kt) = 0.1 / 0.0125 = 8 rad/s/V
      EXPECT_TRUE(c.determined);
      EXPECT_NEAR(c.value, 8.0, 0.01 * 8.0);
    }
    if (c.name == "tau1") {  // slow pole of s^2 + 626 s + 3125: 1/5.0325 s
      EXPECT_TRUE(c.determined);
      EXPECT_NEAR(c.value, 0.19871, 0.01 * 0.19871);
    }
  }
}

}  // namespace
}  // namespace jointdyn::identify
