// The workspace search on real arms and continuous joints (pipeline/arm.hpp, analysis/arm_workspace.hpp):
// the Panda's default search (Halton sample plus refinement, the 7-joint case the grid cannot do)
// is not beaten by 10^5 seeded random poses by more than 0.5 % on any extreme; a grid that
// cannot finish in the budget is refused before it starts, with its estimate; a continuous joint
// has no range to warn about and is searched over one period.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "analysis/arm_workspace.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "model/arm_dynamics.hpp"
#include "pipeline/arm.hpp"

namespace jointdyn {
namespace {
constexpr double kPi = 3.14159265358979323846;

bool panda_present() { return std::ifstream(JOINTDYN_SOURCE_DIR "/../shared/data/arms/panda.urdf").good(); }

struct Extremes {
  std::vector<double> m_min, m_max, g_max, c_max;
};

// Extremes over `count` uniform random poses in the joint box (seeded).
Extremes random_extremes(const model::ArmModel& arm, int count, unsigned seed) {
  const model::ArmDynamics dyn(arm);
  const auto limits = analysis::joint_limits(arm);
  const auto drives = analysis::joint_drives(arm);
  const int n = dyn.dof();
  Extremes e{std::vector<double>(n, INFINITY), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
             std::vector<double>(n, 0.0)};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(n), g;
  Eigen::MatrixXd M;
  for (int s = 0; s < count; ++s) {
    for (int k = 0; k < n; ++k) q[k] = limits[k].min_rad + u(rng) * (limits[k].max_rad - limits[k].min_rad);
    dyn.mass_matrix(q, M);
    dyn.gravity(q, g);
    for (int i = 0; i < n; ++i) {
      e.m_min[i] = std::min(e.m_min[i], M(i, i));
      e.m_max[i] = std::max(e.m_max[i], M(i, i));
      e.g_max[i] = std::max(e.g_max[i], std::abs(g[i]));
      for (int j = 0; j < n; ++j)
        if (j != i) e.c_max[i] = std::max(e.c_max[i], std::abs(M(i, j)) / (M(i, i) + drives[i].rotor_inertia_kg_m2));
    }
  }
  return e;
}

TEST(ArmWorkspaceSearch, PandaDefaultIsNotBeatenByRandomPoses) {
  if (!panda_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const io::ArmConfig cfg = io::load_arm_config(JOINTDYN_SOURCE_DIR "/configs/panda.yaml");
  pipeline::WorkspaceRequest req;  // the defaults of `jointdyn arm --workspace`
  const pipeline::WorkspaceRun run = pipeline::run_workspace(cfg, req);
  const analysis::WorkspaceSummary& w = run.summary;
  EXPECT_EQ(w.method, analysis::WorkspaceMethod::Search);
  EXPECT_EQ(w.grid_joints, (std::vector<int>{1, 2, 3, 4, 5, 6}));  // the base axis is vertical
  EXPECT_LE(w.evaluations, req.options.evaluations);
  EXPECT_GT(w.evaluations, req.options.evaluations / 2);
  const Extremes r = random_extremes(cfg.arm, 100000, 7);
  for (int i = 0; i < 7; ++i) {
    const analysis::JointWorkspace& j = w.joints[static_cast<size_t>(i)];
    EXPECT_LE(j.link.min_kg_m2, r.m_min[i] * 1.005) << "joint " << i + 1;
    EXPECT_GE(j.link.max_kg_m2, r.m_max[i] * 0.995) << "joint " << i + 1;
    EXPECT_GE(j.gravity_max_abs_Nm, r.g_max[i] * 0.995 - 1e-12) << "joint " << i + 1;
    EXPECT_GE(j.coupling_max, r.c_max[i] * 0.995 - 1e-12) << "joint " << i + 1;
    // The poses reported give the values reported, inside the joint box.
    Eigen::MatrixXd M;
    model::ArmDynamics(cfg.arm).mass_matrix(j.link.q_at_max, M);
    EXPECT_NEAR(M(i, i), j.link.max_kg_m2, 1e-12 * j.link.max_kg_m2);
    const auto limits = analysis::joint_limits(cfg.arm);
    for (int k = 0; k < 7; ++k) {
      EXPECT_GE(j.link.q_at_max[k], limits[k].min_rad);
      EXPECT_LE(j.link.q_at_max[k], limits[k].max_rad);
    }
  }
  // The last joint turns only the last link: its own inertia is constant; nothing else is.
  EXPECT_NEAR(w.joints[6].link.min_kg_m2, w.joints[6].link.max_kg_m2, 1e-12);
  // Confirmation as reported: an extreme counts when two refinements agree or nothing changes it.
  int confirmed = 0;
  for (const auto& j : w.joints)
    for (const analysis::ExtremeCheck* c : {&j.check_link_min, &j.check_link_max, &j.check_gravity_max, &j.check_coupling_max})
      confirmed += c->agreeing >= 2 || c->refinements == 0;
  EXPECT_EQ(w.extremes_confirmed, confirmed);
  EXPECT_EQ(w.confirmed, confirmed == 28);
  EXPECT_GE(w.joints[1].check_gravity_max.agreeing, 2);  // the shoulder's largest gravity torque: one pose
  // The confirmation step (refinements continued, spare starts) within the same budget: 25 of 28
  // (21 without it); the three left have near-equal local optima a larger budget separates.
  EXPECT_GE(w.extremes_confirmed, 25);
}

// The UR5 of the issue: a 5-point grid missed its elbow's largest inertia by 3.7 % against random
// poses (its +-2 pi ranges put every grid point at 0 and pi); the default search does not.
TEST(ArmWorkspaceSearch, Ur5DefaultIsNotBeatenByRandomPoses) {
  if (!std::ifstream(JOINTDYN_SOURCE_DIR "/../shared/data/arms/ur5_robot.urdf").good())
    GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const io::ArmConfig cfg = io::load_arm_config(JOINTDYN_SOURCE_DIR "/configs/ur5.yaml");
  const analysis::WorkspaceSummary w = pipeline::run_workspace(cfg, pipeline::WorkspaceRequest{}).summary;
  EXPECT_EQ(w.method, analysis::WorkspaceMethod::Search);
  const Extremes r = random_extremes(cfg.arm, 100000, 11);
  for (int i = 0; i < 6; ++i) {
    const analysis::JointWorkspace& j = w.joints[static_cast<size_t>(i)];
    EXPECT_LE(j.link.min_kg_m2, r.m_min[i] * 1.005) << "joint " << i + 1;
    EXPECT_GE(j.link.max_kg_m2, r.m_max[i] * 0.995) << "joint " << i + 1;
    EXPECT_GE(j.gravity_max_abs_Nm, r.g_max[i] * 0.995 - 1e-12) << "joint " << i + 1;
    EXPECT_GE(j.coupling_max, r.c_max[i] * 0.995 - 1e-12) << "joint " << i + 1;
  }
}

TEST(ArmWorkspaceSearch, GridOverBudgetIsRefusedBeforeItStartsWithItsEstimate) {
  if (!panda_present()) GTEST_SKIP() << "../shared/data/arms/ is not beside this checkout";
  const io::ArmConfig cfg = io::load_arm_config(JOINTDYN_SOURCE_DIR "/configs/panda.yaml");
  pipeline::WorkspaceRequest req;
  req.options.method = analysis::WorkspaceMethod::Grid;
  req.options.grid = 73;
  req.flag = "--grid";
  try {
    pipeline::run_workspace(cfg, req);
    FAIL() << "73^6 evaluations ran";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--grid"), std::string::npos) << m;
    EXPECT_NE(m.find("1.51e+11 evaluations"), std::string::npos) << m;  // 73^6
    EXPECT_NE(m.find("days"), std::string::npos) << m;
    EXPECT_NE(m.find("nothing was run"), std::string::npos) << m;
  }
}

TEST(ArmContinuousJoint, NoRangeWarningAndOnePeriodSearched) {
  const io::ArmConfig cfg = io::load_arm_config(JOINTDYN_SOURCE_DIR "/tests/data/continuous_arm.yaml");
  EXPECT_FALSE(cfg.arm.moving()[0]->limited);
  EXPECT_FALSE(cfg.arm.moving()[1]->limited);
  EXPECT_TRUE(pipeline::out_of_range(cfg, Eigen::Vector3d(4.0, -4.0, 0.0)).empty());
  const auto w = pipeline::out_of_range(cfg, Eigen::Vector3d(4.0, 0.0, 3.0));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "q[3] = 3 rad is outside the range [-2.5, 2.5] of joint 'elbow'");
  const auto limits = analysis::joint_limits(cfg.arm);
  EXPECT_TRUE(limits[1].periodic && limits[1].one_period());
  EXPECT_FALSE(limits[2].periodic || limits[2].one_period());
  // Rods: the shoulder's gravity is largest with both rods horizontal, (m1 L1/2 + m2 L1 + m2 L2/2) g;
  // the base's inertia largest there too, m1 L1^2/3 + m2 (L1^2 + L1 L2 + L2^2/3).
  analysis::WorkspaceOptions o;
  o.method = analysis::WorkspaceMethod::Search;
  o.evaluations = 20000;
  const auto s = analysis::arm_workspace(cfg.arm, o);
  EXPECT_NEAR(s.joints[1].gravity_max_abs_Nm, (0.5 + 0.06 + 0.06 * 0.45) * 9.81, 1e-9);
  EXPECT_NEAR(s.joints[0].link.max_kg_m2, 1.0 / 3 + 0.06 * (1.0 + 0.9 + 0.81 / 3), 1e-9);
  EXPECT_TRUE(s.confirmed) << s.extremes_confirmed;
  for (const auto& j : s.joints) EXPECT_TRUE(j.q_at_gravity_max[1] >= -kPi && j.q_at_gravity_max[1] < kPi);
}

}  // namespace
}  // namespace jointdyn
