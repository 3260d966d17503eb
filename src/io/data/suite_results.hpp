// jointdyn/io/data/suite_results.hpp: the rows of a benchmark suite (`jointdyn bench`, issue 6), their
// CSV form (written by --out, read back by --merge and --baseline) and the JSON of a row, the
// summary and the baseline comparison. Rows are always sorted by dataset id, so a run, its shards
// merged, and a run with any --jobs give the same table (times aside). Computing the summary and
// the comparison, and merging shards, is pipeline/suite_scoring.hpp.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "io/writers/output.hpp"

namespace jointdyn::io {

constexpr double kSuiteNaN = std::numeric_limits<double>::quiet_NaN();

//! One dataset's result. Numbers are NaN (an empty CSV cell) when not computed or not applicable.
struct SuiteRow {
  std::string id;                  //!< dataset id (unique in a suite; the sort key)
  std::string data;                //!< measurement file(s), ' '-separated, as given
  long samples = 0;                //!< time samples over all records, plus frequency points
  std::string status;              //!< fit status: converged | no_convergence | numerical_failure, or error
  //! status error: why the dataset could not be read or fitted ("file:line: ..."), else empty.
  std::string message;
  //! What the run noticed without failing, "; "-separated: uninformative channels dropped before
  //! the fit, outliers in the residuals after it (identify/record_checks.hpp). Empty: none.
  std::string warnings;
  double fit_position_pct = kSuiteNaN;  //!< 100 (1 - ||y - yhat|| / ||y - mean y||) over all records
  double fit_velocity_pct = kSuiteNaN;
  double fit_current_pct = kSuiteNaN;
  double max_rel_error = kSuiteNaN;     //!< max |p - p_true| / |p_true| over the checked quantities
  std::string max_rel_error_param;      //!< which: J, B, R, L, Kt, Ke, or a combination (b0, a1, a0, ...)
  double tolerance_rel = kSuiteNaN;     //!< the dataset's stated tolerance on max_rel_error
  std::string truth_check;              //!< pass | fail | none (no truth file)
  std::string identifiable;             //!< yes | no
  std::string undetermined;             //!< names of undetermined parameters, ' '-separated
  int iterations = -1;
  int starts = 0;
  double reduced_chi2 = kSuiteNaN;
  std::string termination;              //!< Ceres's termination of the best start
  double J = kSuiteNaN, B = kSuiteNaN, R = kSuiteNaN, L = kSuiteNaN, Kt = kSuiteNaN, Ke = kSuiteNaN;  //!< SI
  std::string design_status;            //!< empty: no design asked; else design::to_string(status)
  double design_objective = kSuiteNaN;  //!< dB or rad/s (design_objective_name says which)
  std::string design_objective_name;
  std::string design_x;                 //!< "B=0.00123 n=10"
  double time_s = kSuiteNaN;            //!< wall time of this dataset (reported, never compared)
  // Standard deviations of the estimates and the combinations, for drift between runs (issue 16).
  // The last columns of the CSV; a file without them still loads (has_estimates false).
  double J_std = kSuiteNaN, B_std = kSuiteNaN, R_std = kSuiteNaN, L_std = kSuiteNaN;  //!< 1 sigma, SI
  double Kt_std = kSuiteNaN, Ke_std = kSuiteNaN;
  double b0 = kSuiteNaN, b0_std = kSuiteNaN, a1 = kSuiteNaN, a1_std = kSuiteNaN;  //!< identify::Combination
  double a0 = kSuiteNaN, a0_std = kSuiteNaN, dc_gain = kSuiteNaN, dc_gain_std = kSuiteNaN;
  double tau1 = kSuiteNaN, tau1_std = kSuiteNaN, tau2 = kSuiteNaN, tau2_std = kSuiteNaN;
  std::string determined;  //!< parameters and combinations the data determine, ' '-separated ("J B ... b0 a1")
  //! data_fingerprint() of the data files when the row was made, so --resume refits a dataset
  //! whose files changed since ("" in files written before it existed: not checked).
  std::string data_fingerprint;
  bool has_estimates = true;  //!< false when read from a results file without the columns above

  //! A failed truth check, a fit that did not converge, a failed design, or an error.
  bool failed() const;
  //! The dataset could not be read or fitted (status error or numerical_failure).
  bool errored() const { return status == "error" || status == "numerical_failure"; }
  //! warnings split at "; ".
  std::vector<std::string> warning_list() const;
};

//! A design status that counts as success: converged, max_evaluations or roundoff_limited.
bool design_succeeded(const std::string& design_status);

//! The CSV header, in column order (stable: scripts and --merge rely on it).
const std::vector<std::string>& suite_columns();
//! "SIZE:HASH" of each file (FNV-1a 64 of its bytes, hex), ' '-separated; "-" for a file that
//! cannot be read. What --resume compares to tell a changed dataset.
std::string data_fingerprint(const std::vector<std::string>& paths);

//! Columns a results file may lack (written before they existed: message, warnings,
//! data_fingerprint): read as empty.
bool is_optional_column(const std::string& name);
//! The separator of SuiteRow::warnings.
constexpr const char* kWarningSeparator = "; ";
//! Columns that are timings: reported, never compared (time_s).
bool is_timing_column(const std::string& name);

//! Columns holding the estimates' sigma, the combinations and `determined` (the drift block).
bool is_estimate_column(const std::string& name);

//! One estimated quantity of a row: a parameter (J, B, R, L, Kt, Ke) or a combination (b0, a1,
//! a0, dc_gain, tau1, tau2), its standard deviation and whether the data determine it.
struct RowEstimate {
  std::string name;
  double value = kSuiteNaN;
  double stddev = kSuiteNaN;
  bool determined = false;
};
//! The twelve quantities of a row in that order (determined from the row's `determined` list).
std::vector<RowEstimate> row_estimates(const SuiteRow& r);

//! A number for people: `sig` significant digits (trailing zeros kept: 0.5000), scientific as
//! 1.482e-3 below 0.01 or from 1e5.
std::string format_sig(double v, int sig = 4);

//! Cells of a row in suite_columns() order (round-trip number formatting; NaN as "").
std::vector<std::string> row_cells(const SuiteRow& r);
//! The CSV text: header, then rows sorted by id.
std::string results_csv(std::vector<SuiteRow> rows);
//! Parse results CSV text; InputError "file:line: column 'x': ..." on a bad header or cell.
std::vector<SuiteRow> parse_results_csv(const std::string& text, const std::string& path);
std::vector<SuiteRow> read_results_csv(const std::string& path);

//! Sort rows by id and reject duplicate ids (InputError naming the id).
void sort_rows(std::vector<SuiteRow>* rows);

//! Totals over the rows (pipeline::summarize computes it).
struct SuiteSummary {
  int datasets = 0;
  int with_truth = 0;
  int truth_pass = 0;
  int truth_fail = 0;
  int converged = 0;
  int identifiable = 0;
  int designs = 0;
  int designs_ok = 0;
  int failed = 0;              //!< datasets that failed: failed() rows, and baseline regressions (set by pipeline::run_bench)
  int errors = 0;              //!< rows that could not be read or fitted (errored())
  int regressed = 0;           //!< datasets with a baseline regression (incl. baseline ids missing from an unsharded run)
  int with_warnings = 0;       //!< rows with warnings
  long samples = 0;
  double min_fit_pct = kSuiteNaN;     //!< lowest fit percent over all rows and channels
  std::string min_fit_id;
  double worst_rel_error = kSuiteNaN; //!< largest max_rel_error
  std::string worst_rel_error_id;
  double cpu_time_s = 0.0;            //!< sum of per-dataset times
};

struct BaselineFinding {
  std::string id;
  std::string field;
  std::string baseline, current;  //!< full precision (JSON)
  std::string why;  //!< for people: "B: 1.482e-3 -> 1.705e-3 (+15.1 %, 21.3 sigma; limits 2 % and 5 sigma)"
  double rel = kSuiteNaN;  //!< relative change (current - baseline) / |baseline|, when numeric
  double z = kSuiteNaN;    //!< the change in standard deviations, when known
};

//! The change of one estimate between the baseline and this run (pipeline::drift_between).
struct DriftEntry {
  std::string id, field;
  double baseline = kSuiteNaN, current = kSuiteNaN;
  double baseline_std = kSuiteNaN, current_std = kSuiteNaN;
  double rel = kSuiteNaN;  //!< (current - baseline) / |baseline|
  double z = kSuiteNaN;    //!< (current - baseline) / sqrt(current_std^2 + baseline_std^2); inf when no sigma
};

//! The outcome of pipeline::compare_with_baseline.
struct BaselineComparison {
  int compared = 0;                        //!< ids in both
  std::vector<BaselineFinding> regressions;
  std::vector<BaselineFinding> improvements;  //!< informative only
  std::vector<std::string> new_ids;        //!< in the run, not in the baseline
  std::vector<std::string> missing_ids;    //!< in the baseline, not in the run
  bool missing_is_regression = false;      //!< true for an unsharded run
  int drift_compared = 0;                  //!< datasets whose estimates were compared
  std::vector<std::string> drift_unchecked;  //!< compared ids without estimate columns (older results file)
  std::vector<DriftEntry> largest_drift;   //!< per dataset compared: the estimate with the largest |z|
  bool regressed() const { return !regressions.empty() || (missing_is_regression && !missing_ids.empty()); }
};

//! JSON for a row and the summary (keys are the CSV column names; NaN -> null).
Json row_json(const SuiteRow& r);
Json summary_json(const SuiteSummary& s);
Json comparison_json(const BaselineComparison& c);

}  // namespace jointdyn::io
