// bench/bm_margins.cpp: one exact margins evaluation, one frequency-response point, one full
// loop report, on the paper's joint I plant (Table 2, B = 0.001). Target: <= 2 us per margins call.
#include <benchmark/benchmark.h>

#include "analysis/frequency_response.hpp"
#include "analysis/loop_report.hpp"
#include "analysis/margins.hpp"
#include "model/transfer_function.hpp"

using namespace jointdyn;

namespace {
model::TransferFunction paper_joint1(double B) {
  const model::Lumped<double> m{0.001, B, 2.5, 0.004, 0.1, 0.1};
  return model::voltage_to_position(m);
}
}  // namespace

static void BM_StabilityMargins(benchmark::State& st) {
  const auto g = paper_joint1(0.001);
  for (auto _ : st) benchmark::DoNotOptimize(analysis::stability_margins(g));
}
BENCHMARK(BM_StabilityMargins);

// Sweep B over the paper's range so the roots move (no branch-predictor flattery).
static void BM_StabilityMarginsVaryingB(benchmark::State& st) {
  std::vector<model::TransferFunction> gs;
  for (int i = 0; i < 64; ++i) gs.push_back(paper_joint1(1e-5 * std::pow(1e6, i / 63.0)));
  size_t k = 0;
  for (auto _ : st) benchmark::DoNotOptimize(analysis::stability_margins(gs[k++ & 63]));
}
BENCHMARK(BM_StabilityMarginsVaryingB);

static void BM_FrequencyResponsePoint(benchmark::State& st) {
  const auto g = paper_joint1(0.001);
  double w = 1.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(analysis::evaluate_at(g, w));
    w = w * 1.0001;
  }
}
BENCHMARK(BM_FrequencyResponsePoint);

static void BM_LoopReport(benchmark::State& st) {
  const auto g = paper_joint1(0.001);
  for (auto _ : st) benchmark::DoNotOptimize(analysis::analyze(g, {}, {}));
}
BENCHMARK(BM_LoopReport);

static void BM_StabilityMarginsWithDelay(benchmark::State& st) {
  auto g = paper_joint1(0.001);
  g.delay_s = 0.01;
  for (auto _ : st) benchmark::DoNotOptimize(analysis::stability_margins(g));
}
BENCHMARK(BM_StabilityMarginsWithDelay);

BENCHMARK_MAIN();
