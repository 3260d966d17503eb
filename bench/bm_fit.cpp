// bench/bm_fit.cpp: one identify::fit of a step record (position + current, paper joint I, seeded
// noise 1e-4 rad / 1e-3 A), from no guess. Target: 10 000 samples <= 20 ms median; time linear in
// the number of samples (BM_FitStepScaling over 1e3 .. 1e6).
#include <benchmark/benchmark.h>

#include "identify/excitation.hpp"
#include "identify/fit.hpp"
#include "model/joint.hpp"

namespace {
using namespace jointdyn;

identify::Measurement step_record(long n) {
  const model::JointParams p = model::paper_joint1();
  identify::ExcitationOptions e;
  e.kind = identify::InputKind::Step;
  e.amplitude_V = 12;
  e.dt_s = 1e-4;
  e.duration_s = static_cast<double>(n - 1) * e.dt_s;
  e.step_time_s = 0.001;
  const auto t = identify::time_grid(e.duration_s, e.dt_s);
  identify::SensorOptions s;
  s.position_noise_rad = 1e-4;
  s.current_noise_A = 1e-3;
  s.seed = 3;
  return identify::synthesize(p, t, identify::excitation(t, e), s);
}

void BM_FitStep10k(benchmark::State& state) {
  const auto m = step_record(10000);
  identify::FitOptions o;
  int iters = 0;
  for (auto _ : state) {
    const auto s = identify::fit({m}, o);
    iters = s.iterations;
    benchmark::DoNotOptimize(s.params);
  }
  state.counters["lm_iterations"] = iters;
}
BENCHMARK(BM_FitStep10k)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_FitStepScaling(benchmark::State& state) {
  const auto m = step_record(state.range(0));
  identify::FitOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(identify::fit({m}, o).params);
  state.SetComplexityN(state.range(0));
  state.counters["us_per_sample"] =
      benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate |
                                                                  benchmark::Counter::kInvert);
}
BENCHMARK(BM_FitStepScaling)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oN);

}  // namespace
BENCHMARK_MAIN();
