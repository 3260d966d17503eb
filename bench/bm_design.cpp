// bench/bm_design.cpp: the design search's cost. Target (issue 5): a full design run for both
// paper joints, global + local stage, at most 50 ms on the 2-core CI machine (median).
//   build-design/bench/bm_design --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "design/optimize.hpp"
#include "io/config/design_config.hpp"
#include "io/config/model_config.hpp"

namespace {
using namespace jointdyn;

// The problems the CLI builds from a config (same path: load, settings, plant).
std::vector<design::DesignProblem> problems(const std::string& config, const std::string& preset,
                                            std::vector<design::Variable> vars = {}) {
  io::ModelConfig cfg = io::load_model_config(std::string(JOINTDYN_SOURCE_DIR) + "/" + config);
  io::DesignSettings ds = io::load_design_settings(cfg.path, &cfg);
  ds.constraints.preset = preset;
  if (!vars.empty()) ds.variables = vars;
  std::vector<design::DesignProblem> out;
  for (size_t j = 0; j < cfg.joints.size(); ++j) out.push_back(io::make_design_problem(ds, cfg, j));
  return out;
}

void run_all(benchmark::State& state, const std::vector<design::DesignProblem>& ps) {
  int evals = 0;
  for (auto _ : state) {
    evals = 0;
    for (const auto& p : ps) {
      const design::DesignSummary s = design::optimize(p);
      if (!s.ok()) state.SkipWithError(s.message.c_str());
      evals += s.evaluations;
      benchmark::DoNotOptimize(s.x);
    }
  }
  state.counters["evaluations"] = evals;
}

// Acceptance figure: both paper joints, paper rule, n = 1, B in [1e-5, 10], GN_ISRES + LN_COBYLA.
void BM_DesignBothPaperJoints_PaperRule(benchmark::State& state) {
  std::vector<design::DesignProblem> ps = problems("configs/paper_joint1.yaml", "paper");
  const auto p2 = problems("configs/paper_joint2.yaml", "paper");
  ps.insert(ps.end(), p2.begin(), p2.end());
  run_all(state, ps);
}
BENCHMARK(BM_DesignBothPaperJoints_PaperRule)->Unit(benchmark::kMillisecond);

void BM_DesignBothPaperJoints_Classic(benchmark::State& state) {
  std::vector<design::DesignProblem> ps = problems("configs/paper_joint1.yaml", "classic");
  const auto p2 = problems("configs/paper_joint2.yaml", "classic");
  ps.insert(ps.end(), p2.begin(), p2.end());
  run_all(state, ps);
}
BENCHMARK(BM_DesignBothPaperJoints_Classic)->Unit(benchmark::kMillisecond);

// The arm, B and n free (configs/design_arm.yaml), three joints.
void BM_DesignArm_BandN(benchmark::State& state) { run_all(state, problems("configs/design_arm.yaml", "classic")); }
BENCHMARK(BM_DesignArm_BandN)->Unit(benchmark::kMillisecond);

// One model evaluation (exact margins + peak + constraints).
void BM_DesignEvaluate(benchmark::State& state) {
  const auto ps = problems("configs/paper_joint1.yaml", "classic");
  for (auto _ : state) benchmark::DoNotOptimize(design::evaluate(ps[0], {0.001}));
}
BENCHMARK(BM_DesignEvaluate)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
