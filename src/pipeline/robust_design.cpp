// jointdyn/pipeline/robust_design.cpp: uncertainty sets from ranges, the arm's workspace and a
// fit's K-sigma box; the robust design of each joint and its JSON.
#include "pipeline/robust_design.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "analysis/arm_workspace.hpp"
#include "io/writers/output.hpp"
#include "model/arm_dynamics.hpp"
#include "io/text/text.hpp"
#include "pipeline/design_json.hpp"

namespace jointdyn::pipeline {
namespace {
using io::format_number;

struct Extreme {
  std::vector<double> q;
  double J = 0.0;
};

// The smallest (sign = -1) or largest (+1) Jl over the box: grid, then a pattern search.
Extreme extreme(const JointWorkspace& w, double sign) {
  const size_t m = w.lo.size();
  Extreme best;
  best.J = -HUGE_VAL;
  const int n = m <= 2 ? 181 : 9;
  std::vector<size_t> idx(m, 0);
  std::vector<double> q(m);
  while (true) {
    for (size_t d = 0; d < m; ++d) q[d] = w.lo[d] + (w.hi[d] - w.lo[d]) * static_cast<double>(idx[d]) / (n - 1);
    const double v = sign * w.link_inertia_kg_m2(q);
    if (v > best.J) best = Extreme{q, v};
    size_t k = 0;
    while (k < m && ++idx[k] == static_cast<size_t>(n)) idx[k++] = 0;
    if (k == m) break;
  }
  for (double step = 1.0 / (n - 1); step > 1e-9; step *= 0.5)
    for (bool moved = true; moved;) {
      moved = false;
      for (size_t d = 0; d < m; ++d)
        for (double dir : {-1.0, 1.0}) {
          std::vector<double> t = best.q;
          t[d] = std::clamp(t[d] + dir * step * (w.hi[d] - w.lo[d]), w.lo[d], w.hi[d]);
          const double v = sign * w.link_inertia_kg_m2(t);
          if (v > best.J + 1e-15 * std::abs(best.J)) {
            best = Extreme{t, v};
            moved = true;
          }
        }
    }
  best.J *= sign;
  return best;
}

std::string config_text(const JointWorkspace& w, const std::vector<double>& q) {
  std::string t;
  for (size_t d = 0; d < q.size(); ++d) t += (t.empty() ? "" : ", ") + w.names[d] + " " + format_number(q[d], 4);
  return "q = (" + t + ") rad";
}

double value_of(const design::Scenario& s, const std::string& name, double fallback) {
  for (const auto& [n, v] : s.values)
    if (n == name) return v;
  return fallback;
}
}  // namespace

JointWorkspace arm_workspace(const model::Arm& arm, int joint) {
  JointWorkspace w;
  const model::ArmJoint& sh = arm.joints[1];
  const model::ArmJoint& el = arm.joints[2];
  w.names = {"shoulder", "elbow"};
  w.lo = {sh.min_rad, el.min_rad};
  w.hi = {sh.max_rad, el.max_rad};
  w.nominal = {sh.nominal_rad, el.nominal_rad};
  w.link_inertia_kg_m2 = [arm, joint](const std::vector<double>& q) {
    return model::link_inertia_kg_m2(arm, joint, q[0], q[1]);
  };
  return w;
}

static std::vector<double> nominal_pose(const model::ArmModel& arm) {
  std::vector<double> q;
  for (const model::ArmSegment* s : arm.moving())
    q.push_back(s->min_rad <= 0.0 && s->max_rad >= 0.0 ? 0.0 : 0.5 * (s->min_rad + s->max_rad));
  return q;
}

std::vector<JointWorkspace> rigid_arm_workspaces(const model::ArmModel& arm) {
  const auto ranges = analysis::link_inertia_ranges(arm);
  auto dyn = std::make_shared<model::ArmDynamics>(arm);
  const auto moving = arm.moving();
  std::vector<JointWorkspace> out;
  for (size_t i = 0; i < ranges.size(); ++i) {
    JointWorkspace w;
    for (const model::ArmSegment* s : moving) {
      w.names.push_back(s->joint_name);
      w.lo.push_back(s->min_rad);
      w.hi.push_back(s->max_rad);
    }
    w.nominal = nominal_pose(arm);
    const Eigen::Index ii = static_cast<Eigen::Index>(i);
    w.link_inertia_kg_m2 = [dyn, ii](const std::vector<double>& q) {
      Eigen::MatrixXd M;
      dyn->mass_matrix(Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())), M);
      return M(ii, ii);
    };
    w.J_min = ranges[i].min_kg_m2;
    w.J_max = ranges[i].max_kg_m2;
    w.q_min.assign(ranges[i].q_at_min.data(), ranges[i].q_at_min.data() + ranges[i].q_at_min.size());
    w.q_max.assign(ranges[i].q_at_max.data(), ranges[i].q_at_max.data() + ranges[i].q_at_max.size());
    out.push_back(std::move(w));
  }
  return out;
}

io::ModelConfig rigid_arm_model_config(const io::ArmConfig& a, const std::vector<JointWorkspace>& ws) {
  io::ModelConfig cfg;
  cfg.path = a.path;
  cfg.sources = a.sources;
  for (size_t i = 0; i < a.arm.motors.size(); ++i) {
    model::JointParams j = a.arm.motors[i];
    j.link_inertia_kg_m2 = ws.at(i).link_inertia_kg_m2(ws[i].nominal);
    j.total_inertia_kg_m2 = std::numeric_limits<double>::quiet_NaN();
    cfg.joints.push_back(j);
  }
  cfg.drives = a.drives;
  cfg.analysis = a.analysis;  // the arm's analysis: section (its loop rate), as a joint config's
  // A joint without motor data is no joint to design: say so wherever the config's notes go.
  if (!a.held_joints.empty()) cfg.warnings.push_back(a.path + ": " + io::held_joints_line(a) + "; designing the motorised joints only");
  return cfg;
}

std::vector<double> pose_with_link_inertia(const JointWorkspace& w, const std::vector<double>& q_lo,
                                          const std::vector<double>& q_hi, double J) {
  // Bisection on the segment from the lightest to the heaviest configuration: Jl(a) < J <= Jl(b).
  double a = 0.0, b = 1.0;
  auto at = [&](double t) {
    std::vector<double> q(q_lo.size());
    for (size_t d = 0; d < q.size(); ++d) q[d] = q_lo[d] + t * (q_hi[d] - q_lo[d]);
    return q;
  };
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (a + b);
    (w.link_inertia_kg_m2(at(m)) < J ? a : b) = m;
  }
  return at(0.5 * (a + b));
}

design::UncertaintySet workspace_set(const JointWorkspace& w) {
  design::UncertaintySet u;
  u.kind = "workspace";
  const Extreme lo = w.q_min.empty() ? extreme(w, -1.0) : Extreme{w.q_min, w.J_min};
  const Extreme hi = w.q_max.empty() ? extreme(w, 1.0) : Extreme{w.q_max, w.J_max};
  u.nominal.values = {{"Jl", w.link_inertia_kg_m2(w.nominal)}};
  if (hi.J > lo.J) u.ranges.push_back({"Jl", lo.J, hi.J});
  u.locate = [w, lo, hi](const design::Scenario& s) {
    const double J = value_of(s, "Jl", lo.J);
    return "Jl = " + format_number(J, 5) + " kg m^2 at " + config_text(w, pose_with_link_inertia(w, lo.q, hi.q, J));
  };
  u.sample = [w](std::mt19937_64& rng, std::string* where) {
    std::vector<double> q(w.lo.size());
    for (size_t d = 0; d < q.size(); ++d) q[d] = std::uniform_real_distribution<double>(w.lo[d], w.hi[d])(rng);
    const double J = w.link_inertia_kg_m2(q);
    if (where) *where = "Jl = " + format_number(J, 5) + " kg m^2 at " + config_text(w, q);
    return design::Scenario{{{"Jl", J}}};
  };
  u.coverage = "every configuration: link inertia Jl in [" + format_number(lo.J, 5) + ", " + format_number(hi.J, 5) +
               "] kg m^2 (lightest at " + config_text(w, lo.q) + ", heaviest at " + config_text(w, hi.q) +
               "), the interval's ends and interior points, refined by a scan and golden section";
  return u;
}

design::UncertaintySet fit_set(const io::FitResultInfo& fit, double k, const model::JointParams& joint,
                               const std::vector<design::Variable>& vars) {
  design::UncertaintySet u;
  u.kind = "fit";
  const double n0 = joint.gear_ratio;
  const bool split_J = std::isnan(joint.total_inertia_kg_m2), split_B = std::isnan(joint.total_damping_Nms_per_rad);
  std::string skipped;
  for (const auto& p : fit.parameters) {
    if (p.fixed) continue;
    if (!p.identifiable || !std::isfinite(p.stddev) || !(p.stddev >= 0.0))
      throw InputError(p.where, "fit:" + format_number(k, 3) + " needs the std of '" + p.name +
                                    "', which this fit did not determine");
    std::string name = p.name;
    double lo = std::max(p.value - k * p.stddev, 0.01 * p.value), hi = p.value + k * p.stddev;
    if (name == "J" && split_J) {  // the uncertainty is the link part's: Jl = n0 (J - n0 Jm)
      name = "Jl";
      lo = std::max(n0 * (lo - n0 * joint.motor_inertia_kg_m2), 0.01 * joint.link_inertia_kg_m2);
      hi = n0 * (hi - n0 * joint.motor_inertia_kg_m2);
    } else if (name == "B" && split_B) {
      name = "Bl";
      lo = std::max(n0 * (lo - n0 * joint.motor_damping_Nms_per_rad), 0.0);
      hi = n0 * (hi - n0 * joint.motor_damping_Nms_per_rad);
    }
    bool varied = false;
    for (const auto& v : vars) varied = varied || v.name == p.name || v.name == name;
    if (varied) {
      skipped += (skipped.empty() ? "" : ", ") + p.name;
      continue;
    }
    if (hi > lo) u.ranges.push_back({name, lo, hi});
  }
  u.coverage = "the fit's " + format_number(k, 3) + "-sigma ellipsoid, through the box value +- " + format_number(k, 3) +
               " std that contains it (FIT.yaml has no covariance matrix; conservative): vertices, centre, axis "
               "points, refined per axis" +
               (skipped.empty() ? std::string() : "; not uncertain because designed: " + skipped);
  return u;
}

design::UncertaintySet range_set(const std::vector<design::ParamRange>& ranges) {
  design::UncertaintySet u;
  u.ranges = ranges;
  std::string t;
  for (const auto& r : ranges)
    t += (t.empty() ? "" : ", ") + r.name + " in [" + format_number(r.lo, 5) + ", " + format_number(r.hi, 5) + "]";
  u.coverage = "the box " + t + ": vertices, centre and interior axis points, refined by a scan and golden section "
               "per dimension";
  return u;
}

design::UncertaintySet combine(const design::UncertaintySet& a, const design::UncertaintySet& b) {
  if (a.ranges.empty() && !a.sample) return b;
  design::UncertaintySet u = a;
  u.kind = a.kind + "+" + b.kind;
  for (const auto& r : b.ranges) {
    auto it = std::find_if(u.ranges.begin(), u.ranges.end(), [&](const design::ParamRange& e) { return e.name == r.name; });
    if (it != u.ranges.end()) *it = r;
    else u.ranges.push_back(r);
  }
  for (const auto& v : b.nominal.values) u.nominal.values.push_back(v);
  u.coverage = a.coverage + "; " + b.coverage;
  const auto sa = a.sample, sb = b.sample;
  const auto ra = a.ranges, rb = b.ranges;
  // Each part's own sampler (uniform in its box without one), the values put together.
  auto part = [](const std::function<design::Scenario(std::mt19937_64&, std::string*)>& s,
                 const std::vector<design::ParamRange>& r, std::mt19937_64& rng, std::string* where) {
    if (s) return s(rng, where);
    design::Scenario sc;
    for (const auto& e : r) sc.values.emplace_back(e.name, std::uniform_real_distribution<double>(e.lo, e.hi)(rng));
    if (where) *where = design::to_string(sc);
    return sc;
  };
  u.sample = [sa, sb, ra, rb, part](std::mt19937_64& rng, std::string* where) {
    std::string wa, wb;
    design::Scenario s = part(sa, ra, rng, &wa);
    const design::Scenario t = part(sb, rb, rng, &wb);
    s.values.insert(s.values.end(), t.values.begin(), t.values.end());
    if (where) *where = wa + (wa.empty() || wb.empty() ? "" : "; ") + wb;
    return s;
  };
  const auto la = a.locate;
  u.locate = [la](const design::Scenario& s) { return (la ? la(s) + "; " : std::string()) + design::to_string(s); };
  return u;
}

std::vector<RobustJointDesign> robust_design_joints(const io::DesignSettings& ds, const io::ModelConfig& cfg,
                                                    const std::string& joint,
                                                    const std::optional<io::FitResultInfo>& fit,
                                                    const std::vector<JointWorkspace>* workspaces) {
  if (ds.robust_workspace && !cfg.arm && !workspaces)
    throw InputError(cfg.path, "--robust workspace needs an arm config (arm: section, e.g. configs/design_arm.yaml); "
                               "for one joint give --range Jl=LO:HI");
  if (!std::isnan(ds.robust_fit_sigma) && !fit)
    throw InputError(cfg.path, "--robust fit:K needs a fitted model (--model FIT.yaml, written by `jointdyn fit --out`)");
  std::vector<size_t> idx;
  if (!joint.empty()) idx.push_back(cfg.joint_index(joint));
  else
    for (size_t j = 0; j < cfg.joints.size(); ++j) idx.push_back(j);
  std::vector<RobustJointDesign> out;
  for (size_t j : idx) {
    RobustJointDesign r;
    r.joint_index = j;
    r.problem = io::make_design_problem(ds, cfg, j);
    design::UncertaintySet u;
    if (ds.robust_workspace)
      u = workspace_set(workspaces ? workspaces->at(j) : arm_workspace(*cfg.arm, static_cast<int>(j)));
    if (!std::isnan(ds.robust_fit_sigma)) u = combine(u, fit_set(*fit, ds.robust_fit_sigma, cfg.joints[j], ds.variables));
    if (!ds.ranges.empty()) u = combine(u, range_set(ds.ranges));
    r.summary = design::robust_optimize(r.problem, u, ds.options, ds.robust);
    out.push_back(std::move(r));
  }
  return out;
}

namespace {
io::Json certificate_json(const design::Certificate& c) {
  io::Json a = io::Json::array();
  for (const auto& e : c.entries) {
    io::Json point = io::Json::object();
    for (const auto& [n, v] : e.worst_point.values) point[n] = io::json_number(v);
    a.push_back({{"name", e.name},
                 {"sense", e.sense},
                 {"bound", io::json_number(e.bound)},
                 {"worst_value", io::json_number(e.worst_value)},
                 {"worst_point", point},
                 {"worst_where", e.worst_where},
                 {"satisfied", e.satisfied},
                 {"check_worst_value", io::json_number(e.check_worst_value)},
                 {"check_where", e.check_where},
                 {"check_violations", e.check_violations}});
  }
  return {{"constraints", a},
          {"check_points", c.check_points},
          {"search_evaluations", c.search_evaluations},
          {"objective_worst", io::json_number(c.objective_worst)},
          {"holds", c.holds()}};
}
}  // namespace

io::Json robust_json(const RobustJointDesign& r, const io::DesignSettings& ds) {
  const design::RobustSummary& s = r.summary;
  io::Json j = design_json(JointDesign{r.joint_index, r.problem, s.design}, ds);
  io::Json ranges = io::Json::array();
  for (const auto& e : s.set.ranges)
    ranges.push_back({{"name", e.name}, {"lo", io::json_number(e.lo)}, {"hi", io::json_number(e.hi)}});
  io::Json nominal = io::Json::object();
  if (!s.nominal.x.empty()) {
    io::Json x = io::Json::object();
    for (size_t i = 0; i < s.nominal.x.size(); ++i) x[s.nominal.variable_names[i]] = io::json_number(s.nominal.x[i]);
    nominal = {{"design", x},
               {"objective", io::json_number(s.nominal.objective)},
               {"status", design::to_string(s.nominal.status)},
               {"certificate", certificate_json(s.nominal_certificate)}};
  }
  io::Json nom_point = io::Json::object();
  for (const auto& [n, v] : s.set.nominal.values) nom_point[n] = io::json_number(v);
  j["robust"] = {{"kind", s.set.kind},
                 {"coverage", s.set.coverage},
                 {"ranges", ranges},
                 {"nominal_point", nom_point},
                 {"rounds", s.rounds},
                 {"scenarios", s.scenarios.size()},
                 {"certificate", certificate_json(s.certificate)},
                 {"certified", s.ok()},
                 {"nominal", nominal},
                 {"wall_time_s", s.wall_time_s}};
  return j;
}

}  // namespace jointdyn::pipeline
