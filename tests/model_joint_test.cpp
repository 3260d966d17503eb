// Joint model: reflection (eq. 19), back-EMF variants (eqs. 20/21), transfer functions. (The exact
// ZOH simulation tests are in analysis_simulate_test.cpp: simulate is analysis, above model.)
#include <gtest/gtest.h>

#include <cmath>

#include "model/arm.hpp"
#include "model/transfer_function.hpp"

using namespace jointdyn::model;

namespace {
JointParams components(double n) {
  JointParams p;
  p.motor_inertia_kg_m2 = 2e-4;
  p.link_inertia_kg_m2 = 0.05;
  p.motor_damping_Nms_per_rad = 1e-4;
  p.link_damping_Nms_per_rad = 0.02;
  p.resistance_ohm = 1.2;
  p.inductance_H = 5e-4;
  p.torque_constant_Nm_per_A = 0.05;
  p.back_emf_V_s_per_rad = 0.05;
  p.gear_ratio = n;
  return p;
}
}  // namespace

TEST(Joint, ReflectionFollowsEq19) {
  const auto m = lump(components(20.0));
  EXPECT_DOUBLE_EQ(m.J, 20.0 * 2e-4 + 0.05 / 20.0);
  EXPECT_DOUBLE_EQ(m.B, 20.0 * 1e-4 + 0.02 / 20.0);
  EXPECT_DOUBLE_EQ(m.Kb, 20.0 * 0.05);  // n Ke (eq. 20)
  auto p = components(20.0);
  p.back_emf_convention = BackEmfConvention::PaperEq21;
  EXPECT_DOUBLE_EQ(lump(p).Kb, 0.05);  // eq. 21 as printed
  // At n = 1 both conventions agree.
  auto q = components(1.0);
  const double kb1 = lump(q).Kb;
  q.back_emf_convention = BackEmfConvention::PaperEq21;
  EXPECT_DOUBLE_EQ(lump(q).Kb, kb1);
}

TEST(Joint, DirectTotalsOverrideComponents) {
  auto p = components(5.0);
  p.total_inertia_kg_m2 = 0.001;
  p.total_damping_Nms_per_rad = 0.01;
  const auto m = lump(p);
  EXPECT_EQ(m.J, 0.001);
  EXPECT_EQ(m.B, 0.01);
}

TEST(Joint, TransferFunctionsMatchEq22) {
  Lumped<double> m{0.001, 0.001, 2.5, 0.004, 0.1, 0.1};
  const auto q = voltage_to_position(m);
  ASSERT_EQ(q.den.size(), 4u);
  EXPECT_DOUBLE_EQ(q.den[0], 0.001 * 0.004);
  EXPECT_DOUBLE_EQ(q.den[1], 0.001 * 2.5 + 0.001 * 0.004);
  EXPECT_DOUBLE_EQ(q.den[2], 0.001 * 2.5 + 0.1 * 0.1);
  EXPECT_EQ(q.den[3], 0.0);
  EXPECT_EQ(system_type(q), 1);
  const auto v = voltage_to_velocity(m);
  EXPECT_EQ(system_type(v), 0);
  // V -> i: (J s + B) / den; DC current = B / (B R + Kb Kt).
  const auto i = voltage_to_current(m);
  EXPECT_NEAR(jointdyn::evaluate(i.num, 0.0) / jointdyn::evaluate(i.den, 0.0), 0.001 / (0.001 * 2.5 + 0.01), 1e-15);
}

TEST(Joint, ValidateNamesTheField) {
  auto p = components(1.0);
  p.resistance_ohm = -0.5;
  const auto issues = validate(p);
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].field, "resistance_ohm");
  EXPECT_EQ(issues[0].value, -0.5);
  p = components(1.0);
  p.motor_inertia_kg_m2 = 0.0;
  p.link_inertia_kg_m2 = 0.0;
  EXPECT_FALSE(validate(p).empty());
  p = components(1.0);
  p.gear_ratio = NAN;
  ASSERT_FALSE(validate(p).empty());
  EXPECT_EQ(validate(p)[0].field, "gear_ratio");
}

TEST(Arm, RodInertiasByParallelAxis) {
  Arm arm;
  arm.upper = {"upper", 1.0, 1.0};
  arm.fore = {"fore", 0.06, 0.9};
  // Stretched (q2 = 0): shoulder carries m1 L1^2/3 + m2 L2^2/12 + m2 (L1 + L2/2)^2.
  const double shoulder = 1.0 / 3.0 + 0.06 * 0.81 / 12.0 + 0.06 * 1.45 * 1.45;
  EXPECT_NEAR(link_inertia_kg_m2(arm, 1, 0.0, 0.0), shoulder, 1e-15);
  EXPECT_NEAR(link_inertia_kg_m2(arm, 2, 0.0, 0.0), 0.06 * 0.81 / 3.0, 1e-15);
  // Base yaw, arm horizontal: same as the shoulder (axis through the shoulder, arm perpendicular).
  EXPECT_NEAR(link_inertia_kg_m2(arm, 0, 0.0, 0.0), shoulder, 1e-12);
  // Arm pointing straight up: no inertia about the vertical axis.
  EXPECT_NEAR(link_inertia_kg_m2(arm, 0, M_PI / 2, 0.0), 0.0, 1e-15);
  // Folded elbow (q2 = pi/2): d^2 = L1^2 + (L2/2)^2.
  EXPECT_NEAR(link_inertia_kg_m2(arm, 1, 0.0, M_PI / 2), 1.0 / 3.0 + 0.06 * 0.81 / 12 + 0.06 * (1 + 0.2025), 1e-12);
}

TEST(Arm, WorstCaseIsTheMaximumOverTheRanges) {
  Arm arm;
  arm.upper = {"upper", 1.0, 1.0};
  arm.fore = {"fore", 0.06, 0.9};
  for (auto& j : arm.joints) {
    j.motor.motor_inertia_kg_m2 = 1e-3;
  }
  arm.joints[1].nominal_rad = 0.7;
  arm.joints[1].min_rad = 0.2;
  arm.joints[1].max_rad = 1.2;
  arm.joints[2].nominal_rad = 1.0;
  arm.joints[2].min_rad = 0.5;
  arm.joints[2].max_rad = 2.0;
  arm.pose = ArmPose::Nominal;
  const auto nom = arm_joints(arm);
  arm.pose = ArmPose::WorstCase;
  const auto worst = arm_joints(arm);
  for (int k = 0; k < 3; ++k) EXPECT_GE(worst[k].link_inertia_kg_m2, nom[k].link_inertia_kg_m2) << k;
  // Shoulder worst case: elbow at its range edge nearest 0 (cos q2 largest): q2 = 0.5.
  EXPECT_NEAR(worst[1].link_inertia_kg_m2, link_inertia_kg_m2(arm, 1, 0.7, 0.5), 1e-12);
  // Base worst case: q1 = 0.2 (lowest elevation), q2 = 0.5.
  EXPECT_NEAR(worst[0].link_inertia_kg_m2, link_inertia_kg_m2(arm, 0, 0.2, 0.5), 1e-12);
}
