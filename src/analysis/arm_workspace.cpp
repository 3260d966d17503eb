// jointdyn/analysis/arm_workspace.cpp: the workspace table: which joints to search, the box (one
// period for a periodic joint), the search (arm_workspace_search.cpp), then the table per joint.
#include "analysis/arm_workspace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/arm_workspace_search.hpp"
#include "model/arm_dynamics.hpp"
#include "model/joint.hpp"

namespace jointdyn::analysis {

namespace {
constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
}

const char* to_string(WorkspaceMethod m) {
  switch (m) {
    case WorkspaceMethod::Auto: return "auto";
    case WorkspaceMethod::Grid: return "grid";
    case WorkspaceMethod::Search: return "halton_search";
  }
  return "";
}

bool WorkspaceOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (method != WorkspaceMethod::Search && (grid < 2 || grid > 100000))
    return fail("grid = " + std::to_string(grid) + " should be between 2 and 100000 points per joint");
  if (method != WorkspaceMethod::Grid && (evaluations < 1000 || evaluations > 1000000000L))
    return fail("evaluations = " + std::to_string(evaluations) + " should be between 1000 and 1e9");
  if (starts < 1 || starts > 32) return fail("starts = " + std::to_string(starts) + " should be between 1 and 32");
  return true;
}

namespace {

// The value a joint that changes nothing is held at: 0, or its range's middle when 0 is outside.
double rest_value(const JointLimits& l) {
  return (l.min_rad <= 0.0 && l.max_rad >= 0.0) ? 0.0 : 0.5 * (l.min_rad + l.max_rad);
}

// Does g change with the first joint? (Its axis is not along gravity.) Probed at three poses.
bool gravity_depends_on_first(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits) {
  const int n = dyn.dof();
  Eigen::VectorXd q(n), g0, g1;
  for (int k = 0; k < n; ++k) q[k] = limits[static_cast<size_t>(k)].min_rad +
                                     0.37 * (limits[static_cast<size_t>(k)].max_rad - limits[static_cast<size_t>(k)].min_rad);
  dyn.gravity(q, g0);
  for (double f : {0.0, 0.61, 1.0}) {
    q[0] = limits[0].min_rad + f * (limits[0].max_rad - limits[0].min_rad);
    dyn.gravity(q, g1);
    if ((g1 - g0).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + g0.cwiseAbs().maxCoeff())) return true;
  }
  return false;
}

workspace::Box box_of(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits) {
  const int n = dyn.dof();
  workspace::Box b;
  b.rest.resize(n);
  for (int k = 0; k < n; ++k) {
    const JointLimits& l = limits[static_cast<size_t>(k)];
    b.rest[k] = rest_value(l);
    b.wraps.push_back(l.one_period());
    b.lo.push_back(l.min_rad);
    b.span.push_back(l.one_period() ? kTwoPi : l.max_rad - l.min_rad);
  }
  const bool first = n > 0 && gravity_depends_on_first(dyn, limits);
  for (int k = first ? 0 : 1; k < n; ++k)
    if (b.span[static_cast<size_t>(k)] > 0.0) b.dims.push_back(k);
  return b;
}

long saturating_power(long base, size_t exponent) {
  long r = 1;
  for (size_t i = 0; i < exponent; ++i) {
    if (r > std::numeric_limits<long>::max() / base) return std::numeric_limits<long>::max();
    r *= base;
  }
  return r;
}

long sample_size(const WorkspaceOptions& o) { return o.refine ? o.evaluations - o.evaluations / 2 : o.evaluations; }

JointWorkspace joint_table(const workspace::Objectives& obj, const JointDrive& d, int i) {
  const auto& best = obj.best;
  const auto& best_q = obj.best_q;
  const size_t k = static_cast<size_t>(4 * i);
  JointWorkspace w;
  w.link.name = d.name;
  w.link.min_kg_m2 = best[k];
  w.link.q_at_min = best_q[k];
  w.link.max_kg_m2 = -best[k + 1];
  w.link.q_at_max = best_q[k + 1];
  // Eq. 19 with the armature: J = (n^2 Jm + M_ii) / n = n Jm + M_ii / n.
  w.reflected_inertia_min_kg_m2 = (d.rotor_inertia_kg_m2 + w.link.min_kg_m2) / d.gear_ratio;
  w.reflected_inertia_max_kg_m2 = (d.rotor_inertia_kg_m2 + w.link.max_kg_m2) / d.gear_ratio;
  w.gravity_max_abs_Nm = -best[k + 2];
  w.q_at_gravity_max = best_q[k + 2];
  w.coupling_max = -best[k + 3];
  w.q_at_coupling_max = best_q[k + 3];
  return w;
}

}  // namespace

std::vector<int> searched_joints(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits) {
  return box_of(dyn, limits).dims;
}

WorkspaceMethod resolved_method(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits,
                                const WorkspaceOptions& options) {
  if (options.method != WorkspaceMethod::Auto) return options.method;
  return saturating_power(options.grid, box_of(dyn, limits).dims.size()) <= options.evaluations ? WorkspaceMethod::Grid
                                                                                               : WorkspaceMethod::Search;
}

long planned_evaluations(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits,
                         const WorkspaceOptions& options) {
  if (resolved_method(dyn, limits, options) == WorkspaceMethod::Search) return sample_size(options);
  return saturating_power(options.grid, box_of(dyn, limits).dims.size());
}

WorkspaceSummary arm_workspace(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits,
                               const std::vector<JointDrive>& drives, const WorkspaceOptions& options) {
  const int n = dyn.dof();
  WorkspaceSummary out;
  WorkspaceOptions o = options;
  o.method = out.method = resolved_method(dyn, limits, options);
  const workspace::Box box = box_of(dyn, limits);
  out.grid_joints = box.dims;
  workspace::Objectives obj(dyn, drives);
  obj.eval(box.rest);  // every objective has a pose, even one no joint changes
  std::vector<ExtremeCheck> checks(static_cast<size_t>(obj.count()));
  if (o.method == WorkspaceMethod::Grid) {
    workspace::grid_search(obj, box, o);
    out.sample_evaluations = saturating_power(o.grid, box.dims.size());
  } else {
    const long samples = box.dims.empty() ? 0 : sample_size(o);
    checks = workspace::halton_search(obj, box, samples, o.evaluations - samples - 1, o);  // 1: the rest pose
    out.sample_evaluations = samples;
  }
  for (int i = 0; i < n; ++i) {
    JointWorkspace w = joint_table(obj, drives[static_cast<size_t>(i)], i);
    ExtremeCheck* mine[] = {&w.check_link_min, &w.check_link_max, &w.check_gravity_max, &w.check_coupling_max};
    for (int e = 0; e < 4; ++e) {
      const int k = 4 * i + e;
      *mine[e] = checks[static_cast<size_t>(k)];
      // Confirmed: two refinements from distinct starts agree, or nothing to search (constant).
      const bool constant = workspace::objective_dims(box, k).empty();
      out.extremes_confirmed += (o.method == WorkspaceMethod::Search && (constant || mine[e]->agreeing >= 2));
    }
    out.joints.push_back(std::move(w));
  }
  out.confirmed = o.method == WorkspaceMethod::Search && o.refine && out.extremes_confirmed == 4 * n;
  out.evaluations = obj.evaluations;
  return out;
}

std::vector<JointLimits> joint_limits(const model::ArmModel& arm) {
  std::vector<JointLimits> out;
  for (const auto* s : arm.moving()) out.push_back({s->min_rad, s->max_rad, !s->limited});
  return out;
}

std::vector<JointDrive> joint_drives(const model::ArmModel& arm) {
  std::vector<JointDrive> out;
  const auto moving = arm.moving();
  for (size_t k = 0; k < moving.size(); ++k) {
    JointDrive d;
    d.name = moving[k]->joint_name;
    if (k < arm.motors.size()) {
      const model::JointParams& m = arm.motors[k];
      d.motor_inertia_kg_m2 = m.motor_inertia_kg_m2;
      d.gear_ratio = m.gear_ratio;
      d.rotor_inertia_kg_m2 = model::armature_kg_m2(m);
    }
    out.push_back(d);
  }
  return out;
}

WorkspaceSummary arm_workspace(const model::ArmModel& arm, const WorkspaceOptions& options) {
  const model::ArmDynamics dyn(arm);
  return arm_workspace(dyn, joint_limits(arm), joint_drives(arm), options);
}

std::vector<LinkInertiaRange> link_inertia_ranges(const model::ArmModel& arm, const WorkspaceOptions& options) {
  std::vector<LinkInertiaRange> out;
  for (const auto& j : arm_workspace(arm, options).joints) out.push_back(j.link);
  return out;
}

InertiaMap inertia_map(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits, int joint,
                       const std::vector<int>& axes, const Eigen::VectorXd& q_rest, int grid) {
  InertiaMap m;
  m.joint = joint;
  m.axes = axes;
  auto values = [&](int axis) {
    std::vector<double> v;
    const JointLimits& l = limits[static_cast<size_t>(axis)];
    const double span = l.one_period() ? kTwoPi : l.max_rad - l.min_rad;  // one period is the whole map
    for (int i = 0; i < grid; ++i) v.push_back(l.min_rad + span * i / (grid - 1));
    return v;
  };
  m.q0_rad = values(axes.at(0));
  if (axes.size() > 1) m.q1_rad = values(axes[1]);
  const int cols = axes.size() > 1 ? grid : 1;
  m.values_kg_m2.resize(grid, cols);
  Eigen::MatrixXd M;
  Eigen::VectorXd q = q_rest;
  for (int r = 0; r < grid; ++r)
    for (int c = 0; c < cols; ++c) {
      q[axes[0]] = m.q0_rad[static_cast<size_t>(r)];
      if (axes.size() > 1) q[axes[1]] = m.q1_rad[static_cast<size_t>(c)];
      dyn.mass_matrix(q, M);
      m.values_kg_m2(r, c) = M(joint, joint);
    }
  return m;
}

}  // namespace jointdyn::analysis
