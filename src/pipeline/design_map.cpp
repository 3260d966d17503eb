// jointdyn/pipeline/design_map.cpp
#include "pipeline/design_map.hpp"

#include <cmath>

#include "design/design_problem.hpp"

namespace jointdyn::pipeline {
namespace {

//! Over two variables: (B, n) when both are varied, else the first two.
DesignMap map_2d(const design::DesignProblem& p, const design::DesignSummary& s, int points) {
  size_t ix = 0, iy = 1;
  for (size_t i = 0; i < p.variables.size(); ++i) {
    if (p.variables[i].name == "B") ix = i;
    if (p.variables[i].name == "n") iy = i;
  }
  if (ix == iy) iy = ix == 0 ? 1 : 0;
  const int nx = points, ny = points;
  design::MapGrid g = design::objective_map(p, s.x, ix, iy, nx, ny);
  DesignMap m;
  m.x_name = p.variables[ix].name;
  m.y_name = p.variables[iy].name;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const size_t k = static_cast<size_t>(j * nx + i);
      if (i + 1 < nx && g.feasible[k] != g.feasible[k + 1])
        m.boundary_log10.push_back({0.5 * (std::log10(g.xs[i]) + std::log10(g.xs[i + 1])), std::log10(g.ys[j])});
      if (j + 1 < ny && g.feasible[k] != g.feasible[k + static_cast<size_t>(nx)])
        m.boundary_log10.push_back({std::log10(g.xs[i]), 0.5 * (std::log10(g.ys[j]) + std::log10(g.ys[j + 1]))});
    }
  m.xs = std::move(g.xs);
  m.ys = std::move(g.ys);
  m.objective = std::move(g.objective);
  m.feasible = std::move(g.feasible);
  m.optimum_x = s.x[ix];
  m.optimum_y = s.x[iy];
  return m;
}

//! Over one variable: objective_map with a dummy second axis held at the joint's value.
DesignMap map_1d(const design::DesignProblem& p, const design::DesignSummary& s, int points) {
  const auto& v = p.variables[0];
  design::DesignProblem q = p;
  q.variables.push_back({v.name == "n" ? "B" : "n", 1.0, 1.0, {}});
  std::vector<double> x0 = s.x;
  x0.push_back(design::get_design_param(p.joint, q.variables[1].name));
  q.variables[1].lo = q.variables[1].hi = x0[1];
  design::MapGrid g = design::objective_map(q, x0, 0, 1, points, 1);
  DesignMap m;
  m.x_name = v.name;
  m.xs = std::move(g.xs);
  m.ys = std::move(g.ys);
  m.objective = std::move(g.objective);
  m.feasible = std::move(g.feasible);
  m.optimum_x = s.x[0];
  return m;
}

}  // namespace

std::optional<DesignMap> design_map(const design::DesignProblem& problem, const design::DesignSummary& summary,
                                    const DesignMapOptions& options) {
  if (summary.x.empty() || problem.variables.empty()) return std::nullopt;
  DesignMap m = problem.variables.size() >= 2 ? map_2d(problem, summary, options.points_2d)
                                              : map_1d(problem, summary, options.points_1d);
  m.joint = summary.name;
  m.objective_name = summary.objective_name;
  m.optimum_objective = summary.objective;
  return m;
}

}  // namespace jointdyn::pipeline
