// jointdyn/pipeline/suite.cpp: one dataset is read (io), fitted (identify), scored against its
// truth (suite_scoring) and, when its config asks, designed on (design); a suite is its datasets
// over a thread pool.
#include "pipeline/suite.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include "core/error.hpp"
#include "design/optimize.hpp"
#include "identify/fit.hpp"
#include "identify/record_checks.hpp"
#include "io/config/design_config.hpp"
#include "io/config/model_config.hpp"
#include "io/config/suite_measurement.hpp"
#include "io/text/text.hpp"
#include "pipeline/fit_prep.hpp"
#include "pipeline/suite_scoring.hpp"
#include "pipeline/thread_pool.hpp"

namespace jointdyn::pipeline {
namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

//! The fitted joint as JointParams (link-side totals, the fit's gear ratio).
//! The fit's verdict, fit percent per channel and estimates into the row.
void record_fit(const identify::FitSummary& f, io::SuiteRow* row) {
  row->status = identify::to_string(f.status);
  for (const auto& c : f.totals) {
    if (c.channel == "position") row->fit_position_pct = c.fit_percent;
    if (c.channel == "velocity") row->fit_velocity_pct = c.fit_percent;
    if (c.channel == "current") row->fit_current_pct = c.fit_percent;
  }
  row->identifiable = f.all_identifiable ? "yes" : "no";
  for (size_t i = 0; i < f.undetermined.size(); ++i) row->undetermined += (i ? " " : "") + f.undetermined[i];
  row->iterations = f.iterations;
  row->starts = f.starts;
  row->reduced_chi2 = f.reduced_chi2;
  row->termination = f.termination;
  row->J = f.params[identify::kJ];
  row->B = f.params[identify::kB];
  row->R = f.params[identify::kR];
  row->L = f.params[identify::kL];
  row->Kt = f.params[identify::kKt];
  row->Ke = f.params[identify::kKe];
  record_estimates(f, row);  // sigma, combinations, determined (suite_scoring.hpp)
}

//! The dataset's design (its config's design: section) on the fitted joint, into the row.
void record_design(const identify::FitSummary& f, const std::string& id, const io::DesignSettings& settings,
                   io::ModelConfig design_cfg, io::SuiteRow* row) {
  design_cfg.joints = {identify::fitted_joint(f, id)};
  if (f.status == identify::FitStatus::NumericalFailure) {
    row->design_status = "not_run";
    return;
  }
  const design::DesignSummary s = design::optimize(io::make_design_problem(settings, design_cfg, 0), settings.options);
  row->design_status = design::to_string(s.status);
  row->design_objective = s.objective;
  row->design_objective_name = s.objective_name;
  for (size_t i = 0; i < s.x.size() && i < s.variable_names.size(); ++i)
    row->design_x += (i ? " " : "") + s.variable_names[i] + "=" + io::format_double(s.x[i]);
}

}  // namespace

Shard parse_shard(const std::string& text, const std::string& flag) {
  const auto slash = text.find('/');
  double i = 0, n = 0;
  if (slash == std::string::npos || !io::parse_double(text.substr(0, slash), &i) ||
      !io::parse_double(text.substr(slash + 1), &n) || i != std::floor(i) || n != std::floor(n) || n < 1 || i < 1 ||
      i > n || n > 1e6)
    throw InputError(flag + " " + text, "expected I/N with 1 <= I <= N (e.g. --shard 2/3: the second of three parts)");
  return Shard{static_cast<int>(i), static_cast<int>(n)};
}

std::vector<io::SuiteDataset> select_shard(const std::vector<io::SuiteDataset>& datasets, const Shard& shard) {
  std::vector<io::SuiteDataset> sorted = datasets;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const io::SuiteDataset& a, const io::SuiteDataset& b) { return a.id < b.id; });
  std::vector<io::SuiteDataset> out;
  for (size_t p = 0; p < sorted.size(); ++p)
    if (static_cast<int>(p % static_cast<size_t>(shard.count)) == shard.index - 1) out.push_back(sorted[p]);
  return out;
}

bool SuiteOptions::IsValid(std::string* error) const {
  if (jobs < 0 || jobs > 4096) {
    if (error) *error = "jobs = " + std::to_string(jobs) + " should be between 0 (all cores) and 4096";
    return false;
  }
  if (!(default_tolerance_rel > 0) || !std::isfinite(default_tolerance_rel)) {
    if (error) *error = "default_tolerance_rel should be a finite number > 0";
    return false;
  }
  return true;
}

int SuiteOptions::effective_jobs(size_t datasets) const {
  int j = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min<int>(j, static_cast<int>(std::max<size_t>(datasets, 1))));
}

namespace {

//! One line, for a CSV cell (an error message may quote a line break of a bad file).
std::string one_line(std::string s) {
  for (char& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  return s;
}

void add_warning(io::SuiteRow* row, const std::string& w) {
  row->warnings += (row->warnings.empty() ? "" : io::kWarningSeparator) + one_line(w);
}

//! run_dataset's work; InputError on bad input (run_dataset turns it into an error row).
void fit_dataset(const io::SuiteDataset& d, const SuiteOptions& options, io::SuiteRow* out) {
  io::SuiteRow& row = *out;
  // Inputs first (all of them), so a bad file fails before any time is spent fitting. The records
  // are prepared as `jointdyn fit` prepares them (pipeline::prepare_fit: read, noise levels, screen).
  FitSettings fs;
  fs.config = d.config;
  fs.data = d.data;
  fs.verbose = false;
  const PreparedFit p = prepare_fit(fs);
  if (p.mechanical())
    throw InputError(d.config, "a suite scores voltage-driven fits; a current-, torque- or force-driven experiment "
                               "is fitted with `jointdyn fit CONFIG --data REC.csv`");
  const io::SuiteInputs in = io::load_suite_inputs(d.config);
  io::SuiteTruth truth;
  if (!d.truth.empty()) truth = io::load_truth(d.truth);
  std::optional<io::DesignSettings> design_settings;
  io::ModelConfig design_cfg;
  if (!d.config.empty() && in.wants_design) {
    design_cfg = in.analysis_config;
    design_cfg.path = d.config;
    design_cfg.joints = {model::JointParams{}};
    design_settings = io::load_design_settings(d.config, &design_cfg);
  }

  const auto& records = p.request.records;
  for (const auto& m : records) row.samples += static_cast<long>(m.size());
  for (const auto& m : p.request.frequency_records) row.samples += static_cast<long>(m.size());
  // A channel that holds one value carries no information: dropped (a warning), or the dataset
  // is an error when it was a record's only output (identify/record_checks.hpp).
  for (const auto& w : p.context.warnings) add_warning(&row, w);
  const identify::FitSummary f = identify::fit(records, p.request.frequency_records, p.request.options);
  record_fit(f, &row);
  for (const auto& o : identify::find_outliers(records, f)) add_warning(&row, o.text);

  if (d.truth.empty()) {
    row.truth_check = "none";
  } else {
    const double tol = !std::isnan(d.tolerance_rel)       ? d.tolerance_rel
                       : !std::isnan(truth.tolerance_rel) ? truth.tolerance_rel
                                                          : options.default_tolerance_rel;
    score_against_truth(f, truth, tol, &row);
  }
  if (design_settings) record_design(f, d.id, *design_settings, design_cfg, &row);
}

}  // namespace

io::SuiteRow run_dataset(const io::SuiteDataset& d, const SuiteOptions& options) {
  const double t0 = now_s();
  io::SuiteRow row;
  row.id = d.id;
  for (size_t i = 0; i < d.data.size(); ++i) row.data += (i ? " " : "") + d.data[i];
  row.data_fingerprint = io::data_fingerprint(d.data);  // before the fit reads them: --resume compares it
  try {
    fit_dataset(d, options, &row);
  } catch (const std::exception& e) {
    // One bad dataset never stops the run: it becomes a row that says why (issue 16).
    io::SuiteRow err;
    err.id = row.id;
    err.data = row.data;
    err.data_fingerprint = row.data_fingerprint;
    err.samples = row.samples;
    err.warnings = row.warnings;
    err.status = "error";
    err.message = one_line(dynamic_cast<const InputError*>(&e) ? e.what() : std::string("internal error: ") + e.what());
    row = err;
  }
  row.time_s = now_s() - t0;
  return row;
}

std::vector<io::SuiteRow> run_suite(const std::vector<io::SuiteDataset>& datasets, const SuiteOptions& options,
                                    const ProgressFn& progress) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError("--jobs", err);
  const size_t n = datasets.size();
  std::vector<io::SuiteRow> rows(n);
  const double t0 = now_s();
  parallel_for(
      n, options.effective_jobs(n), [&](size_t i) { rows[i] = run_dataset(datasets[i], options); },
      [&](size_t i, size_t done) {
        if (!progress) return;
        SuiteProgress p;
        p.done = done;
        p.total = n;
        p.elapsed_s = now_s() - t0;
        p.eta_s = p.elapsed_s / static_cast<double>(done) * static_cast<double>(n - done);
        p.row = &rows[i];
        progress(p);
      });
  io::sort_rows(&rows);
  return rows;
}

}  // namespace jointdyn::pipeline
