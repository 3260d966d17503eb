// jointdyn/pipeline/bench.cpp
#include "pipeline/bench.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <set>

#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "io/writers/results_journal.hpp"

namespace jointdyn::pipeline {
namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

//! --resume: keep the rows of the file, run the rest. Every row must be one of the run's
//! datasets with the same data files (else the file is from another suite or shard); a row whose
//! data files' content changed since (data_fingerprint) is dropped and its dataset run again.
void plan_resume(BenchPlan* plan) {
  const std::string& path = plan->request.resume;
  std::vector<io::SuiteRow> rows = io::read_results_journal(path, &plan->dropped_partial);
  io::sort_rows(&rows);
  std::map<std::string, const io::SuiteDataset*> by_id;
  for (const auto& d : plan->selected) by_id[d.id] = &d;
  std::set<std::string> done;
  for (const auto& r : rows) {
    const auto it = by_id.find(r.id);
    if (it == by_id.end())
      throw InputError("--resume " + path, "dataset '" + r.id + "' is not in this run (" + plan->request.suite +
                                               (plan->shard.whole() ? "" : ", shard " + plan->shard_text()) +
                                               "): is the file from another suite or shard?");
    std::string data;
    for (const auto& p : it->second->data) data += (data.empty() ? "" : " ") + p;
    if (data != r.data)
      throw InputError("--resume " + path, "dataset '" + r.id + "' was run on '" + r.data + "', this suite names '" +
                                               data + "': is the file from another suite?");
    // A dataset whose files changed since its row was written is run again (its row dropped).
    if (!r.data_fingerprint.empty() && r.data_fingerprint != io::data_fingerprint(it->second->data)) {
      plan->changed.push_back(r.id);
      continue;
    }
    done.insert(r.id);
  }
  rows.erase(std::remove_if(rows.begin(), rows.end(), [&](const io::SuiteRow& r) { return !done.count(r.id); }),
             rows.end());
  plan->resumed = std::move(rows);
  plan->pending.clear();
  for (const auto& d : plan->selected)
    if (!done.count(d.id)) plan->pending.push_back(d);
}

//! Every failed dataset once: failed rows, regressed ids, baseline ids missing from the run.
void count_failures(BenchOutcome* out) {
  std::set<std::string> failed, regressed;
  io::SuiteSummary& s = out->summary;
  s.errors = s.with_warnings = 0;
  for (const auto& r : out->rows) {
    if (r.failed()) failed.insert(r.id);
    if (r.errored()) ++s.errors;
    if (!r.warnings.empty()) ++s.with_warnings;
  }
  if (out->comparison) {
    for (const auto& f : out->comparison->regressions) regressed.insert(f.id);
    if (out->comparison->missing_is_regression)
      for (const auto& id : out->comparison->missing_ids) regressed.insert(id);
  }
  failed.insert(regressed.begin(), regressed.end());
  s.failed = static_cast<int>(failed.size());
  s.regressed = static_cast<int>(regressed.size());
}

}  // namespace

BenchPlan plan_bench(const BenchRequest& request) {
  BenchPlan plan;
  plan.start_s = now_s();
  plan.request = request;
  const bool merging = !request.merge.empty();
  if (merging && !request.suite.empty())
    throw InputError("--merge", "give either a suite (DIR or MANIFEST.yaml) or --merge FILES, not both");
  if (!merging && request.suite.empty())
    throw InputError("", "bench needs a suite: a folder of datasets or a MANIFEST.yaml (or --merge a.csv b.csv ...)");
  if (merging && !request.shard.empty())
    throw InputError("--shard", "--shard selects datasets to run; it does not apply to --merge");
  if (merging && !request.resume.empty())
    throw InputError("--resume", "--resume continues an interrupted suite run; it does not apply to --merge");

  // Everything the run reads is checked before any dataset is fitted.
  if (!request.shard.empty()) plan.shard = parse_shard(request.shard);
  if (!request.baseline.empty()) plan.baseline = io::read_results_csv(request.baseline);
  if (merging) plan.tolerances = resolve_tolerances(nullptr, request.drift_sigma, request.drift_rel);
  if (!merging) {
    const io::Suite suite = io::load_suite(request.suite);
    plan.tolerances = resolve_tolerances(&suite, request.drift_sigma, request.drift_rel);
    plan.suite_size = suite.datasets.size();
    plan.selected = select_shard(suite.datasets, plan.shard);
    plan.pending = plan.selected;
    if (!request.resume.empty()) plan_resume(&plan);
    SuiteOptions opt;
    opt.jobs = request.jobs;
    plan.jobs = opt.effective_jobs(plan.pending.size());
  }
  return plan;
}

BenchOutcome run_bench(const BenchPlan& plan, const ProgressFn& progress) {
  BenchOutcome out;
  const std::string out_path = plan.out_path();
  if (plan.merging()) {
    out.rows = merge_results(plan.request.merge);
    if (!out_path.empty()) io::write_file_atomic(out_path, io::results_csv(out.rows));
  } else {
    // The journal starts before the first fit (an unwritable path fails now, not after the run).
    std::unique_ptr<io::ResultsJournal> journal;
    if (!out_path.empty()) journal = std::make_unique<io::ResultsJournal>(out_path, plan.resumed);
    const ProgressFn each = [&](const SuiteProgress& p) {
      if (journal) journal->append(*p.row);
      if (progress) progress(p);
    };
    SuiteOptions opt;
    opt.jobs = plan.request.jobs;
    out.rows = run_suite(plan.pending, opt, each);
    out.resumed = plan.resumed.size();
    out.rows.insert(out.rows.end(), plan.resumed.begin(), plan.resumed.end());
    io::sort_rows(&out.rows);
    if (journal) journal->finish(out.rows);
  }
  out.summary = summarize(out.rows);
  out.tolerances = plan.tolerances;
  out.wall_time_s = now_s() - plan.start_s;
  for (const auto& r : out.rows) out.any_design = out.any_design || !r.design_status.empty();
  if (!plan.request.baseline.empty())
    out.comparison = compare_with_baseline(out.rows, plan.baseline, out.tolerances, !plan.shard.whole());
  count_failures(&out);
  return out;
}

}  // namespace jointdyn::pipeline
