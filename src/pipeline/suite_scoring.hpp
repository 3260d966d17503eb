// jointdyn/pipeline/suite_scoring.hpp: judging suite results (`jointdyn bench`, issue 6): a fit
// against its dataset's truth, the summary over the rows, the accuracy-regression check against a
// stored baseline, and the join of shard results. The rows and their files are io/suite_results.hpp.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "io/suite.hpp"
#include "io/suite_results.hpp"

namespace jointdyn::pipeline {

//! The true values of the combinations identify::fit reports (b0, a1, a0, dc_gain, tau1, tau2;
//! formulas as in FitSummary::combinations), for records that determine them but not the parameters.
//! tau1, tau2 are absent when the poles are complex.
std::map<std::string, double> true_combinations(const io::SuiteTruth& truth);

//! Score a fit against the truth into row: max_rel_error = max |estimate - true| / |true| over the
//! checked quantities (truth.check, else every parameter f reports identifiable and, when some are
//! not, every combination it reports determined), max_rel_error_param, tolerance_rel and
//! truth_check (pass when max_rel_error <= tolerance_rel; fail when nothing could be compared).
void score_against_truth(const identify::FitSummary& f, const io::SuiteTruth& truth, double tolerance_rel,
                         io::SuiteRow* row);

//! Totals over the rows: counts per verdict, the lowest fit percent and the largest error.
io::SuiteSummary summarize(const std::vector<io::SuiteRow>& rows);

//! Accuracy-regression tolerances for --baseline. Times are never gated.
struct BaselineTolerances {
  //! A channel's fit percent may drop by at most this many percentage points.
  double fit_pct_drop = 0.5;
  //! max_rel_error may grow to at most max(rel_error_factor * base, base + rel_error_abs).
  double rel_error_factor = 1.25;
  double rel_error_abs = 0.005;
  //! A design objective may fall by at most this relative amount (of |base|, floor 1e-9).
  double design_objective_rel = 1e-3;
};

//! Compare the current rows with the baseline rows dataset by dataset. A regression is: truth
//! check pass -> fail, converged -> not, identifiable yes -> no, a channel's fit percent dropping
//! by more than fit_pct_drop, max_rel_error growing beyond its tolerance, a design that stops
//! succeeding or whose objective falls. sharded: baseline ids outside the run are not regressions.
io::BaselineComparison compare_with_baseline(const std::vector<io::SuiteRow>& current,
                                             const std::vector<io::SuiteRow>& baseline, const BaselineTolerances& tol,
                                             bool sharded);

//! Join shards: every row of every results CSV, sorted by id. A dataset id in two files is an
//! InputError naming both places (the shards overlap, or the same shard was given twice).
std::vector<io::SuiteRow> merge_results(const std::vector<std::string>& paths);

}  // namespace jointdyn::pipeline
