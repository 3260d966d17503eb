// tests/pipeline_scoring_test.cpp: the pieces of the suite runner on their own: the thread pool's
// stop-and-rethrow rule and the truth scoring of parameters and combinations.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>

#include "pipeline/suite_scoring.hpp"
#include "pipeline/thread_pool.hpp"

namespace jointdyn::pipeline {
namespace {

TEST(ThreadPool, EveryTaskRunsOnceAndDoneCallsAreSerialized) {
  for (int threads : {1, 2, 4}) {
    std::vector<int> ran(37, 0);
    std::vector<size_t> counts;
    std::set<size_t> finished;
    parallel_for(
        ran.size(), threads, [&](size_t i) { ++ran[i]; },
        [&](size_t i, size_t count) {
          counts.push_back(count);
          finished.insert(i);
        });
    for (size_t i = 0; i < ran.size(); ++i) EXPECT_EQ(ran[i], 1) << i << " with " << threads << " threads";
    ASSERT_EQ(counts.size(), ran.size());
    for (size_t k = 0; k < counts.size(); ++k) EXPECT_EQ(counts[k], k + 1);  // one at a time, in order
    EXPECT_EQ(finished.size(), ran.size());
  }
}

TEST(ThreadPool, TheLowestFailingTaskIsRethrownAndLaterOnesDoNotStart) {
  for (int threads : {1, 3}) {
    std::vector<int> ran(50, 0);
    try {
      parallel_for(ran.size(), threads, [&](size_t i) {
        ran[i] = 1;
        if (i == 5 || i == 7) throw std::runtime_error("task " + std::to_string(i));
      });
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 5") << threads << " threads";
    }
    // A task starts only while no task has failed; with 3 threads at most a few more run.
    int started = 0;
    for (int r : ran) started += r;
    EXPECT_LT(started, 20) << threads << " threads";
  }
}

io::SuiteTruth paper_truth() {
  io::SuiteTruth t;
  t.value = {0.001, 0.001, 2.5, 0.004, 0.1, 0.1};
  t.gear_ratio = 1.0;
  return t;
}

TEST(TruthScoring, CombinationsFollowTheTransferFunction) {
  const auto c = true_combinations(paper_truth());
  // G(s) = b0 / (s^2 + a1 s + a0): b0 = Kt/(J L), a1 = R/L + B/J, a0 = (B R + n Ke Kt)/(J L).
  EXPECT_DOUBLE_EQ(c.at("b0"), 0.1 / (0.001 * 0.004));
  EXPECT_DOUBLE_EQ(c.at("a1"), 2.5 / 0.004 + 1.0);
  EXPECT_DOUBLE_EQ(c.at("a0"), (0.001 * 2.5 + 0.01) / (0.001 * 0.004));
  EXPECT_DOUBLE_EQ(c.at("dc_gain"), 0.1 / (0.001 * 2.5 + 0.01));
  // Real poles: tau1 tau2 = 1/a0 and tau1 + tau2 = a1/a0.
  EXPECT_NEAR(c.at("tau1") * c.at("tau2"), 1.0 / c.at("a0"), 1e-12 / c.at("a0"));
  EXPECT_NEAR(c.at("tau1") + c.at("tau2"), c.at("a1") / c.at("a0"), 1e-9 * c.at("a1") / c.at("a0"));
  EXPECT_GT(c.at("tau1"), c.at("tau2"));
}

TEST(TruthScoring, IdentifiableParametersAreScoredElseTheDeterminedCombinations) {
  const io::SuiteTruth t = paper_truth();
  identify::FitSummary f;
  f.params = t.value;
  f.params[identify::kB] *= 1.03;  // 3 % off
  f.identifiable.fill(true);
  f.all_identifiable = true;
  io::SuiteRow row;
  score_against_truth(f, t, 0.05, &row);
  EXPECT_NEAR(row.max_rel_error, 0.03, 1e-12);
  EXPECT_EQ(row.max_rel_error_param, "B");
  EXPECT_EQ(row.truth_check, "pass");
  EXPECT_DOUBLE_EQ(row.tolerance_rel, 0.05);

  // L not identifiable: not scored; the determined combination b0 is, against its true value.
  f.identifiable[identify::kL] = false;
  f.all_identifiable = false;
  f.params[identify::kL] *= 10.0;
  const double b0 = true_combinations(t).at("b0");
  f.combinations.push_back({});
  f.combinations.back().name = "b0";
  f.combinations.back().value = 1.2 * b0;
  f.combinations.back().determined = true;
  io::SuiteRow row2;
  score_against_truth(f, t, 0.05, &row2);
  EXPECT_NEAR(row2.max_rel_error, 0.2, 1e-12);
  EXPECT_EQ(row2.max_rel_error_param, "b0");
  EXPECT_EQ(row2.truth_check, "fail");

  // A stated check list scores exactly those parameters, identifiable or not.
  io::SuiteTruth only_l = t;
  only_l.check = {identify::kL};
  io::SuiteRow row3;
  score_against_truth(f, only_l, 0.05, &row3);
  EXPECT_NEAR(row3.max_rel_error, 9.0, 1e-12);
  EXPECT_EQ(row3.max_rel_error_param, "L");
}

}  // namespace
}  // namespace jointdyn::pipeline
