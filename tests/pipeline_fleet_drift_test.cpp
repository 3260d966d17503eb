// tests/pipeline_fleet_drift_test.cpp: drift between runs on a generated fleet (issue 16 items 1
// and 6): 4 motor types x 3 joints, encoder counts and ADC current, no truth files. A +15 % drift of
// one joint's B is a regression with field "B" on that joint only; ten fault-free months (fresh
// noise) against the baseline raise nothing. The tables the closing note quotes are printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

#include "cli_util.hpp"
#include "fleet_util.hpp"
#include "io/data/suite.hpp"
#include "io/data/suite_results.hpp"
#include "pipeline/suite.hpp"
#include "pipeline/suite_scoring.hpp"

namespace jointdyn::pipeline {
namespace {

//! One month of the fleet, fitted, and its rows written and read back as a results file would be.
std::vector<io::SuiteRow> run_month(const std::vector<test::FleetJoint>& fleet, unsigned month,
                                    const std::map<std::string, double>& damping_scale = {}) {
  const std::string dir = test::temp_dir();
  test::write_fleet_month(dir, fleet, month, damping_scale);
  SuiteOptions opt;
  opt.jobs = 2;
  const auto rows = run_suite(io::load_suite(dir).datasets, opt);
  return io::parse_results_csv(io::results_csv(rows), dir + "/results.csv");
}

class FleetDrift : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fleet_ = new std::vector<test::FleetJoint>(test::make_fleet(4, 3));
    baseline_ = new std::vector<io::SuiteRow>(run_month(*fleet_, 0));
  }
  static void TearDownTestSuite() {
    delete fleet_;
    delete baseline_;
  }
  static std::vector<test::FleetJoint>* fleet_;
  static std::vector<io::SuiteRow>* baseline_;
};
std::vector<test::FleetJoint>* FleetDrift::fleet_ = nullptr;
std::vector<io::SuiteRow>* FleetDrift::baseline_ = nullptr;

TEST_F(FleetDrift, TheBaselineDeterminesEveryParameterWithItsSigma) {
  ASSERT_EQ(baseline_->size(), 12u);
  for (const auto& r : *baseline_) {
    SCOPED_TRACE(r.id);
    EXPECT_EQ(r.status, "converged");
    EXPECT_EQ(r.truth_check, "none");
    EXPECT_TRUE(r.has_estimates);
    for (const auto& e : io::row_estimates(r)) {
      if (!e.determined) continue;
      EXPECT_TRUE(std::isfinite(e.value)) << e.name;
      EXPECT_GT(e.stddev, 0.0) << e.name;
      EXPECT_LT(e.stddev, 0.05 * std::abs(e.value)) << e.name;  // well determined by 2001 samples
    }
    EXPECT_NE((" " + r.determined + " ").find(" B "), std::string::npos) << r.determined;
  }
}

TEST_F(FleetDrift, APlus15PercentDriftOfOneJointsDampingIsFlaggedAsBOnThatJointOnly) {
  const std::string faulty = "m2_2";
  const auto now = run_month(*fleet_, 1, {{faulty, 1.15}});
  const io::BaselineComparison c = compare_with_baseline(now, *baseline_, BaselineTolerances{}, false);
  EXPECT_TRUE(c.regressed());
  EXPECT_EQ(c.drift_compared, 12);
  EXPECT_TRUE(c.drift_unchecked.empty());
  std::set<std::string> fields;
  for (const auto& f : c.regressions) {
    EXPECT_EQ(f.id, faulty) << f.field << ": " << f.why;
    fields.insert(f.field);
  }
  ASSERT_TRUE(fields.count("B")) << "no regression on B";
  for (const auto& f : c.regressions)
    if (f.field == "B") {
      EXPECT_NEAR(f.rel, 0.15, 0.03) << f.why;
      EXPECT_GT(f.z, 5.0) << f.why;
      EXPECT_EQ(f.why.rfind("B: ", 0), 0u) << f.why;
      EXPECT_NE(f.why.find(" sigma; limits 2 % and 5 sigma)"), std::string::npos) << f.why;
      std::printf("  regression: %s %s\n", f.id.c_str(), f.why.c_str());
    }

  // The table for the closing note: every estimate of the faulty joint, and the largest change
  // among the clean ones.
  std::printf("  %-8s %-8s %12s %12s %9s %8s\n", "joint", "field", "baseline", "now", "rel %", "z");
  const io::DriftEntry* clean_z = nullptr;
  const io::DriftEntry* clean_rel = nullptr;
  std::vector<io::DriftEntry> all;
  for (size_t i = 0; i < now.size(); ++i)
    for (const auto& d : drift_between((*baseline_)[i], now[i])) all.push_back(d);
  for (const auto& d : all) {
    if (d.id == faulty) {
      std::printf("  %-8s %-8s %12s %12s %+9.2f %+8.2f\n", d.id.c_str(), d.field.c_str(),
                  io::format_sig(d.baseline).c_str(), io::format_sig(d.current).c_str(), 100 * d.rel, d.z);
    } else {
      if (!clean_z || std::abs(d.z) > std::abs(clean_z->z)) clean_z = &d;
      if (!clean_rel || std::abs(d.rel) > std::abs(clean_rel->rel)) clean_rel = &d;
    }
  }
  ASSERT_TRUE(clean_z && clean_rel);
  for (const io::DriftEntry* d : {clean_z, clean_rel})
    std::printf("  clean max %s: %s %s rel %+.2f %%, z %+.2f\n", d == clean_z ? "|z|  " : "|rel|", d->id.c_str(),
                d->field.c_str(), 100 * d->rel, d->z);
}

TEST_F(FleetDrift, TenFaultFreeMonthsRaiseNoRegression) {
  int false_alarms = 0;
  double max_z = 0, max_rel = 0, max_fit_drop = 0;
  std::printf("  %-6s %-12s %-24s %-24s\n", "month", "regressions", "largest |z| (rel)", "largest |rel| (z)");
  for (unsigned month = 1; month <= 10; ++month) {
    const auto now = run_month(*fleet_, month);
    const io::BaselineComparison c = compare_with_baseline(now, *baseline_, BaselineTolerances{}, false);
    for (const auto& f : c.regressions) ADD_FAILURE() << "month " << month << ": " << f.id << " " << f.why;
    false_alarms += static_cast<int>(c.regressions.size());
    std::optional<io::DriftEntry> bz, br;
    for (size_t i = 0; i < now.size(); ++i) {
      for (const auto& d : drift_between((*baseline_)[i], now[i])) {
        if (!bz || std::abs(d.z) > std::abs(bz->z)) bz = d;
        if (!br || std::abs(d.rel) > std::abs(br->rel)) br = d;
      }
      for (const auto& [b, r] : {std::pair<double, double>{(*baseline_)[i].fit_position_pct, now[i].fit_position_pct},
                                 {(*baseline_)[i].fit_current_pct, now[i].fit_current_pct}})
        max_fit_drop = std::max(max_fit_drop, b - r);
    }
    ASSERT_TRUE(bz && br);
    max_z = std::max(max_z, std::abs(bz->z));
    max_rel = std::max(max_rel, std::abs(br->rel));
    char a[64], b[64];
    std::snprintf(a, sizeof a, "%s %s %.2f (%+.2f %%)", bz->id.c_str(), bz->field.c_str(), std::abs(bz->z),
                  100 * bz->rel);
    std::snprintf(b, sizeof b, "%s %s %+.2f %% (%.2f)", br->id.c_str(), br->field.c_str(), 100 * br->rel,
                  std::abs(br->z));
    std::printf("  %-6u %-12zu %-24s %-24s\n", month, c.regressions.size(), a, b);
  }
  std::printf("  false alarms over 10 months: %d; largest |z| %.2f, largest |rel| %.2f %%, largest fit%% drop %.3f\n",
              false_alarms, max_z, 100 * max_rel, max_fit_drop);
  EXPECT_EQ(false_alarms, 0);
}

}  // namespace
}  // namespace jointdyn::pipeline
