// bench/bm_drive.cpp: the drive check of issue 22 on its trial (configs/puma560_re40.yaml, PUMA
// 560 links 1-3, RE 40 motors, 48 V / 10 A): one task check (the arm's inverse dynamics along
// three 1 rad / 1 s minimum-jerk moves at 1 ms plus the coupled simulation of the same task with
// the amplifiers, target <= 50 ms), the gear interval of the three joints (design::gear_interval
// on the sampled task), the whole --gear-range pipeline (with the workspace's gravity search), and a
// design with the task (n searched inside the intervals, then the certificate's run), and the
// README's PID design of configs/puma560_re40_pid.yaml.
#include <benchmark/benchmark.h>

#include <cmath>

#include "analysis/arm_simulation.hpp"
#include "design/drive_limits.hpp"
#include "io/config/arm_config.hpp"
#include "model/arm_dynamics.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/design_prep.hpp"
#include "pipeline/drive_design.hpp"

namespace {
using namespace jointdyn;

const std::string kTrial = std::string(JOINTDYN_SOURCE_DIR) + "/configs/puma560_re40.yaml";
const std::string kPidTrial = std::string(JOINTDYN_SOURCE_DIR) + "/configs/puma560_re40_pid.yaml";

analysis::ArmReference trial_moves() {
  analysis::ArmReference r;
  for (int j = 0; j < 3; ++j) r.joints.push_back(analysis::minimum_jerk_profile(0.0, 1.0, 1.0));
  return r;
}

// Arguments: the integrator's tolerance 10^-arg0 (0: the default 1e-8); arg1 = 1: the held
// periods less their electrical fast modes (the default), 0: dopri5 on the state itself (the
// reference); arg2 = 1: the PID trial (configs/puma560_re40_pid.yaml) as the design's certificate
// runs it (1.5 s, gravity+task feed-forward).
void BM_DriveTaskCheck(benchmark::State& state) {
  const io::ArmConfig cfg = io::load_arm_config(state.range(2) ? kPidTrial : kTrial);
  const model::ArmDynamics arm(cfg.arm);
  std::vector<analysis::JointServo> drives(3);
  for (size_t j = 0; j < 3; ++j) {
    drives[j].motor = cfg.arm.motors[j];
    drives[j].loop_gain_V_per_rad = cfg.arm.motors[j].loop_gain_V_per_rad;
    drives[j].drive = cfg.drives[j];
  }
  const analysis::ArmReference ref = trial_moves();
  analysis::ArmStart s;
  s.q_rad = Eigen::VectorXd::Zero(3);
  analysis::ArmSimulationOptions o;
  o.duration_s = state.range(2) ? 1.5 : 1.0;
  o.sample_rate_hz = 1000.0;
  if (state.range(2)) o.feedforward = analysis::Feedforward::GravityTask;
  o.electrical_modes = state.range(1) != 0;
  if (state.range(0) > 0) o.ode.abs_tol = o.ode.rel_tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  long steps = 0, rejected = 0;
  for (auto _ : state) {
    const auto tasks = design::task_link_torques(arm, ref, 1.0, 1e-3, true);
    const auto tr = analysis::simulate_coupled(arm, drives, s, ref, o);
    steps = tr.steps;
    rejected = tr.rejected;
    benchmark::DoNotOptimize(tasks.data());
    benchmark::DoNotOptimize(tr.q_rad.data());
  }
  state.counters["dopri5_steps"] = static_cast<double>(steps);
  state.counters["rejected"] = static_cast<double>(rejected);
}
BENCHMARK(BM_DriveTaskCheck)
    ->Args({0, 1, 0})
    ->Args({0, 0, 0})
    ->Args({6, 1, 0})
    ->Args({6, 0, 0})
    ->Args({0, 1, 1})
    ->Args({0, 0, 1})
    ->Unit(benchmark::kMillisecond);

// The inverse-dynamics half of the task check alone (1001 samples x M, C q', g of KDL).
void BM_DriveTaskTorques(benchmark::State& state) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  const model::ArmDynamics arm(cfg.arm);
  const analysis::ArmReference ref = trial_moves();
  for (auto _ : state) {
    const auto tasks = design::task_link_torques(arm, ref, 1.0, 1e-3, true);
    benchmark::DoNotOptimize(tasks.data());
  }
}
BENCHMARK(BM_DriveTaskTorques)->Unit(benchmark::kMillisecond);

void BM_GearIntervalThreeJoints(benchmark::State& state) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  const model::ArmDynamics arm(cfg.arm);
  const auto tasks = design::task_link_torques(arm, trial_moves(), 1.0, 1e-3, true);
  for (auto _ : state)
    for (size_t j = 0; j < 3; ++j) {
      const auto g = design::gear_interval(design::drive_motor(cfg.arm.motors[j]), cfg.drives[j], tasks[j]);
      benchmark::DoNotOptimize(g.n_min);
    }
}
BENCHMARK(BM_GearIntervalThreeJoints)->Unit(benchmark::kMillisecond);

void BM_GearRangePipeline(benchmark::State& state) {
  const io::ArmConfig cfg = io::load_arm_config(kTrial);
  pipeline::DriveDesignRequest req;
  req.task.moves = {"joint1=1:1", "joint2=1:1", "joint3=1:1"};
  for (auto _ : state) {
    const auto r = pipeline::drive_gear_intervals(cfg, req);
    benchmark::DoNotOptimize(r.joints.data());
  }
}
BENCHMARK(BM_GearRangePipeline)->Unit(benchmark::kMillisecond);

// The other target (<= 1 s): `design` of the trial with a free n in [1, 500] and the task:
// the gear intervals first, the three joints designed inside them, the drive check and the task
// simulated at the design (pipeline::run_design, as the CLI and Python run it).
void BM_DesignWithTask(benchmark::State& state) {
  jointdyn::pipeline::DesignSettingsArgs a;
  a.config = kTrial;
  a.vary = {"n=1:500"};
  a.rate.rate_hz = 1000.0;
  a.drive.task.moves = {"joint1=1:1", "joint2=1:1", "joint3=1:1"};
  const auto in = jointdyn::pipeline::design_inputs(a);
  for (auto _ : state) {
    const auto o = jointdyn::pipeline::run_design(in);
    benchmark::DoNotOptimize(o.all_ok);
  }
}
BENCHMARK(BM_DesignWithTask)->Unit(benchmark::kMillisecond);

// The README's PID design (configs/puma560_re40_pid.yaml): n, Kp, Kd, Ki varied, crossover
// objective, 1 kHz, the three moves and gravity+task feed-forward in the certificate's run.
void BM_DesignPidWithTask(benchmark::State& state) {
  jointdyn::pipeline::DesignSettingsArgs a;
  a.config = kPidTrial;
  a.vary = {"n=1:500", "Kp=10:1000", "Kd=0.01:10", "Ki=1:1000"};
  a.objective = "crossover";
  a.rate.rate_hz = 1000.0;
  a.drive.task.moves = {"joint1=1:1", "joint2=1:1", "joint3=1:1"};
  a.drive.feedforward = "gravity+task";
  const auto in = jointdyn::pipeline::design_inputs(a);
  for (auto _ : state) {
    const auto o = jointdyn::pipeline::run_design(in);
    benchmark::DoNotOptimize(o.all_ok);
  }
}
BENCHMARK(BM_DesignPidWithTask)->Unit(benchmark::kMillisecond);

}  // namespace
BENCHMARK_MAIN();
