// jointdyn/pipeline/design_joints.cpp
#include "pipeline/design_joints.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"

namespace jointdyn::pipeline {

bool DesignRun::all_ok() const {
  for (const auto& j : joints)
    if (!j.summary.ok()) return false;
  return true;
}

double verify_grid_points(const io::DesignSettings& settings) {
  if (settings.options.verify_grid <= 0) return 0.0;
  double d_cont = 0;
  for (const auto& v : settings.variables) d_cont += v.discrete() ? 0 : 1;
  return std::pow(settings.options.verify_grid, d_cont);
}

DesignRun design_joints(const io::DesignSettings& ds, const io::ModelConfig& cfg, const std::string& joint,
                        const DesignNoteFn& note) {
  const double grid = verify_grid_points(ds);
  if (grid > 5e7)
    throw InputError("--verify-grid " + std::to_string(ds.options.verify_grid),
                     "grid of " + io::format_number(grid, 3) + " points is too large (at most 5e7); use fewer points per axis");
  std::vector<size_t> idx;
  if (!joint.empty()) idx.push_back(cfg.joint_index(joint));
  else
    for (size_t j = 0; j < cfg.joints.size(); ++j) idx.push_back(j);

  DesignRun run;
  for (size_t j : idx) {
    JointDesign r;
    r.joint_index = j;
    r.problem = io::make_design_problem(ds, cfg, j);
    if (note && grid > 1e5)
      note("joint " + r.problem.name + ": verify grid of " + io::format_number(grid, 3) + " points...");
    r.summary = design::optimize(r.problem, ds.options);
    if (note && !r.summary.ok())
      note("joint " + r.problem.name + ": " + design::to_string(r.summary.status) + ": " + r.summary.message);
    run.joints.push_back(std::move(r));
  }
  return run;
}

}  // namespace jointdyn::pipeline
