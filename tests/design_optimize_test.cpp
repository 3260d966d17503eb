// tests/design_optimize_test.cpp: the design search against answers found without NLopt:
// boundary roots by bisection on the exact margins, closed-form GM, brute-force grids.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/margins.hpp"
#include "design/optimize.hpp"
#include "model/joint.hpp"

namespace jointdyn::design {
namespace {

// Paper Table 2, as printed (total link-side J and B, n = 1).
model::JointParams paper_joint(int k) {
  model::JointParams p;
  p.name = k == 1 ? "I" : "II";
  p.total_inertia_kg_m2 = k == 1 ? 0.001 : 0.0003;
  p.total_damping_Nms_per_rad = k == 1 ? 0.001 : 0.01;  // the paper's choices
  p.resistance_ohm = k == 1 ? 2.5 : 3.5;
  p.inductance_H = k == 1 ? 0.004 : 0.001;
  p.torque_constant_Nm_per_A = k == 1 ? 0.1 : 0.05;
  p.back_emf_V_s_per_rad = k == 1 ? 0.1 : 0.05;
  p.gear_ratio = 1.0;
  return p;
}

DesignProblem paper_problem(int k, const std::string& preset) {
  DesignProblem p;
  p.name = k == 1 ? "I" : "II";
  p.joint = paper_joint(k);
  p.variables = {{"B", 1e-5, 10.0, {}}};
  ConstraintSettings cs;
  cs.preset = preset;
  std::string err;
  EXPECT_TRUE(build_constraints(cs, &p.constraints, &err)) << err;
  return p;
}

// Root of f on [lo, hi] (log bisection), f(lo) and f(hi) of opposite signs.
template <typename F>
double log_bisect(F f, double lo, double hi) {
  double a = std::log10(lo), b = std::log10(hi);
  const double fa = f(lo);
  for (int i = 0; i < 200 && b - a > 1e-14; ++i) {
    const double m = 0.5 * (a + b);
    if ((f(std::pow(10.0, m)) > 0.0) == (fa > 0.0)) a = m;
    else b = m;
  }
  return std::pow(10.0, 0.5 * (a + b));
}

double pm_of(const model::JointParams& j, double B) {
  model::JointParams q = j;
  q.total_damping_Nms_per_rad = B;
  return analysis::stability_margins(model::voltage_to_position(model::lump(q))).pm_deg;
}
double gm_dB_of(const model::JointParams& j, double B) {
  // Closed form (NOTES.md): GM = a1 a2 / (a3 Kt), a3 = J L, a2 = J R + B L, a1 = B R + Ke Kt (n = 1).
  const double J = j.total_inertia_kg_m2, R = j.resistance_ohm, L = j.inductance_H;
  const double Kt = j.torque_constant_Nm_per_A, Ke = j.back_emf_V_s_per_rad;
  return 20.0 * std::log10((B * R + Ke * Kt) * (J * R + B * L) / (J * L * Kt));
}
double paper_peak_dB(const model::JointParams& j, double B) {
  // 20 log10 (Kt / (B R + Ke Kt)) + 400 dB (|G(j 1e-20)|, type-1 plant).
  return 20.0 * std::log10(j.torque_constant_Nm_per_A / (B * j.resistance_ohm +
                                                         j.back_emf_V_s_per_rad * j.torque_constant_Nm_per_A)) +
         400.0;
}

class DesignPaperRule : public ::testing::TestWithParam<int> {};

TEST_P(DesignPaperRule, OptimumIsTheLowerEdgeOfTheFeasibleIntervalAndBeatsThePapersChoice) {
  const int k = GetParam();
  const DesignProblem p = paper_problem(k, "paper");
  DesignOptions o;
  o.verify_grid = 2000;
  const DesignSummary s = optimize(p, o);
  ASSERT_TRUE(s.ok()) << s.FullReport();
  ASSERT_EQ(s.x.size(), 1u);
  const double B = s.x[0];
  // Feasible, strictly inside the box.
  for (const auto& c : s.constraints) EXPECT_TRUE(c.satisfied) << c.name << " = " << c.value;
  EXPECT_GT(s.margins.pm_deg, s.margins.gm_dB);
  EXPECT_GT(B, 1e-5 * 1.01);
  EXPECT_LT(B, 10.0 / 1.01);
  // The lower edge: PM(B) = GM_dB(B), found here by bisection with the closed-form GM.
  const model::JointParams j = paper_joint(k);
  const double edge = log_bisect([&](double b) { return pm_of(j, b) - gm_dB_of(j, b); }, 1e-5, k == 1 ? 1e-3 : 1e-2);
  EXPECT_NEAR(B / edge, 1.0, 1e-7) << "B* = " << B << ", edge = " << edge;
  EXPECT_NEAR(s.margins.gm_dB, gm_dB_of(j, B), 1e-9);
  // Objective: the closed form of the paper's peak gain, higher than at the paper's B.
  EXPECT_NEAR(s.objective, paper_peak_dB(j, B), 1e-9);
  const double paper_B = k == 1 ? 0.001 : 0.01;
  EXPECT_GT(s.objective, paper_peak_dB(j, paper_B));
  EXPECT_NEAR(s.start_objective, paper_peak_dB(j, paper_B), 1e-9);
  // Proof grid: agree within one grid spacing, at most 5 % of its evaluations.
  ASSERT_TRUE(s.grid && s.grid->found_feasible);
  EXPECT_EQ(s.grid->evaluations, 2000);
  EXPECT_LE(std::abs(std::log10(B) - std::log10(s.grid->x[0])), s.grid->spacing_log10[0]);
  EXPECT_GE(s.objective, s.grid->objective);
  EXPECT_LE(s.evaluations, 100) << "5 % of 2000";
}

INSTANTIATE_TEST_SUITE_P(PaperJoints, DesignPaperRule, ::testing::Values(1, 2));

TEST(DesignClassic, ActivePhaseMarginHoldsToTheHundredthOfADegreeAtItsBisectionRoot) {
  for (int k : {1, 2}) {
    const DesignProblem p = paper_problem(k, "classic");
    const DesignSummary s = optimize(p);
    ASSERT_TRUE(s.ok()) << s.FullReport();
    bool found = false;
    for (const auto& c : s.constraints) {
      EXPECT_TRUE(c.satisfied) << c.name;
      if (c.name == "pm_min_deg") {
        found = true;
        EXPECT_TRUE(c.active);
        EXPECT_GE(c.value, 45.0);
        EXPECT_LE(c.value - 45.0, 0.01);
      }
      if (c.name == "gm_min_dB") EXPECT_FALSE(c.active);  // GM is ~38-53 dB here
    }
    EXPECT_TRUE(found);
    const model::JointParams j = paper_joint(k);
    const double root = log_bisect([&](double b) { return pm_of(j, b) - 45.0; }, 1e-5, 10.0);
    EXPECT_NEAR(s.x[0] / root, 1.0, 1e-7) << "joint " << k;
  }
}

TEST(DesignInfeasible, NamesTheConstraintThatCannotBeMetAndTheBestValueReached) {
  DesignProblem p = paper_problem(1, "classic");
  p.variables = {{"B", 1e-5, 1e-4, {}}};  // PM < 45 deg everywhere here (the PM = 45 edge is at B = 1.37e-3)
  const DesignSummary s = optimize(p);
  EXPECT_EQ(s.status, DesignStatus::Infeasible);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("pm_min_deg"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("best value reached"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find("gm_min_dB"), std::string::npos) << "GM >= 6 dB is met in this box: " << s.message;
  // PM grows with B here, so the best reachable is at the upper bound.
  const double pm_hi = pm_of(paper_joint(1), 1e-4);
  ASSERT_EQ(s.constraints.size(), 3u);
  for (const auto& c : s.constraints)
    if (c.name == "pm_min_deg") {
      EXPECT_LT(c.best_value, 45.0);
      EXPECT_NEAR(c.best_value, pm_hi, 0.05);
    }
}

TEST(DesignErrors, AnExceptionInsideTheObjectiveKeepsItsMessage) {
  // A dead time of 1.5 samples cannot be a power of z: every loop built in the search throws
  // InputError (analysis::open_loop), and the search reports it with its message.
  DesignProblem p = paper_problem(1, "classic");
  p.loop.sample_rate_hz = 1000.0;
  p.loop.delay_s = 0.0015;
  const DesignSummary s = optimize(p);
  EXPECT_EQ(s.status, DesignStatus::ObjectiveError);
  EXPECT_NE(s.message.find("not a whole number of samples"), std::string::npos) << s.message;
}

// An arm-like joint: rotor inertia and a link inertia reflected as J = n Jm + Jl/n, Kb = n Ke.
// (The paper's joint I with its inertia split into rotor and link.)
model::JointParams geared_joint() {
  model::JointParams p = model::paper_joint1();
  p.name = "geared";
  p.total_inertia_kg_m2 = std::numeric_limits<double>::quiet_NaN();
  p.motor_inertia_kg_m2 = 0.001;
  p.link_inertia_kg_m2 = 0.4;
  return p;
}

TEST(DesignGearRatios, AListOfAvailableRatiosIsEnumeratedExactly) {
  DesignProblem p;
  p.joint = geared_joint();
  p.variables = {{"n", 2.0, 50.0, {2.0, 5.0, 8.0, 12.0, 20.0, 50.0}}};
  ConstraintSettings cs;
  build_constraints(cs, &p.constraints, nullptr);
  const DesignSummary s = optimize(p);
  ASSERT_TRUE(s.ok()) << s.FullReport();
  // Brute force over the list.
  double best = -1e300, best_n = 0.0;
  for (double n : p.variables[0].choices) {
    const Evaluation e = evaluate(p, {n});
    if (e.feasible && e.objective > best) {
      best = e.objective;
      best_n = n;
    }
  }
  EXPECT_EQ(s.x[0], best_n);
  EXPECT_DOUBLE_EQ(s.objective, best);
  EXPECT_EQ(s.evaluations, 6);
}

TEST(DesignTwoVariables, DampingAndGearRatioBeatTheBruteForceGridUnderClassicMargins) {
  DesignProblem p;
  p.joint = geared_joint();
  p.variables = {{"B", 1e-5, 10.0, {}}, {"n", 1.0, 200.0, {}}};
  ConstraintSettings cs;
  build_constraints(cs, &p.constraints, nullptr);
  const DesignSummary s = optimize(p);
  ASSERT_TRUE(s.ok()) << s.FullReport();
  for (const auto& c : s.constraints) EXPECT_TRUE(c.satisfied) << c.name;
  const GridResult g = verify_grid(p, 60);  // kept small: the suite also runs under ASan
  ASSERT_TRUE(g.found_feasible);
  EXPECT_GE(s.objective, g.objective - 1e-9);
  // The gear ratio matters: the optimum n is strictly inside the box, PM is the active constraint.
  EXPECT_GT(s.x[1], 1.5);
  EXPECT_LT(s.x[1], 150.0);
  bool pm_active = false;
  for (const auto& c : s.constraints) pm_active = pm_active || (c.name == "pm_min_deg" && c.active);
  EXPECT_TRUE(pm_active);
  EXPECT_LE(s.evaluations, 150 * 150 / 20) << "at most 5 % of a 150 x 150 proof grid";
}

TEST(DesignGearRatios, AFixedVariableIsHeldAndTheSearchIsOneDimensional) {
  DesignProblem p;
  p.joint = geared_joint();
  p.variables = {{"B", 0.001, 0.001, {}}, {"n", 1.0, 200.0, {}}};
  ConstraintSettings cs;
  build_constraints(cs, &p.constraints, nullptr);
  const DesignSummary s = optimize(p);
  ASSERT_TRUE(s.ok()) << s.FullReport();
  EXPECT_EQ(s.x[0], 0.001);
  ASSERT_FALSE(s.stages.empty());
  EXPECT_EQ(s.stages[0].evaluations, 40) << "the 1-D global budget";
  // n on the PM = 45 deg edge, by bisection on the exact PM (PM rises with n here: J = n Jm + Jl/n falls).
  auto pm_at = [&](double n) { return evaluate(p, {0.001, n}).margins.pm_deg - 45.0; };
  const double edge = log_bisect(pm_at, 1.0, 200.0);
  EXPECT_NEAR(s.x[1] / edge, 1.0, 1e-6);
}

TEST(DesignAlgorithms, EveryStageCombinationFindsTheSameEdge) {
  const DesignProblem p = paper_problem(2, "paper");
  const DesignSummary ref = optimize(p);
  ASSERT_TRUE(ref.ok());
  struct Case {
    GlobalAlgorithm g;
    LocalAlgorithm l;
  };
  for (const Case c : {Case{GlobalAlgorithm::Direct, LocalAlgorithm::Cobyla}, Case{GlobalAlgorithm::Isres, LocalAlgorithm::Slsqp},
                       Case{GlobalAlgorithm::None, LocalAlgorithm::Cobyla}}) {
    DesignOptions o;
    o.global = c.g;
    o.local = c.l;
    const DesignSummary s = optimize(p, o);
    ASSERT_TRUE(s.ok()) << to_string(c.g) << "+" << to_string(c.l) << ": " << s.FullReport();
    EXPECT_NEAR(s.x[0] / ref.x[0], 1.0, 1e-6) << to_string(c.g) << "+" << to_string(c.l);
    EXPECT_FALSE(s.stages.empty());
  }
}

TEST(DesignAlgorithms, SameSeedSameAnswerAndResultCodesAreReported) {
  const DesignProblem p = paper_problem(1, "classic");
  DesignOptions o;
  o.seed = 7;
  const DesignSummary a = optimize(p, o), b = optimize(p, o);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.evaluations, b.evaluations);
  ASSERT_EQ(a.stages.size(), 2u);
  EXPECT_EQ(a.stages[0].algorithm, "GN_ISRES");
  EXPECT_EQ(a.stages[0].nlopt_result_name, "NLOPT_MAXEVAL_REACHED");
  EXPECT_EQ(a.stages[0].evaluations, 40);  // the 1-D global budget, 40 d^2
  EXPECT_EQ(a.stages[1].algorithm, "LN_COBYLA");
  EXPECT_GT(a.stages[1].nlopt_result, 0);
  EXPECT_GT(a.wall_time_s, 0.0);
}

TEST(DesignOptionChecks, InvalidSettingsAreRejectedWithAMessage) {
  std::string err;
  DesignOptions o;
  EXPECT_TRUE(o.IsValid(&err));
  o.global = GlobalAlgorithm::None;
  o.local = LocalAlgorithm::None;
  EXPECT_FALSE(o.IsValid(&err));
  o = DesignOptions{};
  o.xtol_log10 = 0.0;
  EXPECT_FALSE(o.IsValid(&err));
  o = DesignOptions{};
  o.verify_grid = 1;
  EXPECT_FALSE(o.IsValid(&err));

  DesignProblem p = paper_problem(1, "classic");
  EXPECT_TRUE(p.IsValid(&err)) << err;
  p.variables = {{"B", 0.0, 1.0, {}}};
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("log space"), std::string::npos);
  p.variables = {{"Q", 1e-3, 1.0, {}}};
  EXPECT_FALSE(p.IsValid(&err));
  const DesignSummary s = optimize(p);
  EXPECT_EQ(s.status, DesignStatus::Failed);

  std::vector<ConstraintSpec> cs;
  ConstraintSettings bad;
  bad.preset = "loose";
  EXPECT_FALSE(build_constraints(bad, &cs, &err));
  EXPECT_NE(err.find("loose"), std::string::npos);
}

TEST(DesignConstraints, PresetsExpandToTheDocumentedLists) {
  std::vector<ConstraintSpec> cs;
  ConstraintSettings paper;
  paper.preset = "paper";
  ASSERT_TRUE(build_constraints(paper, &cs, nullptr));
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_EQ(cs[0].kind, ConstraintKind::PaperRule);
  EXPECT_EQ(cs[1].kind, ConstraintKind::MinPeak);
  EXPECT_EQ(cs[1].bound, 20.0);
  ConstraintSettings classic;
  classic.min_pm_deg = 60.0;
  classic.crossover_min_rad_s = 1.0;
  classic.crossover_max_rad_s = 10.0;
  ASSERT_TRUE(build_constraints(classic, &cs, nullptr));
  ASSERT_EQ(cs.size(), 5u);
  EXPECT_EQ(cs[0].kind, ConstraintKind::MinGainMargin);
  EXPECT_EQ(cs[0].bound, 6.0);
  EXPECT_EQ(cs[1].bound, 60.0);
  EXPECT_EQ(cs[2].kind, ConstraintKind::ClosedLoopStable);
  EXPECT_EQ(cs[3].kind, ConstraintKind::MinCrossover);
  EXPECT_EQ(cs[4].kind, ConstraintKind::MaxCrossover);
}

TEST(DesignEvaluate, CrossoverObjectiveAndBandConstraintUseTheExactCrossover) {
  DesignProblem p = paper_problem(1, "classic");
  p.objective = ObjectiveKind::Crossover;
  const Evaluation e = evaluate(p, {0.001});
  const auto m = analysis::stability_margins(model::voltage_to_position(model::lump(paper_joint(1))));
  EXPECT_DOUBLE_EQ(e.objective, m.wp_rad_s);
  EXPECT_DOUBLE_EQ(e.objective_internal, std::log10(m.wp_rad_s));
  // Maximising the crossover under PM >= 45 deg: the PM edge again, from the other side of the trade-off.
  const DesignSummary s = optimize(p);
  ASSERT_TRUE(s.ok()) << s.FullReport();
  for (const auto& c : s.constraints) EXPECT_TRUE(c.satisfied) << c.name;
}

}  // namespace
}  // namespace jointdyn::design
