// tests/pipeline_arm_held_test.cpp: a 7-joint arm with motors on two joints (configs/
// panda_shoulder_elbow.yaml): the joints without motor data are held at their angles. The robust
// design over the workspace holds its margins at random poses of the motorised joints drawn from
// the full chain's own M (the held joints at their angles); a simulated step moves the motorised
// joints only, and the torque a held joint carries is the full chain's gravity torque there.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "analysis/margins.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "model/arm_dynamics.hpp"
#include "pipeline/arm_held.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/robust_design.hpp"

namespace jointdyn::pipeline {
namespace {

bool arms_present() {
  return std::ifstream(std::string(JOINTDYN_SOURCE_DIR) + "/../shared/data/arms/panda.urdf").good();
}

io::ArmConfig panda2() {
  return io::load_arm_config(std::string(JOINTDYN_SOURCE_DIR) + "/configs/panda_shoulder_elbow.yaml");
}

TEST(PipelineArmHeld, RobustDesignCertifiesOverTheMovingJointsWithTheHeldOnesAtTheirPose) {
  if (!arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const io::ArmConfig arm = panda2();
  const auto ws = rigid_arm_workspaces(arm.arm);
  ASSERT_EQ(ws.size(), 2u);
  io::ModelConfig cfg = rigid_arm_model_config(arm, ws);
  ASSERT_EQ(cfg.joints.size(), 2u);
  EXPECT_EQ(cfg.joints[0].name, "panda_joint2");
  EXPECT_EQ(cfg.joints[1].name, "panda_joint4");
  io::DesignSettings ds = io::default_design_settings(cfg);
  ds.variables = {{"B", 1e-5, 10.0, {}}, {"n", 1.0, 300.0, {}}};
  ds.robust_workspace = true;
  const auto joints = robust_design_joints(ds, cfg, "", std::nullopt, &ws);
  ASSERT_EQ(joints.size(), 2u);
  const model::ArmDynamics full(arm.full);  // the test's own M: the 7-joint chain
  const auto moving = arm.arm.moving();
  std::mt19937_64 rng(24);
  for (const auto& j : joints) {
    ASSERT_TRUE(j.summary.ok()) << j.problem.name << ": " << j.summary.design.message;
    const model::JointParams designed = design::apply(j.problem, j.summary.design.x);
    const Eigen::Index row = j.joint_index == 0 ? 1 : 3;  // panda_joint2, panda_joint4 in the full chain
    double lo = HUGE_VAL, hi = 0.0;
    for (int k = 0; k < 500; ++k) {
      Eigen::VectorXd q(2);
      for (int i = 0; i < 2; ++i)
        q[i] = std::uniform_real_distribution<double>(moving[static_cast<size_t>(i)]->min_rad,
                                                      moving[static_cast<size_t>(i)]->max_rad)(rng);
      Eigen::MatrixXd M;
      full.mass_matrix(io::full_pose(arm, q), M);
      model::JointParams p = designed;
      p.link_inertia_kg_m2 = M(row, row);
      lo = std::min(lo, M(row, row)), hi = std::max(hi, M(row, row));
      const analysis::Margins m = analysis::stability_margins(analysis::open_loop({p, cfg.analysis}), cfg.analysis.margins);
      ASSERT_TRUE(m.closed_loop_stable) << j.problem.name << " pose " << k;
      ASSERT_GE(m.gm_dB, 6.0 - 0.01) << j.problem.name << " pose " << k;
      ASSERT_GE(m.pm_deg, 45.0 - 0.01) << j.problem.name << " pose " << k;
    }
    // The set designed for is the held arm's: it covers every sampled pose, and no more than 1 % wider.
    const auto& w = ws[j.joint_index];
    EXPECT_LE(w.J_min, lo * (1 + 1e-9)) << j.problem.name;
    EXPECT_GE(w.J_max, hi * (1 - 1e-9)) << j.problem.name;
    EXPECT_GT(w.J_min, 0.99 * lo) << j.problem.name;
    EXPECT_LT(w.J_max, 1.01 * hi) << j.problem.name;
  }
}

TEST(PipelineArmHeld, SimulatedStepMovesTheMotorisedJointsOnlyAndReportsTheHoldingTorque) {
  if (!arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const io::ArmConfig arm = panda2();
  ArmSimulateRequest req;
  req.steps = {"panda_joint4=-1.2"};
  req.q0_rad = {0.0, -1.57};
  req.loop_gains = {"100"};
  req.duration_s = 0.3;
  const ArmSimulateResult r = simulate_arm(arm, req);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.joints.size(), 2u);
  ASSERT_EQ(r.held.size(), 5u);
  // The elbow moved; the held joints are fixed joints of the simulated arm, at their angles exactly.
  const auto& c = r.coupled;
  EXPECT_GT(std::abs(c.q_rad(static_cast<Eigen::Index>(c.samples()) - 1, 1) + 1.57), 0.1);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(c.samples()); ++k) {
    const Eigen::VectorXd qf = io::full_pose(arm, c.q_rad.row(k).transpose());
    for (size_t h = 0, i = 0; i < arm.motorised.size(); ++i)
      if (!arm.motorised[i]) worst = std::max(worst, std::abs(qf[static_cast<Eigen::Index>(i)] - arm.held_rad[h++]));
  }
  EXPECT_LE(worst, 1e-12);
  // At rest at the start the held joints carry the full chain's gravity torque there.
  const model::ArmDynamics full(arm.full);
  Eigen::VectorXd g;
  full.gravity(io::full_pose(arm, c.q_rad.row(0).transpose()), g);
  const std::vector<int> held_index = {0, 2, 4, 5, 6};
  double g_max = 0.0;
  for (size_t h = 0; h < 5; ++h) {
    EXPECT_EQ(r.held[h].name, arm.held_joints[h]);
    EXPECT_NEAR(r.held[h].torque_Nm, g[held_index[h]], 1e-9) << r.held[h].name;
    g_max = std::max(g_max, std::abs(g[held_index[h]]));
  }
  EXPECT_GT(g_max, 0.5);  // the wrist carries links 6 and 7: not a vacuous check
  // Over the run: the full chain's inverse dynamics at each recorded state, the held joints still.
  std::vector<double> run_max(5, 0.0);
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(c.samples()); ++k) {
    Eigen::VectorXd qd = Eigen::VectorXd::Zero(7), qdd = Eigen::VectorXd::Zero(7), tau;
    qd[1] = c.qd_rad_s(k, 0), qd[3] = c.qd_rad_s(k, 1);
    qdd[1] = c.qdd_rad_s2(k, 0), qdd[3] = c.qdd_rad_s2(k, 1);
    full.inverse_dynamics(io::full_pose(arm, c.q_rad.row(k).transpose()), qd, qdd, tau, false);
    for (size_t h = 0; h < 5; ++h) run_max[h] = std::max(run_max[h], std::abs(tau[held_index[h]]));
  }
  for (size_t h = 0; h < 5; ++h)
    EXPECT_NEAR(r.held[h].torque_max_abs_Nm, run_max[h], 1e-9 * (1 + run_max[h])) << r.held[h].name;
  EXPECT_GT(run_max[3], std::abs(g[5]));  // the elbow's step shakes the wrist: more than its weight
  // A step of a held joint is refused: it has no motor.
  req.steps = {"panda_joint6=1.0"};
  try {
    simulate_arm(arm, req);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'panda_joint6' has no motor data"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jointdyn::pipeline

namespace jointdyn::pipeline {
namespace {

// The largest gravity torque a held joint carries over the motorised joints' workspace: not beaten
// by random poses of the full chain (the held joints at their angles), and reached at rest at the
// nominal pose or above it.
TEST(PipelineArmHeld, WorkspaceGravityOfTheHeldJointsIsNotBeatenByRandomPoses) {
  if (!arms_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const io::ArmConfig arm = panda2();
  auto held = held_joints(arm, motorised_pose(arm));
  add_workspace_gravity(arm, analysis::WorkspaceOptions{}, &held);
  ASSERT_EQ(held.size(), 5u);
  const model::ArmDynamics full(arm.full);
  const auto moving = arm.arm.moving();
  std::mt19937_64 rng(5);
  const std::vector<int> held_index = {0, 2, 4, 5, 6};
  std::vector<double> g_max(5, 0.0);
  for (int k = 0; k < 5000; ++k) {
    Eigen::VectorXd q(2), g;
    for (int i = 0; i < 2; ++i)
      q[i] = std::uniform_real_distribution<double>(moving[static_cast<size_t>(i)]->min_rad,
                                                    moving[static_cast<size_t>(i)]->max_rad)(rng);
    full.gravity(io::full_pose(arm, q), g);
    for (size_t h = 0; h < 5; ++h) g_max[h] = std::max(g_max[h], std::abs(g[held_index[h]]));
  }
  for (size_t h = 0; h < 5; ++h) {
    EXPECT_EQ(held[h].over, "workspace");
    EXPECT_GE(held[h].torque_max_abs_Nm, g_max[h] * (1 - 1e-9) - 1e-12) << held[h].name;
    EXPECT_LE(held[h].torque_max_abs_Nm, g_max[h] * 1.01 + 1e-9) << held[h].name;  // and not far above
    EXPECT_GE(held[h].torque_max_abs_Nm, std::abs(held[h].torque_Nm) - 1e-12) << held[h].name;
  }
  EXPECT_GT(held[3].torque_max_abs_Nm, std::abs(held[3].torque_Nm));  // the wrist's worst is not the nominal pose
}

}  // namespace
}  // namespace jointdyn::pipeline
