// bench/bm_scaling.cpp: the scaling study of issue 6. Fit time and peak memory of one
// identify::fit for 1e3, 1e4, 1e5 and 1e6 samples of the paper's joint I (Table 2, B = 0.001),
// recorded at 2 kHz with a +-6 V random binary input (20 ms bits), position and current measured
// with seeded white noise (1e-4 rad, 1e-3 A). Records are built in memory with
// analysis::simulate (exact ZOH), not read from files. BM_FitSamples uses dt = 5e-4 s as a CSV
// would give it; BM_FitSamplesBinaryDt uses dt = 2^-11 s, whose time stamps are exact in binary
// (a diagnostic: the two agree once the discretization cache tolerates |t| eps jitter).
// Target: fit time linear in samples from 1e4 to 1e6, within 1.3x of linear per decade
// (time(10 N) / time(N) <= 13). Peak memory: VmHWM of a fresh child process per size (this program
// re-executed with --memory-child=N,fit), minus that of a child that only builds the record.
//   build-bench/bench/bm_scaling --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <cstring>
#include <random>
#include <string>

#include "analysis/simulate.hpp"
#include "identify/fit.hpp"
#include "model/joint.hpp"

namespace {
using namespace jointdyn;

//! 2 kHz as written in a CSV (5e-4 s: not a binary fraction, so t[k+1] - t[k] jitters by ~|t| eps).
constexpr double kDt_s = 5e-4;
//! 2048 Hz (2^-11 s): every t[k] = k dt and every difference is exact in binary.
constexpr double kBinaryDt_s = 1.0 / 2048.0;

model::Lumped<double> paper_joint1() { return model::lump(model::paper_joint1()); }

identify::Measurement record(size_t n, unsigned seed, double dt_s = kDt_s) {
  std::mt19937 rng(seed);
  std::vector<double> t(n), u(n);
  const size_t bit = static_cast<size_t>(0.02 / dt_s + 0.5);
  double level = 6.0;
  for (size_t k = 0; k < n; ++k) {
    t[k] = static_cast<double>(k) * dt_s;
    if (k % bit == 0) level = (rng() & 1u) ? 6.0 : -6.0;
    u[k] = level;
  }
  const analysis::Trajectory x = analysis::simulate(paper_joint1(), t, u);
  std::normal_distribution<double> noise(0.0, 1.0);
  identify::Measurement m;
  m.source = "synthetic";
  m.t_s = t;
  m.voltage_V = u;
  m.position_rad = x.position_rad;
  m.current_A = x.current_A;
  for (auto& q : m.position_rad) q += 1e-4 * noise(rng);
  for (auto& i : m.current_A) i += 1e-3 * noise(rng);
  return m;
}

void fit_samples(benchmark::State& state, double dt_s) {
  const size_t n = static_cast<size_t>(state.range(0));
  const std::vector<identify::Measurement> recs{record(n, 7, dt_s)};
  identify::FitSummary s;
  for (auto _ : state) {
    s = identify::fit(recs, identify::FitOptions{});
    benchmark::DoNotOptimize(s.final_cost);
  }
  if (s.status != identify::FitStatus::Converged) state.SkipWithError(("fit: " + s.message).c_str());
  state.counters["samples"] = static_cast<double>(n);
  state.counters["iterations"] = s.iterations;
  state.counters["starts"] = s.starts;
  state.counters["time_per_sample"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
  state.counters["max_rel_err"] = [&] {
    const auto p = paper_joint1();
    const double truth[6] = {p.J, p.B, p.R, p.L, p.Kt, p.Kb};
    double e = 0;
    for (int i = 0; i < 6; ++i) e = std::max(e, std::abs(s.params[i] - truth[i]) / truth[i]);
    return e;
  }();
  state.SetItemsProcessed(static_cast<int64_t>(n) * state.iterations());
}

void BM_FitSamples(benchmark::State& state) { fit_samples(state, kDt_s); }
void BM_FitSamplesBinaryDt(benchmark::State& state) { fit_samples(state, kBinaryDt_s); }
BENCHMARK(BM_FitSamplesBinaryDt)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FitSamplesBinaryDt)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(1);
BENCHMARK(BM_FitSamples)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FitSamples)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1)->Repetitions(3);

//! The child's work: build the record and (fit = true) fit it, then print its peak resident
//! memory (VmHWM of /proc/self/status, KiB). VmHWM belongs to the process image started by exec, so
//! unlike ru_maxrss (which Linux carries across execve from the forking parent) it sees nothing
//! of the parent's heap. Exit 0 on success.
int memory_child(size_t n, bool fit) {
  {
    const std::vector<identify::Measurement> recs{record(n, 7)};
    if (fit && identify::fit(recs, identify::FitOptions{}).status != identify::FitStatus::Converged) return 3;
  }
  std::ifstream st("/proc/self/status");
  std::string line;
  while (std::getline(st, line))
    if (line.rfind("VmHWM:", 0) == 0) {
      std::printf("%ld\n", std::strtol(line.c_str() + 6, nullptr, 10));
      return 0;
    }
  return 4;
}

//! Peak resident memory (KiB) of a fresh process (this program re-executed with --memory-child)
//! that builds the record and fits it, or only builds it; -1 on failure.
long child_peak_kib(size_t n, bool fit) {
  char exe[4096];
  const ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (len <= 0) return -1;
  exe[len] = 0;
  const std::string cmd =
      "'" + std::string(exe) + "' --memory-child=" + std::to_string(n) + (fit ? ",fit" : ",data");
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  long kib = -1;
  if (std::fscanf(p, "%ld", &kib) != 1) kib = -1;
  return pclose(p) == 0 ? kib : -1;
}

void BM_FitPeakMemory(benchmark::State& state) {
  const size_t n = static_cast<size_t>(state.range(0));
  long with_fit = -1, data_only = -1;
  for (auto _ : state) {
    with_fit = child_peak_kib(n, true);
    data_only = child_peak_kib(n, false);
  }
  if (with_fit < 0 || data_only < 0) state.SkipWithError("child process failed");
  state.counters["peak_MiB"] = static_cast<double>(with_fit) / 1024.0;
  state.counters["data_MiB"] = static_cast<double>(data_only) / 1024.0;
  state.counters["fit_extra_MiB"] = static_cast<double>(with_fit - data_only) / 1024.0;
  state.counters["bytes_per_sample"] = static_cast<double>(with_fit - data_only) * 1024.0 / static_cast<double>(n);
}
BENCHMARK(BM_FitPeakMemory)->Arg(1000)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)
    ->UseRealTime()->Iterations(1)->Repetitions(1);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strncmp(argv[1], "--memory-child=", 15) == 0) {
    const char* spec = argv[1] + 15;
    return memory_child(static_cast<size_t>(std::strtoull(spec, nullptr, 10)), std::strstr(spec, ",fit") != nullptr);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
