// tests/pipeline_design_map_test.cpp: the data behind `jointdyn design --plot`: the grid, the
// feasible region's boundary and the optimum, for a two-variable and a one-variable search.
#include <gtest/gtest.h>

#include <cmath>

#include "design/optimize.hpp"
#include "pipeline/design_map.hpp"
#include "suite_util.hpp"

namespace jointdyn::pipeline {
namespace {

design::DesignProblem paper_joint_problem(std::vector<design::Variable> vars) {
  design::DesignProblem p;
  p.name = "I";
  p.joint = test::joint_of(0.001, 0.001);
  p.variables = std::move(vars);
  p.objective = design::ObjectiveKind::PeakKv;
  design::ConstraintSettings cs;
  cs.preset = "classic";
  EXPECT_TRUE(design::build_constraints(cs, &p.constraints, nullptr));
  return p;
}

TEST(DesignMap, TwoVariablesGiveTheGridTheBoundaryAndTheOptimum) {
  const design::DesignProblem p = paper_joint_problem({{"n", 1.0, 100.0, {}}, {"B", 1e-5, 10.0, {}}});
  const design::DesignSummary s = design::optimize(p);
  ASSERT_TRUE(s.ok()) << s.message;
  DesignMapOptions o;
  o.points_2d = 40;
  const auto m = design_map(p, s, o);
  ASSERT_TRUE(m.has_value());
  ASSERT_TRUE(m->two_variables());
  EXPECT_EQ(m->x_name, "B");  // B on x and n on y, whatever their order in the problem
  EXPECT_EQ(m->y_name, "n");
  ASSERT_EQ(m->xs.size(), 40u);
  ASSERT_EQ(m->ys.size(), 40u);
  ASSERT_EQ(m->objective.size(), 1600u);
  ASSERT_EQ(m->feasible.size(), 1600u);
  EXPECT_DOUBLE_EQ(m->xs.front(), 1e-5);
  EXPECT_NEAR(m->xs.back(), 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(m->optimum_x, s.x[1]);
  EXPECT_DOUBLE_EQ(m->optimum_y, s.x[0]);
  EXPECT_DOUBLE_EQ(m->optimum_objective, s.objective);
  // Low damping is unstable or short of margin, high damping is fine: both regions, so a boundary.
  size_t feasible = 0;
  for (char f : m->feasible) feasible += f ? 1 : 0;
  ASSERT_GT(feasible, 0u);
  ASSERT_LT(feasible, m->feasible.size());
  ASSERT_FALSE(m->boundary_log10.empty());
  // Every boundary point sits half-way between two grid neighbours of different feasibility.
  const double dx = std::log10(m->xs[1]) - std::log10(m->xs[0]);
  const double dy = std::log10(m->ys[1]) - std::log10(m->ys[0]);
  auto at = [&](double lx, double ly) {
    const long i = std::lround((lx - std::log10(m->xs[0])) / dx), j = std::lround((ly - std::log10(m->ys[0])) / dy);
    return m->feasible[static_cast<size_t>(j * 40 + i)];
  };
  for (const auto& e : m->boundary_log10) {
    const double fx = (e[0] - std::log10(m->xs[0])) / dx, fy = (e[1] - std::log10(m->ys[0])) / dy;
    const bool along_x = std::abs(fx - std::round(fx)) > 0.25;
    ASSERT_NE(along_x, std::abs(fy - std::round(fy)) > 0.25) << e[0] << " " << e[1];
    if (along_x) EXPECT_NE(at(e[0] - dx / 2, e[1]), at(e[0] + dx / 2, e[1]));
    else EXPECT_NE(at(e[0], e[1] - dy / 2), at(e[0], e[1] + dy / 2));
  }
}

TEST(DesignMap, OneVariableIsALineThroughTheOptimum) {
  const design::DesignProblem p = paper_joint_problem({{"B", 1e-5, 10.0, {}}});
  const design::DesignSummary s = design::optimize(p);
  ASSERT_TRUE(s.ok()) << s.message;
  const auto m = design_map(p, s);
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->two_variables());
  EXPECT_EQ(m->x_name, "B");
  ASSERT_EQ(m->xs.size(), 600u);
  ASSERT_EQ(m->ys.size(), 1u);
  EXPECT_DOUBLE_EQ(m->ys[0], p.joint.gear_ratio);  // n held at the joint's value
  EXPECT_TRUE(m->boundary_log10.empty());
  EXPECT_DOUBLE_EQ(m->optimum_x, s.x[0]);
  EXPECT_TRUE(std::isnan(m->optimum_y));
  // The optimum is no worse than any feasible grid point (up to the grid's resolution).
  double best = -INFINITY;
  for (size_t i = 0; i < m->xs.size(); ++i)
    if (m->feasible[i] && std::isfinite(m->objective[i])) best = std::max(best, m->objective[i]);
  EXPECT_GE(m->optimum_objective, best - 0.05) << "dB";
}

TEST(DesignMap, NoDesignNoMap) {
  const design::DesignProblem p = paper_joint_problem({{"B", 1e-5, 10.0, {}}});
  design::DesignSummary s;  // the search found nothing: x empty
  EXPECT_FALSE(design_map(p, s).has_value());
}

}  // namespace
}  // namespace jointdyn::pipeline
