// tests/design_robust_test.cpp: robust design (design/robust.hpp) on the paper's joint I with
// its inertia J uncertain: the certificate's worst values equal a dense independent scan, the
// robust optimum holds its margins at every J of the range (checked at 2000 fresh points), the
// nominal optimum does not, and an uncertain R (the objective moves) runs the epigraph refine.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "design/robust.hpp"
#include "model/joint.hpp"

namespace jointdyn::design {
namespace {

DesignProblem joint1_problem() {
  DesignProblem p;
  p.name = "I";
  p.joint = model::paper_joint1(0.001);
  p.variables = {{"B", 1e-5, 10.0, {}}};
  p.objective = ObjectiveKind::PeakPaper;
  ConstraintSettings cs;  // classic: GM >= 6 dB, PM >= 45 deg, closed loop stable
  std::string err;
  EXPECT_TRUE(build_constraints(cs, &p.constraints, &err)) << err;
  return p;
}

// The smallest value of constraint i over a dense log scan of J (independent of the search).
double dense_min(const DesignProblem& p, const std::vector<double>& x, const ParamRange& r, size_t i, int n,
                 double* at) {
  double worst = HUGE_VAL;
  for (int k = 0; k < n; ++k) {
    const double J = std::pow(10.0, std::log10(r.lo) + (std::log10(r.hi) - std::log10(r.lo)) * k / (n - 1));
    const double v = evaluate_at(p, x, Scenario{{{r.name, J}}}).constraints[i].value;
    if (v < worst) worst = v, *at = J;
  }
  return worst;
}

TEST(DesignRobust, CertificateWorstEqualsADenseScanOfJ) {
  const DesignProblem p = joint1_problem();
  UncertaintySet u;
  u.ranges = {{"J", 0.0005, 0.02}};
  RobustOptions ro;
  ro.check_points = 200;
  const std::vector<double> x = {0.002};  // a design somewhere in the box
  const Certificate c = certify(p, x, u, ro);
  ASSERT_EQ(c.entries.size(), p.constraints.size());
  for (size_t i = 0; i < 2; ++i) {  // GM and PM (the margins), ">=": the worst is the smallest
    double at = 0.0;
    const double want = dense_min(p, x, u.ranges[0], i, 4001, &at);
    EXPECT_NEAR(c.entries[i].worst_value, want, 1e-6 * std::max(1.0, std::abs(want)))
        << c.entries[i].name << " dense worst at J = " << at << ", search at " << c.entries[i].worst_where;
    EXPECT_GE(c.entries[i].check_worst_value, want - 1e-9) << c.entries[i].name;
  }
}

// A geared joint with link-side damping only (Bm = 0): B = Bl/n, J = n Jm + Jl/n, Kb = n Ke. Its
// position loop's phase crossover is at w^2 = (B R + Kb Kt)/(J L), where
// GM = (R/L + B/J)(B R + n Ke Kt)/(Kt Kp): the factor R Bl/n + n Ke Kt dips inside the n range
// (near sqrt(R Bl/(Ke Kt)) = 1.58), so the worst GM over n in [0.5, 5] is interior, between the
// range's ends and its first scenarios. The closed form, minimised by golden section here, is the truth.
double gm_dB_of_n(const model::JointParams& j, double n) {
  const double B = j.link_damping_Nms_per_rad / n, J = n * j.motor_inertia_kg_m2 + j.link_inertia_kg_m2 / n;
  const double R = j.resistance_ohm, L = j.inductance_H, Kt = j.torque_constant_Nm_per_A;
  return 20.0 * std::log10((R / L + B / J) * (B * R + n * j.back_emf_V_s_per_rad * Kt) / (Kt * j.loop_gain_V_per_rad));
}

TEST(DesignRobust, InteriorWorstCaseIsFoundBetweenTheScenarios) {
  DesignProblem p = joint1_problem();
  p.joint.total_inertia_kg_m2 = p.joint.total_damping_Nms_per_rad = std::numeric_limits<double>::quiet_NaN();
  p.joint.motor_inertia_kg_m2 = 1e-4;
  p.joint.link_inertia_kg_m2 = 0.01;
  p.joint.link_damping_Nms_per_rad = 0.01;
  p.variables = {{"Kp", 0.1, 10.0, {}}};
  p.constraints = {{ConstraintKind::MinGainMargin, 40.0}};
  double lo = std::log(0.5), hi = std::log(5.0);  // golden section on the closed form, in log n
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k = 0; k < 200; ++k) {
    const double a = hi - r * (hi - lo), b = lo + r * (hi - lo);
    if (gm_dB_of_n(p.joint, std::exp(a)) < gm_dB_of_n(p.joint, std::exp(b))) hi = b;
    else lo = a;
  }
  const double n_worst = std::exp(0.5 * (lo + hi)), gm_worst = gm_dB_of_n(p.joint, n_worst);
  ASSERT_GT(n_worst, 1.0);
  ASSERT_LT(gm_worst, gm_dB_of_n(p.joint, 0.5) - 3.0);  // well inside: 3 dB below either end
  ASSERT_LT(gm_worst, gm_dB_of_n(p.joint, 5.0) - 3.0);
  UncertaintySet u;
  u.ranges = {{"n", 0.5, 5.0}};
  RobustOptions ro;
  ro.check_points = 0;
  const Certificate c = certify(p, {1.0}, u, ro);
  ASSERT_EQ(c.entries.size(), 1u);
  EXPECT_NEAR(c.entries[0].worst_value, gm_worst, 1e-6);
  EXPECT_NEAR(c.entries[0].worst_point.values[0].second, n_worst, 1e-3 * n_worst);
  EXPECT_TRUE(c.entries[0].satisfied);  // about 46 dB >= 40
}

TEST(DesignRobust, RobustOptimumHoldsOverTheRangeAndTheNominalDoesNot) {
  const DesignProblem p = joint1_problem();
  UncertaintySet u;
  u.ranges = {{"J", 0.0005, 0.02}};
  u.nominal = Scenario{{{"J", 0.0005}}};  // designed at the lightest inertia
  RobustOptions ro;
  ro.check_points = 500;
  const RobustSummary s = robust_optimize(p, u, {}, ro);
  ASSERT_TRUE(s.design.ok()) << s.design.message;
  EXPECT_TRUE(s.ok());
  // An independent check: 2000 log-uniform J from another seed, every margin at or above its bound.
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> U(std::log10(0.0005), std::log10(0.02));
  for (int k = 0; k < 2000; ++k) {
    const double J = std::pow(10.0, U(rng));
    const Evaluation e = evaluate_at(p, s.design.x, Scenario{{{"J", J}}});
    for (const auto& c : e.constraints)
      ASSERT_LE(c.g, 0.01) << "point " << k << " J = " << J << ": " << c.name << " = " << c.value;
  }
  // The nominal optimum (at J = 0.0005) breaks a margin somewhere in the range: robustness costs.
  ASSERT_TRUE(s.nominal.ok()) << s.nominal.message;
  bool nominal_fails = false;
  for (const auto& e : s.nominal_certificate.entries) nominal_fails = nominal_fails || !e.satisfied;
  EXPECT_TRUE(nominal_fails);
  EXPECT_GT(s.nominal.objective, s.design.objective);
}

TEST(DesignRobust, UncertainResistanceRunsTheEpigraphRefineAndTakesTheWorstObjective) {
  const DesignProblem p = joint1_problem();
  UncertaintySet u;
  u.ranges = {{"R", 2.0, 3.0}};
  RobustOptions ro;
  ro.check_points = 100;
  const RobustSummary s = robust_optimize(p, u, {}, ro);
  ASSERT_TRUE(s.design.ok()) << s.design.message;
  bool epigraph = false;
  for (const auto& st : s.design.stages) epigraph = epigraph || st.algorithm.find("epigraph") != std::string::npos;
  EXPECT_TRUE(epigraph);
  // peak:paper = 20 log10(Kt / (B R + Ke Kt)) + 400 falls with R: its worst is at R = 3.
  const double B = s.design.x[0], Kt = 0.1, Ke = 0.1;
  EXPECT_NEAR(s.design.objective, 20.0 * std::log10(Kt / (B * 3.0 + Ke * Kt)) + 400.0, 1e-6);
}

TEST(DesignRobust, InitialScenariosAreTheVerticesCentreAndAxisPoints) {
  UncertaintySet u;
  u.ranges = {{"J", 1.0, 2.0}, {"R", 1.0, 1000.0}};
  const auto s = initial_scenarios(u);
  EXPECT_EQ(s.size(), 4u + 1u + 2u * 4u);
  // R spans three decades: its axis is log-spaced, so the centre is sqrt(1 * 1000).
  const Scenario& centre = s[4];
  EXPECT_DOUBLE_EQ(centre.values[0].second, 1.5);
  EXPECT_NEAR(centre.values[1].second, std::sqrt(1000.0), 1e-9);
}

}  // namespace
}  // namespace jointdyn::design
