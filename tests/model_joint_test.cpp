// Joint model: reflection (eq. 19), back-EMF variants (eqs. 20/21), transfer functions, exact ZOH.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/simulate.hpp"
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

TEST(Simulate, StepResponseMatchesTwoPoleClosedForm) {
  // Speed response to a voltage step: K p1 p2 / ((s + p1)(s + p2)) with real poles.
  const Lumped<double> m{0.001, 0.001, 2.5, 0.004, 0.1, 0.1};
  const double a = m.J * m.L, b = m.J * m.R + m.B * m.L, c = m.B * m.R + m.Kb * m.Kt;
  const double disc = std::sqrt(b * b - 4 * a * c);
  const double p1 = (b - disc) / (2 * a), p2 = (b + disc) / (2 * a);
  const double V = 12.0, wss = m.Kt * V / c;
  std::vector<double> t, u;
  for (int k = 0; k <= 2000; ++k) t.push_back(k * 1e-4), u.push_back(V);
  const auto tr = jointdyn::analysis::simulate(m, t, u);
  EXPECT_EQ(tr.velocity_rad_s[0], 0.0);  // the state at t = 0 is x0
  for (size_t k = 0; k < t.size(); k += 97) {
    const double ref = wss * (1 - (p2 * std::exp(-p1 * t[k]) - p1 * std::exp(-p2 * t[k])) / (p2 - p1));
    EXPECT_NEAR(tr.velocity_rad_s[k], ref, 1e-9 * wss) << "t=" << t[k];
  }
  // Steady state: omega_ss = Kt V / (R B + Kt Kb), i_ss = B V / (R B + Kt Kb).
  std::vector<double> tl, ul;
  for (int k = 0; k <= 400; ++k) tl.push_back(k * 0.05), ul.push_back(V);
  const auto tl_tr = jointdyn::analysis::simulate(m, tl, ul);
  EXPECT_NEAR(tl_tr.velocity_rad_s.back(), wss, 1e-9 * wss);
  EXPECT_NEAR(tl_tr.current_A.back(), m.B * V / c, 1e-9);
}

TEST(Simulate, ZohIsExactForPiecewiseConstantInputAtAnyStep) {
  // Halving dt with the same held input gives the same samples (ZOH is exact, not an integrator).
  const Lumped<double> m{3e-4, 0.01, 3.5, 0.001, 0.05, 0.05};
  std::vector<double> t1, u1, t2, u2;
  for (int k = 0; k <= 200; ++k) t1.push_back(k * 2e-3), u1.push_back((k / 25) % 2 ? 5.0 : -3.0);
  for (int k = 0; k <= 400; ++k) t2.push_back(k * 1e-3), u2.push_back(u1[static_cast<size_t>(k / 2)]);
  const auto a = jointdyn::analysis::simulate(m, t1, u1), b = jointdyn::analysis::simulate(m, t2, u2);
  for (size_t k = 0; k < t1.size(); ++k) {
    EXPECT_NEAR(a.position_rad[k], b.position_rad[2 * k], 1e-10 * (1 + std::abs(a.position_rad[k]))) << k;
    EXPECT_NEAR(a.current_A[k], b.current_A[2 * k], 1e-10 * (1 + std::abs(a.current_A[k]))) << k;
  }
  // Non-uniform sampling: same answer at the shared instants.
  std::vector<double> t3, u3;
  for (int k = 0; k <= 400; ++k)
    if (k % 2 == 0 || k % 7 == 3) t3.push_back(k * 1e-3), u3.push_back(u2[static_cast<size_t>(k)]);
  const auto c = jointdyn::analysis::simulate(m, t3, u3);
  size_t j = 0;
  for (size_t k = 0; k < t3.size(); ++k) {
    while (std::abs(t2[j] - t3[k]) > 1e-12) ++j;
    EXPECT_NEAR(c.velocity_rad_s[k], b.velocity_rad_s[j], 1e-9 * (1 + std::abs(b.velocity_rad_s[j])));
  }
}

TEST(Simulate, LinearInTheInput) {
  const Lumped<double> m{0.001, 0.001, 2.5, 0.004, 0.1, 0.1};
  std::vector<double> t, u1, u2, u12;
  for (int k = 0; k <= 300; ++k) {
    t.push_back(k * 1e-3);
    u1.push_back(std::sin(0.05 * k));
    u2.push_back(k % 40 < 20 ? 1.0 : -2.0);
    u12.push_back(2.0 * u1.back() - 3.0 * u2.back());
  }
  const auto a = jointdyn::analysis::simulate(m, t, u1), b = jointdyn::analysis::simulate(m, t, u2),
             c = jointdyn::analysis::simulate(m, t, u12);
  for (size_t k = 0; k < t.size(); ++k)
    EXPECT_NEAR(c.position_rad[k], 2 * a.position_rad[k] - 3 * b.position_rad[k], 1e-11) << k;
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
