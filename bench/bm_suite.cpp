// bench/bm_suite.cpp: suite throughput of `jointdyn bench` (pipeline::run_suite) with 1 and 2 jobs, over
// 16 synthetic datasets (10001 samples each, 2 kHz, position + current, seeded noise) written once
// to a temporary folder, so the timing includes reading the CSVs as the command does.
// Target (issue 6): 2 jobs give >= 1.7x the throughput of 1 on a 2-core machine
// (compare the datasets_per_s counters of BM_Suite/jobs:1 and BM_Suite/jobs:2).
//   build-bench/bench/bm_suite --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <fstream>
#include <random>
#include <string>

#include "analysis/simulate.hpp"
#include "io/writers/joint_writer.hpp"
#include "io/data/suite.hpp"
#include "io/text/text.hpp"
#include "model/joint.hpp"
#include "pipeline/suite.hpp"

namespace {
using namespace jointdyn;

constexpr int kDatasets = 16;

void write_dataset(const std::string& dir, int i) {
  const double J = 0.001 * (1.0 + 0.15 * i), B = 0.001 * (1.0 + 0.4 * (i % 3));
  const model::Lumped<double> p{J, B, 2.5, 0.004, 0.1, 0.1};
  std::mt19937 rng(100u + static_cast<unsigned>(i));
  const size_t n = 10001;
  std::vector<double> t(n), u(n);
  double level = 6.0;
  for (size_t k = 0; k < n; ++k) {
    t[k] = static_cast<double>(k) * 5e-4;
    if (k % 40 == 0) level = (rng() & 1u) ? 6.0 : -6.0;
    u[k] = level;
  }
  const auto x = analysis::simulate(p, t, u);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::string id = "ds" + std::to_string(i);
  std::ofstream out(dir + "/" + id + ".csv");
  out << "time_s,voltage_V,position_rad,current_A\n";
  for (size_t k = 0; k < n; ++k)
    out << io::format_double(t[k]) << "," << io::format_double(u[k]) << ","
        << io::format_double(x.position_rad[k] + 1e-4 * noise(rng)) << ","
        << io::format_double(x.current_A[k] + 1e-3 * noise(rng)) << "\n";
  model::JointParams truth = model::paper_joint1(B);  // R 2.5, L 0.004, Kt = Ke = 0.1, n = 1
  truth.total_inertia_kg_m2 = J;
  std::ofstream tr(dir + "/" + id + ".truth.yaml");
  tr << "joint:\n" << io::joint_yaml(truth, {}) << "bench:\n  tolerance_rel: 0.05\n";
}

const std::string& suite_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/jointdyn_bm_suite_XXXXXX";
    const std::string d = mkdtemp(tmpl);
    for (int i = 0; i < kDatasets; ++i) write_dataset(d, i);
    return d;
  }();
  return dir;
}

void BM_Suite(benchmark::State& state) {
  const io::Suite suite = io::load_suite(suite_dir());
  pipeline::SuiteOptions o;
  o.jobs = static_cast<int>(state.range(0));
  int passed = 0;
  for (auto _ : state) {
    const auto rows = pipeline::run_suite(suite.datasets, o);
    passed = 0;
    for (const auto& r : rows) passed += r.truth_check == "pass";
  }
  if (passed != kDatasets) state.SkipWithError("a dataset failed its truth check");
  state.counters["datasets_per_s"] =
      benchmark::Counter(kDatasets, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["jobs"] = o.jobs;
}
BENCHMARK(BM_Suite)->ArgName("jobs")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
