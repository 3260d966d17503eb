// The worst margins of a rigid-body arm over its workspace (pipeline/arm_margins.hpp) on the PUMA 560
// at Kp = 250 V/rad (P, and PD where the worst GM and PM sit at opposite ends of the inertia range):
// each worst GM and PM is no better than the smallest over a brute-force grid of poses over the
// joint limits and within a small tolerance of it; the margins at the reported pose
// equal those of the joint model written as a joint config at that pose's M_ii and read back (the
// `jointdyn margins JOINT.yaml` path); the nominal pose's are the report's joint margins; --set
// JOINT.KEY changes only that joint; an unknown --joint is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "analysis/loop_report.hpp"
#include "analysis/loop_spec.hpp"
#include "core/error.hpp"
#include "io/writers/joint_writer.hpp"
#include "io/config/model_config.hpp"
#include "model/arm_dynamics.hpp"
#include "pipeline/arm_margins.hpp"

namespace jointdyn {
namespace {

const char* kPuma = JOINTDYN_SOURCE_DIR "/configs/puma560.yaml";

pipeline::ArmMarginsRun puma(const std::vector<std::string>& set = {"Kp=250"}) {
  pipeline::ArmMarginsRequest q;
  q.config = kPuma;
  q.set = set;
  return pipeline::run_arm_margins(q);
}

analysis::LoopReport margins_at(const pipeline::ArmMarginsRun& run, size_t i, double Jl) {
  model::JointParams j = run.cfg.joints[i];
  j.link_inertia_kg_m2 = Jl;
  j.total_inertia_kg_m2 = std::nan("");
  const auto& a = run.cfg.analysis;
  return analysis::analyze(analysis::open_loop({j, a}), a.margins, a.peak);
}

// Every joint's worst GM and PM against the smallest over a grid of poses over the joint limits.
void expect_worst_matches_grid(const pipeline::ArmMarginsRun& run) {
  ASSERT_EQ(run.joints.size(), 3u);
  const model::ArmDynamics dyn(run.arm.arm);
  const auto moving = run.arm.arm.moving();
  const int n = 31;
  Eigen::VectorXd q(3);
  Eigen::MatrixXd M;
  for (size_t i = 0; i < 3; ++i) {
    double gm = INFINITY, pm = INFINITY, gm_hi = -INFINITY, pm_hi = -INFINITY;
    for (double q1 : {0.0, 1.3})  // the base axis is vertical: M does not depend on q1
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          q << q1, moving[1]->min_rad + (moving[1]->max_rad - moving[1]->min_rad) * a / (n - 1),
              moving[2]->min_rad + (moving[2]->max_rad - moving[2]->min_rad) * b / (n - 1);
          dyn.mass_matrix(q, M);
          const auto r = margins_at(run, i, M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
          gm = std::min(gm, r.margins.gm_dB), gm_hi = std::max(gm_hi, r.margins.gm_dB);
          pm = std::min(pm, r.margins.pm_deg), pm_hi = std::max(pm_hi, r.margins.pm_deg);
        }
    const auto& m = run.joints[i];
    SCOPED_TRACE(m.name);
    const double wgm = m.worst_gm.report.margins.gm_dB, wpm = m.worst_pm.report.margins.pm_deg;
    EXPECT_LE(wgm, gm + 1e-9);
    EXPECT_LE(wpm, pm + 1e-9);
    // The grid's spacing misses the extreme pose by a little: within 2 % of the margin's spread over
    // the grid (the smallest is reached at a pose between grid points, quadratically close).
    EXPECT_NEAR(wgm, gm, 0.02 * (gm_hi - gm) + 1e-9) << "GM over the grid " << gm << " .. " << gm_hi;
    EXPECT_NEAR(wpm, pm, 0.02 * (pm_hi - pm) + 1e-9) << "PM over the grid " << pm << " .. " << pm_hi;
    EXPECT_TRUE(m.stable_everywhere);
  }
}

TEST(PipelineArmMargins, WorstOverTheWorkspaceMatchesABruteForceGrid) {
  const auto run = puma();
  expect_worst_matches_grid(run);
  // The heaviest base inertia (stretched arm) costs joint1 almost 2 deg of PM against the nominal pose.
  EXPECT_NEAR(run.joints[0].nominal.report.margins.pm_deg - run.joints[0].worst_pm.report.margins.pm_deg, 1.885, 0.01);
}

TEST(PipelineArmMargins, PdLoopsWorstGmAndPmAtOppositeEndsOfTheInertiaRange) {
  pipeline::ArmMarginsRequest q;
  q.config = kPuma;
  q.controller = "pd";
  q.set = {"Kp=250", "Kd=2", "Tf=0.001"};
  const auto run = pipeline::run_arm_margins(q);
  expect_worst_matches_grid(run);
  // Joint 2 under PD: the lightest pose has the smallest GM, the heaviest the smallest PM.
  const auto& s = run.joints[1];
  EXPECT_NEAR(s.worst_gm.link_inertia_kg_m2, s.link_inertia_min_kg_m2, 1e-9);
  EXPECT_NEAR(s.worst_pm.link_inertia_kg_m2, s.link_inertia_max_kg_m2, 1e-9);
  EXPECT_LT(s.worst_gm.report.margins.gm_dB, s.nominal.report.margins.gm_dB - 0.5);
  EXPECT_LT(s.worst_pm.report.margins.pm_deg, s.nominal.report.margins.pm_deg - 0.5);
}

TEST(PipelineArmMargins, MarginsAtTheReportedPoseAreTheJointConfigsAtItsInertia) {
  const auto run = puma();
  const model::ArmDynamics dyn(run.arm.arm);
  Eigen::MatrixXd M;
  for (const auto& m : run.joints)
    for (const pipeline::PoseMargins* p : {&m.worst_gm, &m.worst_pm, &m.nominal}) {
      SCOPED_TRACE(m.name);
      ASSERT_EQ(p->q_rad.size(), 3u);
      dyn.mass_matrix(Eigen::Map<const Eigen::VectorXd>(p->q_rad.data(), 3), M);
      const Eigen::Index i = static_cast<Eigen::Index>(m.joint_index);
      EXPECT_NEAR(p->link_inertia_kg_m2, M(i, i), 1e-12 * M(i, i));
      EXPECT_GE(M(i, i), m.link_inertia_min_kg_m2 * (1 - 1e-12));
      EXPECT_LE(M(i, i), m.link_inertia_max_kg_m2 * (1 + 1e-12));
      // The joint model at that inertia as a joint config, read back as `jointdyn margins` reads it.
      model::JointParams j = run.cfg.joints[m.joint_index];
      j.link_inertia_kg_m2 = M(i, i);
      j.total_inertia_kg_m2 = std::nan("");
      const std::string path = ::testing::TempDir() + "arm_margins_joint_" + m.name + ".yaml";
      std::ofstream(path) << "joint:\n" << io::joint_yaml(j);
      const io::ModelConfig c = io::load_model_config(path);
      const auto r = analysis::analyze(analysis::open_loop(io::loop_spec(c, 0)), c.analysis.margins, c.analysis.peak);
      EXPECT_NEAR(p->report.margins.gm_dB, r.margins.gm_dB, 1e-9 * std::abs(r.margins.gm_dB));
      EXPECT_NEAR(p->report.margins.pm_deg, r.margins.pm_deg, 1e-9 * std::abs(r.margins.pm_deg));
      EXPECT_NEAR(p->report.margins.wp_rad_s, r.margins.wp_rad_s, 1e-9 * r.margins.wp_rad_s);
    }
  // The nominal pose: every joint at 0 (inside each range), the inertia design and the report use.
  for (const auto& m : run.joints) {
    EXPECT_EQ(m.nominal.q_rad, std::vector<double>(3, 0.0));
    EXPECT_DOUBLE_EQ(m.nominal.link_inertia_kg_m2, run.cfg.joints[m.joint_index].link_inertia_kg_m2);
  }
}

TEST(PipelineArmMargins, SetOnOneJointChangesThatJointOnly) {
  const auto base = puma();
  const auto geared = puma({"Kp=250", "joint2.gear_ratio=80"});
  EXPECT_EQ(geared.arm.arm.motors[1].gear_ratio, 80.0);
  EXPECT_EQ(geared.arm.sources.to_text().find("cli (--set)") != std::string::npos, true);
  EXPECT_DOUBLE_EQ(geared.joints[0].worst_pm.report.margins.pm_deg, base.joints[0].worst_pm.report.margins.pm_deg);
  EXPECT_DOUBLE_EQ(geared.joints[2].worst_gm.report.margins.gm_dB, base.joints[2].worst_gm.report.margins.gm_dB);
  EXPECT_GT(std::abs(geared.joints[1].worst_gm.report.margins.gm_dB - base.joints[1].worst_gm.report.margins.gm_dB), 0.5);
}

TEST(PipelineArmMargins, OneJointAndUnknownJoint) {
  pipeline::ArmMarginsRequest q;
  q.config = kPuma;
  q.joint = "joint2";
  const auto run = pipeline::run_arm_margins(q);
  ASSERT_EQ(run.joints.size(), 1u);
  EXPECT_EQ(run.joints[0].name, "joint2");
  EXPECT_EQ(run.joints[0].joint_index, 1u);
  q.joint = "joint9";
  try {
    pipeline::run_arm_margins(q);
    ADD_FAILURE() << "no error for joint9";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joint9"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jointdyn
