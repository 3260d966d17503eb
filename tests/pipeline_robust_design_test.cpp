// tests/pipeline_robust_design_test.cpp: issue 13 acceptance, robust design of an arm over its
// workspace (Kp fixed at 1, B and n free, classic margins): the margins recomputed at 1000 random
// configurations, straight from the arm geometry and the margins code (not through the design's
// own evaluation), never fall below the bounds (0.01 slack). Prints the robust-vs-nominal table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "analysis/margins.hpp"
#include "io/config/arm_config.hpp"
#include "model/arm_dynamics.hpp"
#include "pipeline/robust_design.hpp"

namespace jointdyn::pipeline {
namespace {

struct ArmRun {
  io::ModelConfig cfg;
  io::DesignSettings ds;
  std::vector<RobustJointDesign> joints;
};

ArmRun robust_arm(const std::string& config) {
  ArmRun r;
  r.cfg = io::load_model_config(std::string(JOINTDYN_SOURCE_DIR) + "/" + config);
  r.ds = io::load_design_settings(r.cfg.path, &r.cfg);
  r.ds.robust_workspace = true;
  r.joints = robust_design_joints(r.ds, r.cfg, "", std::nullopt);
  return r;
}

// Joint j's link inertia at a random configuration (the test's own sampler and seed).
using InertiaSampler = std::function<double(size_t joint, std::mt19937_64& rng)>;

void check_random_configurations(const ArmRun& r, const InertiaSampler& sample, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::printf("| joint | robust B | robust n | robust peak dB | worst GM dB (1000 q) | worst PM deg (1000 q) | "
              "nominal B | nominal n | nominal peak dB | nominal worst GM | nominal worst PM |\n");
  for (const auto& j : r.joints) {
    ASSERT_TRUE(j.summary.ok()) << j.problem.name << ": " << j.summary.design.message;
    const model::JointParams designed = design::apply(j.problem, j.summary.design.x);
    double worst_gm = HUGE_VAL, worst_pm = HUGE_VAL;
    for (int k = 0; k < 1000; ++k) {
      model::JointParams p = designed;
      p.link_inertia_kg_m2 = sample(j.joint_index, rng);
      const analysis::Margins m = analysis::stability_margins(analysis::open_loop({p, r.cfg.analysis}), r.cfg.analysis.margins);
      ASSERT_TRUE(m.closed_loop_stable) << j.problem.name << " configuration " << k;
      ASSERT_GE(m.gm_dB, 6.0 - 0.01) << j.problem.name << " configuration " << k << " Jl = " << p.link_inertia_kg_m2;
      ASSERT_GE(m.pm_deg, 45.0 - 0.01) << j.problem.name << " configuration " << k << " Jl = " << p.link_inertia_kg_m2;
      worst_gm = std::min(worst_gm, m.gm_dB);
      worst_pm = std::min(worst_pm, m.pm_deg);
    }
    const auto& s = j.summary;
    double nom_gm = NAN, nom_pm = NAN;
    for (const auto& e : s.nominal_certificate.entries) {
      if (e.name == "gm_min_dB") nom_gm = e.worst_value;
      if (e.name == "pm_min_deg") nom_pm = e.worst_value;
    }
    std::printf("| %s | %.4g | %.4g | %.3f | %.2f | %.2f | %.4g | %.4g | %.3f | %.2f | %.2f |\n", j.problem.name.c_str(),
                s.design.x[0], s.design.x[1], s.design.objective, worst_gm, worst_pm, s.nominal.x[0], s.nominal.x[1],
                s.nominal.objective, nom_gm, nom_pm);
  }
}

TEST(PipelineRobustDesign, PaperArmHoldsItsMarginsAtRandomConfigurations) {
  const ArmRun r = robust_arm("configs/design_arm.yaml");
  ASSERT_EQ(r.joints.size(), 3u);
  const model::Arm arm = *r.cfg.arm;
  std::uniform_real_distribution<double> q1(arm.joints[1].min_rad, arm.joints[1].max_rad);
  std::uniform_real_distribution<double> q2(arm.joints[2].min_rad, arm.joints[2].max_rad);
  check_random_configurations(
      r, [&](size_t j, std::mt19937_64& rng) { return model::link_inertia_kg_m2(arm, static_cast<int>(j), q1(rng), q2(rng)); },
      13);
  // The shoulder's inertia moves with the elbow: its set is a real interval.
  ASSERT_EQ(r.joints[1].summary.set.ranges.size(), 1u);
  EXPECT_LT(r.joints[1].summary.set.ranges[0].lo, r.joints[1].summary.set.ranges[0].hi);
}

TEST(PipelineRobustDesign, PumaArmHoldsItsMarginsAtRandomConfigurationsAndTheNominalDoesNot) {
  const io::ArmConfig arm = io::load_arm_config(std::string(JOINTDYN_SOURCE_DIR) + "/configs/puma560.yaml");
  const auto ws = rigid_arm_workspaces(arm.arm);
  ArmRun r;
  r.cfg = rigid_arm_model_config(arm, ws);
  r.ds = io::default_design_settings(r.cfg);
  r.ds.variables = {{"B", 1e-5, 10.0, {}}, {"n", 1.0, 300.0, {}}};
  r.ds.robust_workspace = true;
  r.joints = robust_design_joints(r.ds, r.cfg, "", std::nullopt, &ws);
  ASSERT_EQ(r.joints.size(), 3u);
  const model::ArmDynamics dyn(arm.arm);  // M(q) straight from KDL, the test's own copy
  const auto moving = arm.arm.moving();
  check_random_configurations(
      r,
      [&](size_t j, std::mt19937_64& rng) {
        Eigen::VectorXd q(static_cast<Eigen::Index>(moving.size()));
        for (size_t i = 0; i < moving.size(); ++i)
          q[static_cast<Eigen::Index>(i)] =
              std::uniform_real_distribution<double>(moving[i]->min_rad, moving[i]->max_rad)(rng);
        Eigen::MatrixXd M;
        dyn.mass_matrix(q, M);
        return M(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j));
      },
      560);
  // Designed at the nominal pose (every joint at 0), the shoulder falls below PM = 45 deg at its
  // heaviest pose: the robust design is what holds.
  bool nominal_fails = false;
  for (const auto& e : r.joints[1].summary.nominal_certificate.entries) nominal_fails = nominal_fails || !e.satisfied;
  EXPECT_TRUE(nominal_fails);
}

}  // namespace
}  // namespace jointdyn::pipeline
