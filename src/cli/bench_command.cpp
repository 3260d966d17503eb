// jointdyn/cli/bench_command.cpp: `jointdyn bench` - score every dataset of a suite (fit, truth
// check, optional design) in parallel and in shards, merge shards, gate on a baseline (issue 6).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "core/error.hpp"
#include "io/writers/junit_writer.hpp"
#include "io/writers/output_lock.hpp"
#include "io/writers/output.hpp"
#include "io/data/suite_results.hpp"
#include "io/text/text.hpp"
#include "pipeline/bench.hpp"

namespace jointdyn::cli {
namespace {

struct BenchArgs {
  std::string suite;                 //!< DIR or MANIFEST.yaml
  int jobs = 0;                      //!< --jobs (0: all cores)
  std::string shard;                 //!< --shard I/N
  std::string out;                   //!< --out results.csv
  std::string baseline;              //!< --baseline FILE
  double drift_sigma = std::nan("");  //!< --drift-sigma Z (NaN: the manifest's defaults: or 5)
  double drift_rel = std::nan("");    //!< --drift-rel FRACTION (NaN: the manifest's defaults: or 0.02)
  std::vector<std::string> merge;    //!< --merge a.csv b.csv ...
  std::string resume;                //!< --resume FILE: keep its rows, run the rest
  std::string junit;                 //!< --junit FILE: JUnit XML
  Format format = Format::Table;
  bool list = false;                 //!< --list: show the selected datasets and exit
  bool quiet = false;                //!< --quiet: no progress on stderr
};

std::string clock_text(double s) {
  if (!std::isfinite(s)) return "--:--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

std::string pct(double v) { return std::isnan(v) ? std::string("-") : io::format_number(v, 4); }

std::string table_text(const std::vector<io::SuiteRow>& rows, const io::SuiteSummary& s, bool any_design) {
  std::vector<std::vector<std::string>> t{{"dataset", "samples", "fit% q", "fit% q'", "fit% i", "max rel err", "tol",
                                           "truth", "identifiable", "iters", "time s", "warnings", "status / termination"}};
  if (any_design) t[0].insert(t[0].end() - 1, "design");
  for (const auto& r : rows) {
    std::string err = std::isnan(r.max_rel_error) ? "-" : io::format_sig(r.max_rel_error) + " (" +
                                                               r.max_rel_error_param + ")";
    std::string ident = r.identifiable;
    if (!r.undetermined.empty()) ident += " (not: " + r.undetermined + ")";
    std::vector<std::string> cells{r.id,
                                   std::to_string(r.samples),
                                   pct(r.fit_position_pct),
                                   pct(r.fit_velocity_pct),
                                   pct(r.fit_current_pct),
                                   err,
                                   std::isnan(r.tolerance_rel) ? "-" : io::format_number(r.tolerance_rel, 3),
                                   r.truth_check == "fail" ? "FAIL" : r.truth_check,
                                   ident,
                                   std::to_string(r.iterations),
                                   io::format_number(r.time_s, 3),
                                   r.warnings.empty() ? "-" : std::to_string(r.warning_list().size()),
                                   r.status + (r.termination.empty() ? "" : " / " + r.termination)};
    if (any_design) {
      std::string d = r.design_status.empty() ? "-" : r.design_status;
      if (!r.design_x.empty()) d += " " + r.design_x;
      if (std::isfinite(r.design_objective))
        d += " (" + r.design_objective_name + " " + io::format_number(r.design_objective, 5) + ")";
      cells.insert(cells.end() - 1, d);
    }
    t.push_back(cells);
  }
  std::vector<std::string> total{"TOTAL " + std::to_string(s.datasets),
                                 std::to_string(s.samples),
                                 "min " + pct(s.min_fit_pct),
                                 "",
                                 "",
                                 std::isnan(s.worst_rel_error) ? "-" : "max " + io::format_number(s.worst_rel_error, 3),
                                 "",
                                 std::to_string(s.truth_pass) + "/" + std::to_string(s.with_truth) + " pass",
                                 std::to_string(s.identifiable) + "/" + std::to_string(s.datasets),
                                 "",
                                 io::format_number(s.cpu_time_s, 3),
                                 std::to_string(s.with_warnings) + " with",
                                 std::to_string(s.converged) + "/" + std::to_string(s.datasets) + " converged"};
  if (any_design) total.insert(total.end() - 1, std::to_string(s.designs_ok) + "/" + std::to_string(s.designs) + " ok");
  t.push_back(total);
  std::string out = io::format_table(t);
  out += "fit%: 100 (1 - |y - yhat| / |y - mean y|) per channel over all records (q position, q' velocity, i current)\n"
         "max rel err: largest |p - p_true| / |p_true| over the checked quantities (the truth file's bench.check,\n"
         "  else every parameter the fit reports identifiable and, when some are not, the combinations it\n"
         "  reports determined: b0, a1, a0, dc_gain, tau1, tau2); truth: pass when it is <= tol\n";
  for (const auto& r : rows)
    if (r.status == "error") out += "ERROR   " + r.id + ": " + r.message + "\n";
  for (const auto& r : rows)
    for (const auto& w : r.warning_list()) out += "warning " + r.id + ": " + w + "\n";
  return out;
}

std::string comparison_text(const io::BaselineComparison& c, const std::string& path, const pipeline::BaselineTolerances& tol) {
  const std::string z = io::format_number(tol.drift_sigma, 3) + " sigma";
  std::string out = "baseline " + path + ": " + std::to_string(c.compared) +
                    " dataset(s) compared; a regression is beyond both limits of its rule:\n"
                    "  estimates (J B R L Kt Ke b0 a1 a0 dc_gain tau1 tau2): " +
                    io::format_number(tol.drift_rel * 100, 3) + " % and " + z + "; fit%: a drop of " +
                    io::format_number(tol.fit_pct_drop, 3) + " points and " + z + " of the noise;\n"
                    "  max rel err: max(" + io::format_number(tol.rel_error_factor, 3) + " x, +" +
                    io::format_number(tol.rel_error_abs, 3) + ") and " + z +
                    " from the truth; design objective: a fall of " +
                    io::format_number(tol.design_objective_rel * 100, 3) + " %; times are not compared\n";
  const io::DriftEntry* largest = nullptr;
  for (const auto& d : c.largest_drift)
    if (!largest || std::abs(d.z) > std::abs(largest->z)) largest = &d;
  if (largest)
    out += "  drift: " + std::to_string(c.drift_compared) + " dataset(s); largest change " + largest->id + " " +
           largest->field + " " + (largest->rel >= 0 ? "+" : "") + io::format_sig(largest->rel * 100, 3) + " %, " +
           io::format_sig(std::abs(largest->z), 3) + " sigma\n";
  if (!c.drift_unchecked.empty())
    out += "  drift not checked for " + std::to_string(c.drift_unchecked.size()) +
           " dataset(s): no estimate columns (J_std ...) in the baseline or the results (written by an older"
           " jointdyn; refresh the baseline with --out)\n";
  for (const auto& f : c.regressions) out += "  REGRESSION " + f.id + " " + f.why + "\n";
  for (const auto& f : c.improvements) out += "  improved   " + f.id + " " + f.why + "\n";
  for (const auto& id : c.new_ids) out += "  new        " + id + " (not in the baseline)\n";
  for (const auto& id : c.missing_ids)
    out += std::string(c.missing_is_regression ? "  REGRESSION " : "  not run    ") + id +
           " (in the baseline, not in this run)\n";
  out += c.regressed() ? "baseline: REGRESSED\n" : "baseline: ok\n";
  return out;
}

//! The estimates of every dataset at 4 significant digits with their sigma (for people; JSON and CSV
//! keep full precision). Parameters the data do not determine are named, not printed.
std::string estimates_text(const std::vector<io::SuiteRow>& rows) {
  std::vector<std::vector<std::string>> t{{"dataset", "J", "B", "R", "L", "Kt", "Ke"}};
  bool any = false;
  for (const auto& r : rows) {
    if (!r.has_estimates || r.status.empty()) continue;
    std::vector<std::string> cells{r.id};
    const auto est = io::row_estimates(r);
    for (size_t k = 0; k < 6; ++k) {
      const auto& e = est[k];
      if (!e.determined || !std::isfinite(e.value)) cells.push_back("undetermined");
      else
        cells.push_back(io::format_sig(e.value) + (std::isfinite(e.stddev) ? " +- " + io::format_sig(e.stddev, 2) : ""));
    }
    t.push_back(cells);
    any = true;
  }
  if (!any) return "";
  return "estimates (SI, link side, +- 1 sigma):\n" + io::format_table(t);
}

//! --list: the datasets the run would take, after --shard.
std::string list_text(const pipeline::BenchPlan& plan, Format format, io::Json j) {
  std::vector<std::vector<std::string>> t{{"dataset", "data", "truth", "config"}};
  io::Json list = io::Json::array();
  for (const auto& d : plan.selected) {
    std::string data;
    for (const auto& p : d.data) data += (data.empty() ? "" : " ") + p;
    t.push_back({d.id, data, d.truth.empty() ? "-" : d.truth, d.config.empty() ? "-" : d.config});
    list.push_back({{"id", d.id}, {"data", d.data}, {"truth", d.truth}, {"config", d.config}});
  }
  j["datasets"] = list;
  return format == Format::Json ? io::dump_json(j) + "\n"
                                : io::format_table(t) + std::to_string(plan.selected.size()) + " of " +
                                      std::to_string(plan.suite_size) + " dataset(s) in shard " + plan.shard_text() +
                                      "\n";
}

//! One progress line per finished dataset on stderr (rewritten in place on a terminal).
pipeline::ProgressFn progress_printer() {
  const bool tty = isatty(2) != 0;
  return [tty](const pipeline::SuiteProgress& p) {
    const io::SuiteRow& r = *p.row;
    const std::string what = r.status + (r.truth_check == "none" ? "" : ", truth " + r.truth_check);
    if (tty) {
      std::fprintf(stderr, "\r\033[Kbench: [%zu/%zu] elapsed %s, ETA %s  (%s: %s)", p.done, p.total,
                   clock_text(p.elapsed_s).c_str(), clock_text(p.eta_s).c_str(), r.id.c_str(), what.c_str());
      if (p.done == p.total) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "bench: [%zu/%zu] %s: %s, %.3g s (elapsed %.1f s, ETA %.0f s)\n", p.done, p.total,
                   r.id.c_str(), what.c_str(), r.time_s, p.elapsed_s, p.eta_s);
    }
    std::fflush(stderr);
  };
}

std::string json_text(const pipeline::BenchPlan& plan, const pipeline::BenchOutcome& o, io::Json j) {
  io::Json ds = io::Json::array();
  for (const auto& r : o.rows) ds.push_back(io::row_json(r));
  j["datasets"] = ds;
  j["summary"] = io::summary_json(o.summary);
  j["wall_time_s"] = o.wall_time_s;
  if (o.comparison) {
    j["baseline"] = io::comparison_json(*o.comparison);
    j["baseline"]["file"] = plan.request.baseline;
  }
  j["ok"] = o.ok();
  return io::dump_json(j) + "\n";
}

int run_bench(const BenchArgs& a) {
  if (a.baseline.empty() && !(std::isnan(a.drift_sigma) && std::isnan(a.drift_rel)))
    throw InputError(std::isnan(a.drift_sigma) ? "--drift-rel" : "--drift-sigma",
                     "the drift thresholds apply to a comparison: give --baseline FILE too");
  const pipeline::BenchPlan plan = pipeline::plan_bench(
      {a.suite, a.merge, a.shard, a.jobs, a.baseline, a.out, a.resume, a.drift_sigma, a.drift_rel});
  io::Json j = io::Json::object();
  if (plan.merging()) {
    j["merged"] = a.merge;
  } else {
    j["suite"] = a.suite;
    j["shard"] = plan.shard_text();
    j["jobs"] = plan.jobs;
    if (!a.resume.empty()) j["resume_changed"] = plan.changed;  // ids run again: their data changed
    if (a.list) {
      std::cout << list_text(plan, a.format, j);
      return 0;
    }
    if (plan.selected.empty())
      std::cerr << "bench: shard " << a.shard << " of " << plan.suite_size << " dataset(s) is empty\n";
    if (!a.quiet && !a.resume.empty())
      std::fprintf(stderr, "bench: resuming from %s: %zu of %zu dataset(s) already done%s\n", a.resume.c_str(),
                   plan.resumed.size(), plan.selected.size(),
                   plan.dropped_partial ? " (its cut last row dropped: that dataset runs again)" : "");
    if (!a.quiet && !plan.changed.empty()) {
      std::string ids;
      for (const auto& id : plan.changed) ids += (ids.empty() ? "" : ", ") + id;
      std::fprintf(stderr, "bench: %zu dataset(s) changed since %s was written, run again: %s\n", plan.changed.size(),
                   a.resume.c_str(), io::escape_invalid_utf8(ids).c_str());
    }
    if (!a.quiet)
      std::fprintf(stderr, "bench: %zu dataset(s) over %d job(s)%s\n", plan.pending.size(), plan.jobs,
                   plan.shard.whole() ? "" : (" (shard " + a.shard + " of " + std::to_string(plan.suite_size) + ")").c_str());
  }
  if (!a.junit.empty()) io::check_output_path(a.junit);  // now, not after the run (--out: by the journal)
  const pipeline::BenchOutcome o = pipeline::run_bench(plan, a.quiet ? pipeline::ProgressFn{} : progress_printer());

  std::string text;
  switch (a.format) {
    case Format::Csv: text = io::results_csv(o.rows); break;
    case Format::Json: text = json_text(plan, o, j); break;
    case Format::Table:
      text = table_text(o.rows, o.summary, o.any_design);
      text += estimates_text(o.rows);
      if (!plan.merging())
        text += "wall time " + io::format_number(o.wall_time_s, 3) + " s over " + std::to_string(plan.jobs) + " job(s)\n";
      if (o.comparison) text += comparison_text(*o.comparison, a.baseline, o.tolerances);
      if (o.summary.failed > 0)
        text += std::to_string(o.summary.failed) + " dataset(s) FAILED (" + std::to_string(o.summary.errors) +
                " could not be read or fitted" +
                (o.comparison ? ", " + std::to_string(o.summary.regressed) + " regressed against the baseline" : "") +
                "; the others: truth check, fit status or design)\n";
      break;
  }
  if (!a.junit.empty()) {
    std::string name = plan.merging() ? std::string("merged") : a.suite;
    while (name.size() > 1 && name.back() == '/') name.pop_back();
    io::write_file_atomic(a.junit, io::junit_xml(o.rows, o.comparison ? &*o.comparison : nullptr, name, o.wall_time_s));
  }
  std::cout << text;
  std::cout.flush();
  return o.ok() ? 0 : 1;
}

void add_bench_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("bench", "Fit and score every dataset of a suite, in parallel or in shards");
  sub->footer(
      "Fit every dataset of a suite and tabulate per dataset: samples, fit percent per channel, the largest\n"
      "relative parameter error against the truth (when a truth file is given) and whether it is within\n"
      "the stated tolerance, the identifiability verdict, iterations, time, termination and the design\n"
      "result when the dataset's config has a design: section; then a summary row.\n"
      "A suite is a folder (every <id>.csv, with <id>.truth.yaml and <id>.yaml beside it when present)\n"
      "or a MANIFEST.yaml (see src/io/data/suite.hpp and the README). Rows are sorted by id: the table is the\n"
      "same for any --jobs, and shards merged with --merge give the table of one run (times aside).\n"
      "One bad dataset never stops the run: a file that cannot be read (a bad or NaN cell, a missing column,\n"
      "a truncated last line, an empty file) or a record with nothing to fit is a row with status error and\n"
      "the reason (file:line) in message; the others are scored. Output channels that hold one value\n"
      "(all zero, a stuck encoder) are dropped before the fit, outliers beyond 6 robust sigmas of the\n"
      "residuals counted after it: both named per dataset in warnings (they do not fail the dataset).\n"
      "Exit code 1 when a dataset fails its truth check, a fit does not converge, a design fails, a dataset\n"
      "could not be read or fitted, or --baseline finds an accuracy regression; 2 on a bad suite, manifest,\n"
      "baseline or command line (no output file is written then).\n"
      "--out FILE keeps a journal beside it, FILE.journal: each row is appended (and flushed) as its\n"
      "dataset finishes, so an interrupted run keeps what it did; when the run ends FILE is replaced,\n"
      "atomically, by the complete CSV with rows sorted by id and the journal is removed. Until then the\n"
      "previous FILE is untouched (a full disk or a kill leaves it whole). A run holds FILE.lock: a second\n"
      "run on the same FILE is refused as busy (exit 2). --resume FILE skips the datasets already done\n"
      "(read from FILE.journal when there is one, else FILE; rows kept; --out defaults to FILE): the final\n"
      "file equals an uninterrupted run's (times aside). Every output path is checked before the run.\n"
      "--junit FILE: JUnit XML for CI, one testcase per dataset (failure: truth or baseline regression;\n"
      "error: could not be read or fitted; warnings in system-out).\n"
      "--baseline FILE compares each dataset with its row of an earlier --out file. A change is a regression\n"
      "only when it is beyond BOTH a practical size and a number of standard deviations (Z: --drift-sigma,\n"
      "default 5), so fresh noise on an unchanged joint raises nothing:\n"
      "  estimates: every parameter and combination both runs determine (field J B R L Kt Ke b0 a1 a0\n"
      "    dc_gain tau1 tau2): |change| / sqrt(sigma_now^2 + sigma_base^2) > Z and |change| / |base| >\n"
      "    --drift-rel (default 0.02); a MANIFEST's defaults: drift_sigma / drift_rel set them for the suite\n"
      "  fit% per channel: a drop > 0.5 points and > Z noise sigmas, where a run's sigma is\n"
      "    (100 - fit%) / sqrt(2 samples) (the spread of a residual norm) and the two runs' add in quadrature\n"
      "  max rel err: grows beyond max(1.25 x base, base + 0.005) and the estimate it names is > Z of its\n"
      "    own sigma from the truth\n"
      "  and: truth pass -> fail, converged -> not, identifiable yes -> no, a design that stops succeeding\n"
      "    or whose objective falls > 0.1 %. Times are never compared. A baseline without the estimate\n"
      "    columns (an older jointdyn) still loads; drift is then not checked (said once).\n"
      "Examples:\n"
      "  jointdyn bench datasets/                             # the bundled suite, all cores\n"
      "  jointdyn bench datasets/ --jobs 2 --out results.csv  # keep the rows for --merge / --baseline\n"
      "  jointdyn bench datasets/ --shard 1/3 --out part1.csv  # one shard per machine (or suite/MANIFEST.yaml)\n"
      "  jointdyn bench datasets/ --shard 2/3 --out part2.csv\n"
      "  jointdyn bench datasets/ --shard 3/3 --out part3.csv\n"
      "  jointdyn bench --merge part1.csv part2.csv part3.csv --out all.csv\n"
      "  jointdyn bench datasets/ --baseline bench/baselines/datasets.csv  # exit 1 on regression\n"
      "  jointdyn bench datasets/ --shard 1/4 --out night.csv --junit night.xml  # journal + CI report\n"
      "  jointdyn bench datasets/ --shard 1/4 --resume night.csv --junit night.xml  # after an interruption\n"
      "  parallel jointdyn bench datasets/ --shard {}/4 --jobs 1 --quiet --out part{}.csv ::: 1 2 3 4"
      "  # GNU parallel");
  sub->add_option("suite", args->suite, "A folder of datasets or a MANIFEST.yaml");
  sub->add_option("--jobs,-j", args->jobs, "Worker threads (default 0: all cores)")->check(CLI::Range(0, 4096));
  sub->add_option("--shard", args->shard,
                  "Run only part I of N (1 <= I <= N): datasets sorted by id, every N-th from the I-th");
  sub->add_option("--out", args->out,
                  "Write the result rows as CSV (for --merge, --baseline, --resume): journaled in FILE.journal while "
                  "the run goes, the complete sorted file at its end");
  sub->add_option("--resume", args->resume,
                  "Continue an interrupted run: skip the datasets already in this results file (their rows are "
                  "kept; --out defaults to it)");
  sub->add_option("--junit", args->junit, "Also write the run as JUnit XML (one testcase per dataset) for CI");
  sub->add_option("--baseline", args->baseline,
                  "A results CSV from an earlier run: exit 1 when accuracy regresses beyond the stated tolerances");
  sub->add_option("--drift-sigma", args->drift_sigma,
                  "With --baseline: an estimate's change must exceed this many standard deviations (both runs'\n"
                  "sigma combined) to be a regression; also the sigma limit of the fit% and truth rules\n"
                  "(default: the manifest's defaults: drift_sigma, else 5)")
      ->check(kPositive);  // "nan" is refused here: inside, NaN means "not given"
  sub->add_option("--drift-rel", args->drift_rel,
                  "With --baseline: ... and this relative size (default: the manifest's drift_rel, else 0.02 = 2 %)")
      ->check(kPositive);
  sub->add_option("--merge", args->merge, "Join result CSVs of shards into one table (no fitting)")->expected(1, -1);
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}, {"csv", Format::Csv}};
  sub->add_option("--format", args->format, "Output format: table (default), json or csv")
      ->transform(choice_of(fmts));
  sub->add_flag("--list", args->list, "List the datasets the run would take (after --shard) and exit");
  sub->add_flag("--quiet,-q", args->quiet, "No progress on stderr");
  sub->callback([args, exit_code]() { *exit_code = run_bench(*args); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(80, add_bench_command);
}  // namespace jointdyn::cli
