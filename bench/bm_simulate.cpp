// bench/bm_simulate.cpp: exact-ZOH simulation of N samples (double) and one residual+Jacobian
// evaluation of the fit's whole-record cost (Jet<6>), paper joint I.
#include <benchmark/benchmark.h>

#include "analysis/simulate.hpp"
#include "identify/excitation.hpp"
#include "identify/record_cost.hpp"
#include "model/joint.hpp"

namespace {
using namespace jointdyn;

model::JointParams joint1() { return model::paper_joint1(); }

void BM_SimulateZoh(benchmark::State& state) {
  const auto t = identify::time_grid(static_cast<double>(state.range(0) - 1) * 1e-4, 1e-4);
  identify::ExcitationOptions e;
  e.kind = identify::InputKind::Prbs;
  const auto V = identify::excitation(t, e);
  const auto m = model::lump(joint1());
  for (auto _ : state) benchmark::DoNotOptimize(analysis::simulate(m, t, V).position_rad.data());
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_SimulateZoh)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond)->Complexity(benchmark::oN);

void BM_RecordCostJacobian(benchmark::State& state) {
  const auto t = identify::time_grid(static_cast<double>(state.range(0) - 1) * 1e-4, 1e-4);
  identify::ExcitationOptions e;
  e.kind = identify::InputKind::Prbs;
  const auto meas = identify::synthesize(joint1(), t, identify::excitation(t, e), identify::SensorOptions{});
  std::vector<identify::internal::ChannelData> ch{{0, &meas.position_rad, 1e-4}, {2, &meas.current_A, 1e-3}};
  identify::internal::RecordCost cost(meas, ch, true, 1.0, identify::internal::Robust{});
  double theta[6] = {-6.9, -6.9, 0.9, -5.5, -2.3, -2.3}, extra[6] = {0, 0, 0, 0, 0, 0};
  const double* par[2] = {theta, extra};
  std::vector<double> r(static_cast<size_t>(cost.num_residuals())), j0(r.size() * 6), j1(r.size() * 6);
  double* jac[2] = {j0.data(), j1.data()};
  for (auto _ : state) benchmark::DoNotOptimize(cost.Evaluate(par, r.data(), jac));
  state.SetComplexityN(state.range(0));
}
BENCHMARK(BM_RecordCostJacobian)->RangeMultiplier(10)->Range(1000, 100000)->Unit(benchmark::kMicrosecond);

}  // namespace
BENCHMARK_MAIN();
