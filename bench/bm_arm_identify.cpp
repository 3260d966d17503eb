// bench/bm_arm_identify.cpp: arm identification (issue 25). IDIM-WLS of the Panda (7 joints, 70
// base parameters with armature, viscous, Coulomb and offset per joint) from a 20 000-sample
// synthetic log with a logger's faults (tests/arm_log_util.hpp): target <= 1 s. Also the pieces:
// the base parameters (random-state QR), one regressor evaluation, and `excite`'s trajectory search
// for the 7 joints (target <= 10 s).
#include <benchmark/benchmark.h>

#include "arm_log_util.hpp"
#include "design/arm_excitation.hpp"
#include "identify/arm_fit.hpp"
#include "io/config/urdf_reader.hpp"
#include "model/arm_base_parameters.hpp"

namespace {
using namespace jointdyn;

const model::ArmModel& panda() {
  static const model::ArmModel arm = [] {
    model::ArmModel a;
    a.segments = io::read_urdf_chain(JOINTDYN_SOURCE_DIR "/../shared/data/arms/panda.urdf", "panda_link0", "panda_link7");
    for (const auto* s : a.moving()) {
      model::JointParams m;
      m.name = s->joint_name, m.gear_ratio = 100.0, m.motor_inertia_kg_m2 = 5e-5, m.motor_damping_Nms_per_rad = 1e-4;
      a.motors.push_back(m);
    }
    return a;
  }();
  return arm;
}

void BM_ArmRegressorPanda(benchmark::State& state) {
  const model::ArmRegressor reg(panda());
  Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3), qd = Eigen::VectorXd::Constant(7, 0.5),
                  qdd = Eigen::VectorXd::Constant(7, -1.0);
  Eigen::MatrixXd Y(7, reg.num_parameters());
  for (auto _ : state) {
    reg.compute(q, qd, qdd, Y);
    benchmark::DoNotOptimize(Y.data());
    q[1] += 1e-9;
  }
}
BENCHMARK(BM_ArmRegressorPanda)->Unit(benchmark::kMicrosecond);

void BM_ArmBaseParametersPanda(benchmark::State& state) {
  const model::ArmRegressor reg(panda());
  for (auto _ : state) benchmark::DoNotOptimize(model::base_parameters(reg, panda()).count());
}
BENCHMARK(BM_ArmBaseParametersPanda)->Unit(benchmark::kMillisecond);

void BM_ArmIdentifyPanda(benchmark::State& state) {
  const model::ArmModel& arm = panda();
  const model::ArmRegressor reg(arm);
  const model::ArmDynamics dyn(arm);
  test::ArmFriction fr;
  fr.fv = Eigen::VectorXd::Constant(7, 1.0), fr.fc = Eigen::VectorXd::Constant(7, 0.5);
  fr.offset = Eigen::VectorXd::Constant(7, 0.1);
  test::ArmLogOptions lo;
  lo.logger_faults = false;
  lo.duration_s = static_cast<double>(state.range(0)) * 1e-3 - 1e-3;  // 1 kHz: range(0) samples
  lo.noise_Nm = 0.05;
  lo.amplitude_rad = 0.5;
  const identify::ArmRecord rec = test::synthetic_arm_log(dyn, fr, lo);
  for (auto _ : state) {
    // The whole identification: base parameters, signals, regressor, decimation, WLS.
    const model::BaseParameters base = model::base_parameters(reg, arm);
    const identify::ArmFitSummary f = identify::fit_arm(reg, base, rec, {});
    benchmark::DoNotOptimize(f.theta.data());
    state.counters["status"] = static_cast<double>(f.status);
    state.counters["base_parameters"] = base.count();
  }
  state.counters["samples"] = static_cast<double>(rec.t_s.size());
}
BENCHMARK(BM_ArmIdentifyPanda)->Arg(20000)->Unit(benchmark::kMillisecond)->Iterations(3);

// The exciting trajectory for the 7 joints (5 harmonics, COBYLA, default 1500 evaluations): target <= 10 s.
void BM_ArmExcitePanda(benchmark::State& state) {
  const model::ArmRegressor reg(panda());
  const model::BaseParameters base = model::base_parameters(reg, panda());
  std::vector<std::pair<double, double>> lim;
  for (const auto* s : panda().moving()) lim.emplace_back(s->min_rad, s->max_rad);
  for (auto _ : state) {
    const design::ExcitationResult r = design::optimize_excitation(reg, base, lim, {});
    state.counters["condition_number"] = r.condition_number;
    state.counters["initial_condition_number"] = r.initial_condition_number;
    state.counters["evaluations"] = r.evaluations;
  }
}
BENCHMARK(BM_ArmExcitePanda)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
