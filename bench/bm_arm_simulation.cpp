// bench/bm_arm_simulation.cpp: 10 s of the coupled arm under a 1 kHz position loop (issue 12:
// <= 200 ms), dopri5 with the default tolerances (1e-8), gravity on, every joint stepped, and the
// whole `arm --simulate` pipeline (coupled + independent + figures). Arms: the PUMA 560's first
// three links (configs/puma560.yaml, KDL dynamics: the target case) and the closed-form
// two-link arm of tests/two_link_closed_form.hpp with PUMA-like motors (Jm = 200e-6 kg m^2).
#include <benchmark/benchmark.h>

#include <cmath>

#include "analysis/arm_simulation.hpp"
#include "io/config/arm_config.hpp"
#include "model/arm_dynamics.hpp"
#include "pipeline/arm_simulation.hpp"
#include "two_link_closed_form.hpp"

namespace {
using namespace jointdyn;

std::vector<analysis::JointServo> puma_like_drives() {
  const double gear[] = {62.6111, 107.815};
  std::vector<analysis::JointServo> d(2);
  for (size_t j = 0; j < d.size(); ++j) {
    d[j].motor.name = "joint" + std::to_string(j + 1);
    d[j].motor.motor_inertia_kg_m2 = 200e-6;
    d[j].motor.motor_damping_Nms_per_rad = 1.48e-3;
    d[j].motor.resistance_ohm = 2.1;
    d[j].motor.inductance_H = 2e-3;
    d[j].motor.torque_constant_Nm_per_A = d[j].motor.back_emf_V_s_per_rad = 0.228;
    d[j].motor.gear_ratio = gear[j];
    d[j].loop_gain_V_per_rad = 10.0 * gear[j] * 0.228;  // outer time constant n Ke / Kp = 0.1 s
    d[j].coulomb_friction_Nm = 0.5;
  }
  return d;
}

void BM_ArmCoupled10s1kHz(benchmark::State& state) {
  const test::TwoLinkClosedForm arm(test::TwoLinkParams{});
  const auto drives = puma_like_drives();
  analysis::ArmSimulationOptions o;
  o.duration_s = 10.0;
  o.sample_rate_hz = 1000.0;
  analysis::ArmStart s;
  s.q_rad = Eigen::Vector2d(0.2, 0.4);
  const Eigen::VectorXd ref = Eigen::Vector2d(0.7, -0.1);
  long steps = 0;
  for (auto _ : state) {
    const auto tr = analysis::simulate_coupled(arm, drives, s, ref, o);
    steps = tr.steps;
    benchmark::DoNotOptimize(tr.q_rad.data());
  }
  state.counters["dopri5_steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_ArmCoupled10s1kHz)->Unit(benchmark::kMillisecond);

// PUMA 560 (3 DOF, KDL), its config's motors, Kp = 10 n Ke (outer time constant 0.1 s), gravity on,
// every joint stepped from q = (0, 0.3, -0.5).
void BM_PumaCoupled10s1kHz(benchmark::State& state) {
  const io::ArmConfig cfg = io::load_arm_config(JOINTDYN_SOURCE_DIR "/configs/puma560.yaml");
  const model::ArmDynamics arm(cfg.arm);
  std::vector<analysis::JointServo> servos;
  for (const auto& m : cfg.arm.motors) {
    analysis::JointServo s;
    s.motor = m;
    s.loop_gain_V_per_rad = 10.0 * m.gear_ratio * m.back_emf_V_s_per_rad;
    servos.push_back(s);
  }
  analysis::ArmSimulationOptions o;
  o.duration_s = 10.0;
  o.sample_rate_hz = 1000.0;
  if (state.range(0) > 0) o.ode.abs_tol = o.ode.rel_tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  analysis::ArmStart s;
  s.q_rad = Eigen::Vector3d(0.0, 0.3, -0.5);
  const Eigen::VectorXd ref = Eigen::Vector3d(0.5, 0.8, -1.0);
  long steps = 0;
  for (auto _ : state) {
    const auto tr = analysis::simulate_coupled(arm, servos, s, ref, o);
    steps = tr.steps;
    benchmark::DoNotOptimize(tr.q_rad.data());
  }
  state.counters["dopri5_steps"] = static_cast<double>(steps);
}
// Argument: tolerance 10^-arg (0: the default, ArmSimulationOptions::ode).
BENCHMARK(BM_PumaCoupled10s1kHz)->Arg(0)->Arg(7)->Arg(9)->Unit(benchmark::kMillisecond);

void BM_ArmSimulatePipeline10s1kHz(benchmark::State& state) {
  const test::TwoLinkClosedForm arm(test::TwoLinkParams{});
  pipeline::ArmSimulateRequest r;
  r.steps = {"joint1=0.5", "joint2=-0.5"};
  r.q0_rad = {0.2, 0.4};
  r.duration_s = 10.0;
  r.sample_rate_hz = 1000.0;
  for (auto _ : state) benchmark::DoNotOptimize(pipeline::simulate_arm(arm, puma_like_drives(), r).joints.data());
}
BENCHMARK(BM_ArmSimulatePipeline10s1kHz)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
