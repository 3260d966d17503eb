// jointdyn/pipeline/bench.cpp
#include "pipeline/bench.hpp"

#include <chrono>

#include "core/error.hpp"

namespace jointdyn::pipeline {
namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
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

  // Everything the run reads is checked before any dataset is fitted.
  if (!request.shard.empty()) plan.shard = parse_shard(request.shard);
  if (!request.baseline.empty()) plan.baseline = io::read_results_csv(request.baseline);
  if (merging) plan.tolerances = resolve_tolerances(nullptr, request.drift_sigma, request.drift_rel);
  if (!merging) {
    const io::Suite suite = io::load_suite(request.suite);
    plan.tolerances = resolve_tolerances(&suite, request.drift_sigma, request.drift_rel);
    plan.suite_size = suite.datasets.size();
    plan.selected = select_shard(suite.datasets, plan.shard);
    SuiteOptions opt;
    opt.jobs = request.jobs;
    plan.jobs = opt.effective_jobs(plan.selected.size());
  }
  return plan;
}

BenchOutcome run_bench(const BenchPlan& plan, const ProgressFn& progress) {
  BenchOutcome out;
  if (plan.merging()) {
    out.rows = merge_results(plan.request.merge);
  } else {
    SuiteOptions opt;
    opt.jobs = plan.request.jobs;
    out.rows = run_suite(plan.selected, opt, progress);
  }
  out.summary = summarize(out.rows);
  out.tolerances = plan.tolerances;
  out.wall_time_s = now_s() - plan.start_s;
  for (const auto& r : out.rows) out.any_design = out.any_design || !r.design_status.empty();
  if (!plan.request.baseline.empty())
    out.comparison = compare_with_baseline(out.rows, plan.baseline, out.tolerances, !plan.shard.whole());
  return out;
}

}  // namespace jointdyn::pipeline
