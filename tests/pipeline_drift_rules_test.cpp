// tests/pipeline_drift_rules_test.cpp: the baseline rules of issue 16 on hand-made rows: drift of
// an estimate beyond both sigma and size, the sigma-aware fit-percent and truth-error rules, the
// `why` lines at 4 significant digits, tolerances from flags over a manifest, and results files
// without the estimate columns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "io/data/suite.hpp"
#include "io/data/suite_results.hpp"
#include "io/text/text.hpp"
#include "pipeline/suite_scoring.hpp"
#include "suite_util.hpp"

namespace jointdyn::pipeline {
namespace {

//! A fleet row: no truth, every parameter and combination determined with a 0.5 % sigma.
io::SuiteRow fleet_row(const std::string& id) {
  io::SuiteRow r = test::sample_row(id);
  r.truth_check = "none";
  r.max_rel_error = r.tolerance_rel = io::kSuiteNaN;
  r.max_rel_error_param.clear();
  r.B = 1.482e-3;
  r.J_std = 0.005 * r.J;
  r.B_std = 0.005 * r.B;
  r.R_std = 0.005 * r.R;
  r.L_std = 0.005 * r.L;
  r.Kt_std = 0.005 * r.Kt;
  r.Ke_std = 0.005 * r.Ke;
  r.dc_gain = 8.0;
  r.dc_gain_std = 0.04;
  r.determined = "J B R L Kt Ke dc_gain";
  return r;
}

TEST(DriftRules, AChangeBeyondBothSigmaAndSizeIsARegressionNamingTheField) {
  const io::SuiteRow base = fleet_row("j1");
  io::SuiteRow now = base;
  now.B = 1.705e-3;  // +15.05 %
  now.B_std = 0.005 * now.B;
  const auto c = compare_with_baseline({now}, {base}, BaselineTolerances{}, false);
  ASSERT_EQ(c.regressions.size(), 1u);
  const auto& f = c.regressions[0];
  EXPECT_EQ(f.field, "B");
  const double z = (1.705e-3 - 1.482e-3) / std::hypot(0.005 * 1.705e-3, 0.005 * 1.482e-3);
  EXPECT_NEAR(f.z, z, 1e-9 * z);
  EXPECT_NEAR(f.rel, 1.705 / 1.482 - 1, 1e-12);
  char zs[32];
  std::snprintf(zs, sizeof zs, "%.1f", z);
  EXPECT_EQ(f.why, "B: 1.482e-3 -> 1.705e-3 (+15.0 %, " + std::string(zs) + " sigma; limits 2 % and 5 sigma)");
  EXPECT_EQ(f.baseline, "0.001482");  // JSON keeps full precision
  ASSERT_EQ(c.largest_drift.size(), 1u);
  EXPECT_EQ(c.largest_drift[0].field, "B");
  EXPECT_EQ(c.drift_compared, 1);
}

TEST(DriftRules, SignificantButSmallOrLargeButNoisyChangesAreNot) {
  io::SuiteRow base2 = fleet_row("j1");
  base2.B_std = 0.0003 * base2.B;
  io::SuiteRow small = base2;
  small.B *= 1.015;  // 1.5 %: 35 sigma with these tiny sigmas, but under 2 %
  EXPECT_FALSE(compare_with_baseline({small}, {base2}, BaselineTolerances{}, false).regressed());
  io::SuiteRow noisy = fleet_row("j1");
  noisy.B *= 1.10;  // 10 %, but sigma 5 % in each run: 1.4 sigma
  noisy.B_std = 0.05 * noisy.B;
  io::SuiteRow base3 = fleet_row("j1");
  base3.B_std = 0.05 * base3.B;
  EXPECT_FALSE(compare_with_baseline({noisy}, {base3}, BaselineTolerances{}, false).regressed());
  // Tighter limits catch the small one.
  BaselineTolerances tight;
  tight.drift_rel = 0.01;
  EXPECT_TRUE(compare_with_baseline({small}, {base2}, tight, false).regressed());
  // A quantity the data do not determine in one of the runs is not compared.
  io::SuiteRow undetermined = small;
  undetermined.determined = "J R L Kt Ke";
  EXPECT_FALSE(compare_with_baseline({undetermined}, {base2}, tight, false).regressed());
}

TEST(DriftRules, TruthErrorGrowthWithinTheEstimatesSigmaIsNotARegression) {
  // The false alarm: 0.00082 -> 0.0138 for a joint well inside its 5 % tolerance.
  io::SuiteRow base = test::sample_row("j1");
  base.max_rel_error = 0.00082;
  base.max_rel_error_param = "B";
  io::SuiteRow now = base;
  now.max_rel_error = 0.0138;
  now.B_std = 0.006 * now.B;  // 2.3 sigma from the truth
  now.determined = base.determined = "J B R L Kt Ke";
  auto c = compare_with_baseline({now}, {base}, BaselineTolerances{}, false);
  EXPECT_FALSE(c.regressed()) << (c.regressions.empty() ? "" : c.regressions[0].why);
  // The same growth with a sigma of 0.1 %: 13.8 sigma from the truth, a regression.
  now.B_std = 0.001 * now.B;
  c = compare_with_baseline({now}, {base}, BaselineTolerances{}, false);
  ASSERT_EQ(c.regressions.size(), 1u);
  EXPECT_EQ(c.regressions[0].field, "max_rel_error");
  EXPECT_EQ(c.regressions[0].why,
            "max_rel_error: 8.200e-4 -> 0.01380 (B, 13.8 sigma from the truth; limits 0.00582 = max(1.25 x, +0.005) "
            "and 5 sigma)");
  // Without a sigma (an older results file) the size alone decides, as before issue 16.
  now.B_std = io::kSuiteNaN;
  EXPECT_TRUE(compare_with_baseline({now}, {base}, BaselineTolerances{}, false).regressed());
}

TEST(DriftRules, FitPercentDropsAreJudgedAgainstTheirNoise) {
  io::SuiteRow base = fleet_row("j1");
  base.samples = 200;
  base.fit_current_pct = 80.0;  // 20 points unexplained over 200 samples: sigma 1.0 point per run
  io::SuiteRow now = base;
  now.fit_current_pct = 78.0;  // -2 points = 1.4 sigma: noise
  EXPECT_FALSE(compare_with_baseline({now}, {base}, BaselineTolerances{}, false).regressed());
  now.fit_current_pct = 70.0;  // -10 points; sigma 1.5 now: 5.55 sigma combined, the limit 9.01 points
  auto c = compare_with_baseline({now}, {base}, BaselineTolerances{}, false);
  ASSERT_EQ(c.regressions.size(), 1u);
  EXPECT_EQ(c.regressions[0].field, "fit_current_pct");
  EXPECT_NE(c.regressions[0].why.find("fit_current_pct: 80.00 -> 70.00 (-10.0 points, 5.55 sigma of the noise; "
                                      "limits 0.5 points and 5 sigma = 9.01 points)"),
            std::string::npos)
      << c.regressions[0].why;
  // A clean channel keeps the 0.5-point floor.
  base.fit_position_pct = 99.5;
  now = base;
  now.fit_position_pct = 98.9;
  EXPECT_TRUE(compare_with_baseline({now}, {base}, BaselineTolerances{}, false).regressed());
  EXPECT_NEAR(fit_pct_sigma(80.0, 200), 1.0, 1e-12);
}

TEST(DriftRules, RowsWithoutEstimateColumnsLoadAndAreNotDriftChecked) {
  const io::SuiteRow r = fleet_row("j1");
  std::string csv = io::results_csv({r});
  // Drop the drift block's columns (no cell of this row holds a comma).
  std::string old;
  for (const auto& line : io::split(csv.substr(0, csv.size() - 1), '\n')) {
    const auto cells = io::split(line, ',');
    std::string kept;
    for (size_t k = 0; k < cells.size(); ++k)
      if (!io::is_estimate_column(io::suite_columns()[k])) kept += (kept.empty() ? "" : ",") + cells[k];
    old += kept + "\n";
  }
  const auto rows = io::parse_results_csv(old, "old.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_FALSE(rows[0].has_estimates);
  io::SuiteRow now = r;
  now.B *= 1.5;
  const auto c = compare_with_baseline({now}, rows, BaselineTolerances{}, false);
  EXPECT_FALSE(c.regressed());
  EXPECT_EQ(c.drift_compared, 0);
  ASSERT_EQ(c.drift_unchecked.size(), 1u);
  // Part of the block missing is still an error.
  const std::string partial = old.substr(0, old.find('\n')) + ",J_std\n";
  EXPECT_THROW(io::parse_results_csv(partial, "p.csv"), InputError);
}

TEST(DriftRules, FlagsOverTheManifestOverTheDefaults) {
  io::Suite s;
  EXPECT_DOUBLE_EQ(resolve_tolerances(&s, NAN, NAN).drift_sigma, 5.0);
  EXPECT_DOUBLE_EQ(resolve_tolerances(nullptr, NAN, NAN).drift_rel, 0.02);
  s.drift_sigma = 4.0;
  s.drift_rel = 0.05;
  EXPECT_DOUBLE_EQ(resolve_tolerances(&s, NAN, NAN).drift_sigma, 4.0);
  EXPECT_DOUBLE_EQ(resolve_tolerances(&s, NAN, NAN).drift_rel, 0.05);
  EXPECT_DOUBLE_EQ(resolve_tolerances(&s, 3.0, NAN).drift_sigma, 3.0);
  EXPECT_DOUBLE_EQ(resolve_tolerances(&s, NAN, 0.01).drift_rel, 0.01);
  EXPECT_THROW(resolve_tolerances(&s, -1.0, NAN), InputError);
  EXPECT_THROW(resolve_tolerances(&s, NAN, INFINITY), InputError);
}

TEST(DriftRules, NumbersForPeopleHaveFourSignificantDigits) {
  EXPECT_EQ(io::format_sig(1.48234e-3), "1.482e-3");
  EXPECT_EQ(io::format_sig(0.0138), "0.01380");
  EXPECT_EQ(io::format_sig(99.5234), "99.52");
  EXPECT_EQ(io::format_sig(2.5e5), "2.500e5");
  EXPECT_EQ(io::format_sig(-4.0e-7, 2), "-4.0e-7");
  EXPECT_EQ(io::format_sig(2.0e4), "20000");
  EXPECT_EQ(io::format_sig(20043.7), "20040");
  EXPECT_EQ(io::format_sig(80.0), "80.00");
  EXPECT_EQ(io::format_sig(0.0), "0.000");
}

}  // namespace
}  // namespace jointdyn::pipeline
