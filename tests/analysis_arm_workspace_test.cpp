// Workspace extremes (analysis/arm_workspace.hpp) against closed forms: the planar two-link arm's
// M_11 = a + 2 b cos q2, its gravity and coupling, found past a coarse grid by the refinement;
// and the rigid paper arm's ranges against the rod model's worst case (model/arm.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/arm_workspace.hpp"
#include "model/arm.hpp"
#include "model/arm_dynamics.hpp"
#include "two_link_closed_form.hpp"

using namespace jointdyn;

TEST(ArmWorkspace, TwoLinkExtremesPastACoarseGrid) {
  test::TwoLinkParams p;
  p.m1 = 1.3, p.m2 = 0.7, p.l1 = 0.9, p.lc1 = 0.4, p.lc2 = 0.35, p.I1 = 0.05, p.I2 = 0.02;
  const test::TwoLinkClosedForm arm(p);
  const std::vector<analysis::JointLimits> limits = {{-1.0, 1.3}, {-2.5, 2.0}};
  std::vector<analysis::JointDrive> drives(2);
  drives[0] = {"j1", 0.01, 1e-4, 10.0};
  drives[1] = {"j2", 0.08, 2e-4, 20.0};
  analysis::WorkspaceOptions o;
  o.grid = 4;  // q = 0 is on no grid line: only the refinement finds the extremes there
  const auto w = analysis::arm_workspace(arm, limits, drives, o);
  ASSERT_EQ(w.joints.size(), 2u);
  EXPECT_EQ(w.grid_joints, (std::vector<int>{0, 1}));  // gravity lies in the plane: q1 matters
  const double a = p.m1 * p.lc1 * p.lc1 + p.I1 + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2) + p.I2;
  const double b = p.m2 * p.l1 * p.lc2;
  EXPECT_NEAR(w.joints[0].link.max_kg_m2, a + 2 * b, 1e-12);
  EXPECT_NEAR(w.joints[0].link.q_at_max[1], 0.0, 1e-6);
  EXPECT_NEAR(w.joints[0].link.min_kg_m2, a + 2 * b * std::cos(2.5), 1e-12);
  EXPECT_NEAR(w.joints[0].link.q_at_min[1], -2.5, 1e-12);
  EXPECT_NEAR(w.joints[1].link.min_kg_m2, p.m2 * p.lc2 * p.lc2 + p.I2, 1e-12);
  EXPECT_NEAR(w.joints[1].link.max_kg_m2, p.m2 * p.lc2 * p.lc2 + p.I2, 1e-12);
  // Reflected: n Jm + M_ii / n.
  EXPECT_NEAR(w.joints[0].reflected_inertia_max_kg_m2, 10.0 * 1e-4 + (a + 2 * b) / 10.0, 1e-12);
  // Gravity: both cosines 1 at q1 = q2 = 0.
  EXPECT_NEAR(w.joints[0].gravity_max_abs_Nm, (p.m1 * p.lc1 + p.m2 * p.l1 + p.m2 * p.lc2) * p.g, 1e-9);
  EXPECT_NEAR(w.joints[1].gravity_max_abs_Nm, p.m2 * p.lc2 * p.g, 1e-9);
  // Coupling of joint 2: |M_12| / (M_22 + n^2 Jm), largest at cos q2 = 1.
  const double m22 = p.m2 * p.lc2 * p.lc2 + p.I2;
  EXPECT_NEAR(w.joints[1].coupling_max, (m22 + b) / (m22 + 0.08), 1e-10);
  EXPECT_GT(w.evaluations, 16);
}

TEST(ArmWorkspace, RigidPaperArmRangesMatchTheRodModelWorstCase) {
  model::Arm rods;
  rods.upper = model::ArmLink{"upper", 1.0, 1.0};
  rods.fore = model::ArmLink{"fore", 0.06, 0.9};
  rods.pose = model::ArmPose::WorstCase;
  const double lim[3][2] = {{-3.14159, 3.14159}, {-1.5708, 1.5708}, {-2.5, 2.5}};
  for (int k = 0; k < 3; ++k) {
    rods.joints[static_cast<size_t>(k)].min_rad = lim[k][0];
    rods.joints[static_cast<size_t>(k)].max_rad = lim[k][1];
    rods.joints[static_cast<size_t>(k)].motor.motor_inertia_kg_m2 = 1e-3;
  }
  const auto worst = model::arm_joints(rods);

  std::vector<model::DhRow> rows(3);
  rows[0].alpha_rad = 1.5707963267948966;
  rows[1].a_m = 1.0, rows[1].mass_kg = 1.0, rows[1].com_m = {-0.5, 0, 0};
  rows[1].inertia_kg_m2 = Eigen::Vector3d(0, 1.0 / 12, 1.0 / 12).asDiagonal();
  rows[2].a_m = 0.9, rows[2].mass_kg = 0.06, rows[2].com_m = {-0.45, 0, 0};
  rows[2].inertia_kg_m2 = Eigen::Vector3d(0, 0.06 * 0.81 / 12, 0.06 * 0.81 / 12).asDiagonal();
  for (int k = 0; k < 3; ++k) {
    rows[static_cast<size_t>(k)].min_rad = lim[k][0], rows[static_cast<size_t>(k)].max_rad = lim[k][1];
    rows[static_cast<size_t>(k)].limited = true;  // a row without a range would be continuous
  }
  model::ArmModel arm;
  arm.segments = model::dh_segments(rows, model::DhConvention::Standard);
  arm.motors.resize(3);
  const auto ranges = analysis::link_inertia_ranges(arm);
  ASSERT_EQ(ranges.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(ranges[static_cast<size_t>(k)].max_kg_m2, worst[static_cast<size_t>(k)].link_inertia_kg_m2, 1e-12) << k;
  // The base's smallest: both rods as vertical as the ranges allow (q1 = +-1.5708, elbow folded up).
  Eigen::MatrixXd M;
  model::ArmDynamics(arm).mass_matrix(ranges[0].q_at_min, M);
  EXPECT_NEAR(M(0, 0), ranges[0].min_kg_m2, 1e-15);
  EXPECT_LT(ranges[0].min_kg_m2, 1e-3 * ranges[0].max_kg_m2);
}
