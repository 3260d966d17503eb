// tests/pipeline_suite_test.cpp: running benchmark suites (issue 6): shards, running over threads,
// truth scoring, merging shard results and the baseline check.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "design/optimize.hpp"
#include "io/data/suite.hpp"
#include "io/data/suite_results.hpp"
#include "pipeline/suite.hpp"
#include "pipeline/suite_scoring.hpp"
#include "pipeline/thread_pool.hpp"
#include "suite_util.hpp"

namespace jointdyn::pipeline {
namespace {

using io::load_suite;
using io::Suite;
using io::SuiteDataset;
using io::SuiteRow;
using io::SuiteSummary;
using test::sample_row;
using test::temp_dir;

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

//! The InputError's message, or "" when f does not throw one.
template <typename F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> cells_without_time(const SuiteRow& r) {
  std::vector<std::string> c = io::row_cells(r);
  const auto& names = io::suite_columns();
  std::vector<std::string> out;
  for (size_t i = 0; i < c.size(); ++i)
    if (!io::is_timing_column(names[i])) out.push_back(c[i]);
  return out;
}

// One suite over all the run tests: five synthetic datasets with known truth.
class SuiteRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(temp_dir());
    for (const auto& d : test::small_suite()) test::write_dataset(*dir_, d);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string* dir_;
};
std::string* SuiteRun::dir_ = nullptr;

TEST(SuiteShard, ParsesIOverNAndRejectsTheRest) {
  const Shard s = parse_shard("2/3");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 3);
  for (const std::string bad : {"0/3", "4/3", "3", "a/b", "1.5/3", "1/0", "-1/2", ""}) {
    const std::string e = input_error([&] { parse_shard(bad); });
    EXPECT_NE(e.find("--shard"), std::string::npos) << "'" << bad << "' gave: " << e;
  }
}

TEST(SuiteShard, ShardsAreDisjointCoverTheSuiteAndBalance) {
  std::vector<SuiteDataset> all;
  for (int i = 0; i < 11; ++i) all.push_back(SuiteDataset{"ds" + std::to_string((i * 7) % 11), {}, "", "", NAN, ""});
  for (int n = 1; n <= 5; ++n) {
    std::multiset<std::string> seen;
    size_t lo = all.size(), hi = 0;
    for (int i = 1; i <= n; ++i) {
      const auto part = select_shard(all, Shard{i, n});
      lo = std::min(lo, part.size());
      hi = std::max(hi, part.size());
      for (const auto& d : part) seen.insert(d.id);
      // Deterministic: the same call gives the same part, whatever the input order.
      std::vector<SuiteDataset> reversed(all.rbegin(), all.rend());
      const auto again = select_shard(reversed, Shard{i, n});
      ASSERT_EQ(again.size(), part.size());
      for (size_t k = 0; k < part.size(); ++k) EXPECT_EQ(again[k].id, part[k].id);
    }
    EXPECT_EQ(seen.size(), all.size()) << n << " shards";
    for (const auto& d : all) EXPECT_EQ(seen.count(d.id), 1u) << d.id << " in " << n << " shards";
    EXPECT_LE(hi - lo, 1u) << n << " shards";
  }
}

TEST_F(SuiteRun, SmallSuiteRecoversEveryTruthWithinTolerance) {
  const Suite s = load_suite(*dir_);
  ASSERT_EQ(s.datasets.size(), 5u);
  SuiteOptions o;
  o.jobs = 2;
  const auto rows = run_suite(s.datasets, o);
  ASSERT_EQ(rows.size(), 5u);
  const auto truth = test::small_suite();
  for (size_t i = 0; i < rows.size(); ++i) {
    const SuiteRow& r = rows[i];
    SCOPED_TRACE(r.id);
    EXPECT_EQ(r.id, truth[i].id);
    EXPECT_EQ(r.samples, 2001);
    EXPECT_EQ(r.status, "converged");
    EXPECT_EQ(r.identifiable, "yes");
    EXPECT_EQ(r.truth_check, "pass");
    EXPECT_DOUBLE_EQ(r.tolerance_rel, 0.05);
    EXPECT_LT(r.max_rel_error, 0.05);
    EXPECT_FALSE(r.max_rel_error_param.empty());
    // The estimates themselves, against the joint that generated the record.
    EXPECT_NEAR(r.J, truth[i].joint.total_inertia_kg_m2, 0.05 * truth[i].joint.total_inertia_kg_m2);
    EXPECT_NEAR(r.B, truth[i].joint.total_damping_Nms_per_rad, 0.05 * truth[i].joint.total_damping_Nms_per_rad);
    EXPECT_NEAR(r.R, 2.5, 0.05 * 2.5);
    EXPECT_NEAR(r.Kt, 0.1, 0.05 * 0.1);
    // 1e-4 rad of noise on a position swinging over tenths of a radian: fit near 100 %.
    EXPECT_GT(r.fit_position_pct, 99.0);
    EXPECT_LE(r.fit_position_pct, 100.0);
    EXPECT_GT(r.fit_current_pct, 90.0);
    EXPECT_TRUE(std::isnan(r.fit_velocity_pct));  // no velocity channel recorded
    EXPECT_GT(r.iterations, 0);
    EXPECT_GT(r.time_s, 0.0);
    EXPECT_FALSE(r.failed());
  }
  const SuiteSummary sum = summarize(rows);
  EXPECT_EQ(sum.datasets, 5);
  EXPECT_EQ(sum.truth_pass, 5);
  EXPECT_EQ(sum.failed, 0);
  EXPECT_EQ(sum.samples, 5 * 2001);
}

TEST_F(SuiteRun, OneJobAndTwoJobsGiveIdenticalRows) {
  const Suite s = load_suite(*dir_);
  SuiteOptions one, two;
  one.jobs = 1;
  two.jobs = 2;
  // Reversed input order too: rows come back sorted by id either way.
  std::vector<SuiteDataset> reversed(s.datasets.rbegin(), s.datasets.rend());
  const auto a = run_suite(s.datasets, one);
  const auto b = run_suite(reversed, two);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(cells_without_time(a[i]), cells_without_time(b[i])) << a[i].id;
}

TEST_F(SuiteRun, TightToleranceFailsTheTruthCheck) {
  Suite s = load_suite(*dir_);
  s.datasets.resize(1);
  s.datasets[0].tolerance_rel = 1e-9;  // the manifest's tolerance overrides the truth file's
  const auto rows = run_suite(s.datasets, SuiteOptions{});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].truth_check, "fail");
  EXPECT_GT(rows[0].max_rel_error, 1e-9);
  EXPECT_TRUE(rows[0].failed());
}

//! The message of the one dataset's error row ("" when it is not an error).
std::string error_row(const std::vector<SuiteDataset>& datasets) {
  const auto rows = run_suite(datasets, SuiteOptions{});
  if (rows.size() != 1 || rows[0].status != "error") return "";
  return rows[0].message;
}

TEST(SuiteRunErrors, BadMeasurementCellIsAnErrorRowWithFileLineAndColumn) {
  const std::string d = temp_dir();
  std::string csv = "time_s,voltage_V,position_rad\n";
  for (int k = 0; k < 10; ++k) csv += std::to_string(k * 0.001) + ",1," + (k == 6 ? "1.2.3" : "0") + "\n";
  write(d + "/bad.csv", csv);
  const Suite s = load_suite(d);
  const std::string e = error_row(s.datasets);
  EXPECT_NE(e.find(d + "/bad.csv:8"), std::string::npos) << e;
  EXPECT_NE(e.find("position_rad"), std::string::npos) << e;

  write(d + "/bad.csv", "time_s,position_rad\n0,0\n0.1,0\n0.2,0\n");
  const std::string e2 = error_row(load_suite(d).datasets);
  EXPECT_NE(e2.find(d + "/bad.csv:1"), std::string::npos) << e2;
  EXPECT_NE(e2.find("voltage_V"), std::string::npos) << e2;
}

TEST(SuiteRunErrors, UnknownConfigKeyIsReportedAtItsLine) {
  const std::string d = temp_dir();
  test::SyntheticDataset ds;
  ds.id = "j";
  ds.joint = test::joint_of(0.001, 0.001);
  ds.duration_s = 0.05;
  test::write_dataset(d, ds);
  write(d + "/j.yaml", "identify:\n  starts: 2\n  start: 3\n");
  const std::string e = error_row(load_suite(d).datasets);
  EXPECT_NE(e.find(d + "/j.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'starts'"), std::string::npos) << e;
}

TEST(SuiteRunDesign, DesignOnTheFittedJointMatchesTheDesignOnTheTrueJoint) {
  const std::string d = temp_dir();
  test::SyntheticDataset ds;
  ds.id = "paper_I";
  ds.joint = test::joint_of(0.001, 0.001);
  test::write_dataset(d, ds);
  // The dataset's config: start values from a joint: section, and a design: section (B free).
  write(d + "/paper_I.yaml",
        "joint: {inertia_kg_m2: 0.002, damping_Nms_per_rad: 0.002, resistance_ohm: 2, inductance_H: 0.003,\n"
        "        torque_constant_Nm_per_A: 0.08, back_emf_V_s_per_rad: 0.08}\n"
        "design:\n  vary: {B: [1.0e-5, 10]}\n  objective: peak:kv\n  preset: classic\n");
  const auto rows = run_suite(load_suite(d).datasets, SuiteOptions{});
  ASSERT_EQ(rows.size(), 1u);
  const SuiteRow& r = rows[0];
  EXPECT_EQ(r.truth_check, "pass");
  ASSERT_EQ(r.design_status, "converged") << r.design_x;
  EXPECT_EQ(r.design_objective_name.rfind("peak", 0), 0u) << r.design_objective_name;
  ASSERT_EQ(r.design_x.rfind("B=", 0), 0u) << r.design_x;
  const double B_fit = std::stod(r.design_x.substr(2));

  // The same search on the joint that generated the record.
  design::DesignProblem p;
  p.joint = ds.joint;
  p.variables = {{"B", 1e-5, 10.0, {}}};
  p.objective = design::ObjectiveKind::PeakKv;
  design::ConstraintSettings cs;
  cs.preset = "classic";
  ASSERT_TRUE(design::build_constraints(cs, &p.constraints, nullptr));
  const design::DesignSummary truth = design::optimize(p);
  ASSERT_TRUE(truth.ok()) << truth.message;
  // The fit is within 5 % per parameter, so the designed damping lands within 10 % of the truth's.
  EXPECT_NEAR(B_fit, truth.x[0], 0.1 * truth.x[0]) << "fitted " << r.design_x << " vs true B=" << truth.x[0];
  EXPECT_NEAR(r.design_objective, truth.objective, 1.0) << "dB";
}

TEST(SuiteResults, MergeJoinsShardsAndRejectsOverlap) {
  const std::string d = temp_dir();
  write(d + "/1.csv", io::results_csv({sample_row("c"), sample_row("a")}));
  write(d + "/2.csv", io::results_csv({sample_row("b")}));
  const auto m = merge_results({d + "/2.csv", d + "/1.csv"});
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].id, "a");
  EXPECT_EQ(m[1].id, "b");
  EXPECT_EQ(m[2].id, "c");
  const std::string e = input_error([&] { merge_results({d + "/1.csv", d + "/2.csv", d + "/1.csv"}); });
  EXPECT_NE(e.find("dataset 'a'"), std::string::npos) << e;
  EXPECT_NE(e.find(d + "/1.csv"), std::string::npos) << e;
}

TEST(SuiteBaseline, FlagsRegressionsBeyondToleranceOnly) {
  const BaselineTolerances tol;
  const std::vector<SuiteRow> base{sample_row("a"), sample_row("b"), sample_row("c")};
  // Identical results: nothing to report.
  auto c = compare_with_baseline(base, base, tol, false);
  EXPECT_EQ(c.compared, 3);
  EXPECT_FALSE(c.regressed());
  EXPECT_TRUE(c.improvements.empty());

  std::vector<SuiteRow> cur = base;
  cur[0].fit_position_pct -= 0.4;  // within 0.5 points
  cur[0].max_rel_error = 0.0124;   // within 1.25 x 0.01
  cur[0].time_s = 100.0;           // times are never gated
  c = compare_with_baseline(cur, base, tol, false);
  EXPECT_FALSE(c.regressed());

  cur[0].fit_position_pct = base[0].fit_position_pct - 0.6;  // beyond 0.5 points
  cur[1].max_rel_error = 0.0151;                            // beyond max(0.0125, 0.015)
  cur[2].truth_check = "fail";
  c = compare_with_baseline(cur, base, tol, false);
  ASSERT_TRUE(c.regressed());
  ASSERT_EQ(c.regressions.size(), 3u);
  EXPECT_EQ(c.regressions[0].id, "a");
  EXPECT_EQ(c.regressions[0].field, "fit_position_pct");
  EXPECT_EQ(c.regressions[1].id, "b");
  EXPECT_EQ(c.regressions[1].field, "max_rel_error");
  EXPECT_EQ(c.regressions[2].field, "truth_check");

  // A dataset missing from an unsharded run is a regression; from a shard it is not.
  const std::vector<SuiteRow> partial{base[0], base[1]};
  EXPECT_TRUE(compare_with_baseline(partial, base, tol, false).regressed());
  c = compare_with_baseline(partial, base, tol, true);
  EXPECT_FALSE(c.regressed());
  EXPECT_EQ(c.missing_ids, std::vector<std::string>{"c"});

  // Better results are reported as improvements, not regressions.
  cur = base;
  cur[0].max_rel_error = 0.001;
  cur[1].identifiable = "no";
  c = compare_with_baseline(cur, base, tol, false);
  ASSERT_EQ(c.improvements.size(), 1u);
  EXPECT_EQ(c.improvements[0].field, "max_rel_error");
  ASSERT_EQ(c.regressions.size(), 1u);
  EXPECT_EQ(c.regressions[0].field, "identifiable");

  // A design whose objective falls by more than 0.1 % regresses.
  std::vector<SuiteRow> dbase{sample_row("a")};
  dbase[0].design_status = "converged";
  dbase[0].design_objective = 400.0;
  cur = dbase;
  cur[0].design_objective = 399.7;  // 0.075 %
  EXPECT_FALSE(compare_with_baseline(cur, dbase, tol, false).regressed());
  cur[0].design_objective = 399.0;  // 0.25 %
  EXPECT_TRUE(compare_with_baseline(cur, dbase, tol, false).regressed());
  cur[0].design_status = "infeasible";
  cur[0].design_objective = 400.0;
  EXPECT_TRUE(compare_with_baseline(cur, dbase, tol, false).regressed());
}

}  // namespace
}  // namespace jointdyn::pipeline
