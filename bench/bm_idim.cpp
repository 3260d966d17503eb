// bench/bm_idim.cpp: IDIM-LS on an EMPS-sized record (24841 samples at 1 kHz, 24.8 s): the whole
// fit (Butterworth filtfilt, central differences, decimation x10 of 5 columns, OLS by SVD), and
// its parts. Synthetic motion with exact inverse-dynamics force, fixed seed for the noise.
// The record length is swept (Arg) to show the cost is linear in the samples.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "identify/idim.hpp"
#include "identify/mechanical.hpp"

using namespace jointdyn::identify;

namespace {
constexpr double kPi = 3.14159265358979323846;

MechanicalRecord record(int n) {
  MechanicalRecord r;
  std::mt19937 rng(42);
  std::normal_distribution<double> enc(0.0, 5e-8);  // EMPS encoder step ~5e-8 m
  for (int k = 0; k < n; ++k) {
    const double t = k * 1e-3, w1 = 2 * kPi * 0.5, w2 = 2 * kPi * 1.7;
    const double q = 0.1 * std::sin(w1 * t) + 0.02 * std::sin(w2 * t + 0.3);
    const double qd = 0.1 * w1 * std::cos(w1 * t) + 0.02 * w2 * std::cos(w2 * t + 0.3);
    const double qdd = -0.1 * w1 * w1 * std::sin(w1 * t) - 0.02 * w2 * w2 * std::sin(w2 * t + 0.3);
    const double F = 95.0 * qdd + 203.0 * qd + 20.4 * (qd > 0 ? 1 : -1) - 3.2;
    r.t_s.push_back(t);
    r.position.push_back(q + enc(rng));
    r.input.push_back(F / 35.15);
  }
  return r;
}

IdimOptions emps_options() {
  IdimOptions o;
  o.input_gain = 35.15;
  return o;
}
}  // namespace

static void BM_IdimFit(benchmark::State& st) {
  const MechanicalRecord r = record(static_cast<int>(st.range(0)));
  const IdimOptions o = emps_options();
  for (auto _ : st) {
    const IdimSummary s = fit_idim(r, o);
    if (s.status != IdimStatus::Solved) st.SkipWithError(s.message.c_str());
    benchmark::DoNotOptimize(s.theta.data());
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
BENCHMARK(BM_IdimFit)->Arg(24841)->Arg(6000)->Arg(100000)->Unit(benchmark::kMillisecond);

static void BM_ButterworthFiltfilt(benchmark::State& st) {
  const MechanicalRecord r = record(24841);
  const Sos sos = butterworth_lowpass(4, 100.0, 1000.0);
  for (auto _ : st) benchmark::DoNotOptimize(filtfilt(sos, r.position).data());
}
BENCHMARK(BM_ButterworthFiltfilt)->Unit(benchmark::kMicrosecond);

static void BM_Decimate10(benchmark::State& st) {
  const MechanicalRecord r = record(24841);
  for (auto _ : st) benchmark::DoNotOptimize(decimate(r.input, 10).data());
}
BENCHMARK(BM_Decimate10)->Unit(benchmark::kMicrosecond);

static void BM_OrdinaryLeastSquares(benchmark::State& st) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd X(2475, 4);  // EMPS after decimation: 2475 rows, 4 parameters
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = 0; j < X.cols(); ++j) X(i, j) = n01(rng);
  Eigen::VectorXd y = X * Eigen::Vector4d(95, 203, 20, -3) + 0.1 * Eigen::VectorXd::NullaryExpr(X.rows(), [&] { return n01(rng); });
  for (auto _ : st) benchmark::DoNotOptimize(ordinary_least_squares(X, y).theta.data());
}
BENCHMARK(BM_OrdinaryLeastSquares)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
