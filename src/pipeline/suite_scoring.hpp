// jointdyn/pipeline/suite_scoring.hpp: judging suite results (`jointdyn bench`, issue 6): a fit
// against its dataset's truth, the summary over the rows, the accuracy-regression check against a
// stored baseline, and the join of shard results. The rows and their files are io/data/suite_results.hpp.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "io/data/suite.hpp"
#include "io/data/suite_results.hpp"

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

//! The drift block of the row from the fit: each parameter's and combination's standard
//! deviation, the combinations' values, and `determined` (identifiable parameters, then the
//! combinations the fit reports determined).
void record_estimates(const identify::FitSummary& f, io::SuiteRow* row);

//! Regression tolerances for --baseline (issue 16). A change is a regression only when it is beyond
//! both a practical size and `drift_sigma` standard deviations, so fresh noise on an unchanged
//! joint raises nothing and a significant but tiny change does not either. Times are never gated.
struct BaselineTolerances {
  //! Drift of an estimate both runs determine (J, B, R, L, Kt, Ke, b0, a1, a0, dc_gain, tau1, tau2):
  //! a regression when |z| > drift_sigma, z = change / sqrt(sigma_now^2 + sigma_base^2), and
  //! |change| / |base| > drift_rel. Also the sigma threshold of the fit-percent and truth rules.
  double drift_sigma = 5.0;
  double drift_rel = 0.02;
  //! A channel's fit percent: a regression when it drops by more than fit_pct_drop points and by
  //! more than drift_sigma times its noise sigma (fit_pct_sigma of both runs combined).
  double fit_pct_drop = 0.5;
  //! max_rel_error: a regression when it grows beyond max(rel_error_factor * base, base +
  //! rel_error_abs) and the estimate it names is more than drift_sigma of its own sigma from the truth.
  double rel_error_factor = 1.25;
  double rel_error_abs = 0.005;
  //! A design objective may fall by at most this relative amount (of |base|, floor 1e-9).
  double design_objective_rel = 1e-3;
  bool IsValid(std::string* error) const;
};

//! The tolerances of a run: the defaults above, then a manifest's defaults: drift_sigma /
//! drift_rel (suite may be null: --merge), then the flags (NaN: not given). InputError naming the
//! flag when a value is not a finite number > 0.
BaselineTolerances resolve_tolerances(const io::Suite* suite, double flag_drift_sigma, double flag_drift_rel);

//! Every estimate both rows determine, with finite values: rel = (now - base) / |base| and
//! z = (now - base) / sqrt(sigma_now^2 + sigma_base^2) (a missing sigma counts as 0; z = +-inf
//! when neither has one, so only the relative change decides). Empty when a row has no estimates.
std::vector<io::DriftEntry> drift_between(const io::SuiteRow& baseline, const io::SuiteRow& current);

//! Standard deviation of a channel's fit percent from the noise alone: the unexplained part
//! d = 100 - fit_pct is a residual norm, whose relative spread over N samples is 1/sqrt(2 N).
double fit_pct_sigma(double fit_pct, long samples);

//! Compare the current rows with the baseline rows dataset by dataset. A regression is: truth
//! check pass -> fail, converged -> not, identifiable yes -> no, a channel's fit percent or
//! max_rel_error or an estimate beyond the tolerances above, a design that stops succeeding or
//! whose objective falls. sharded: baseline ids outside the run are not regressions.
io::BaselineComparison compare_with_baseline(const std::vector<io::SuiteRow>& current,
                                             const std::vector<io::SuiteRow>& baseline, const BaselineTolerances& tol,
                                             bool sharded);

//! Join shards: every row of every results CSV, sorted by id. A dataset id in two files is an
//! InputError naming both places (the shards overlap, or the same shard was given twice).
std::vector<io::SuiteRow> merge_results(const std::vector<std::string>& paths);

}  // namespace jointdyn::pipeline
