// jointdyn/pipeline/arm_margins.cpp: the worst margins of a rigid-body arm's joints over the
// workspace (pipeline/arm_margins.hpp).
#include "pipeline/arm_margins.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/loop_spec.hpp"
#include "analysis/peak_gain.hpp"
#include "core/error.hpp"
#include "io/writers/loop_json.hpp"
#include "io/text/text.hpp"

namespace jointdyn::pipeline {
namespace {

// The joint's loop with link inertia Jl [kg m^2] (the total J left to the model: n Jm + Jl / n).
PoseMargins margins_at(const model::JointParams& joint, double Jl, const io::AnalysisSettings& a) {
  PoseMargins p;
  p.link_inertia_kg_m2 = Jl;
  p.joint = joint;
  p.joint.link_inertia_kg_m2 = Jl;
  p.joint.total_inertia_kg_m2 = std::numeric_limits<double>::quiet_NaN();
  p.loop = analysis::open_loop({p.joint, a});
  p.report = analysis::analyze(p.loop, a.margins, a.peak);
  return p;
}

// The margins at pose q (Jl = M_ii(q) of workspace w).
PoseMargins margins_at_pose(const model::JointParams& joint, const JointWorkspace& w, const std::vector<double>& q,
                            const io::AnalysisSettings& a) {
  PoseMargins p = margins_at(joint, w.link_inertia_kg_m2(q), a);
  p.q_rad = q;
  return p;
}

// A margin to minimise: NaN (not computed) counts as the best (+inf), like "no crossing".
double score(double v) { return std::isnan(v) ? std::numeric_limits<double>::infinity() : v; }

// The link inertia in [lo, hi] where f (a margin) is smallest: `n` evenly spaced points, ends
// included, then golden-section search between the best point's neighbours (kept only when it
// improves on the scan). *evals counts the calls of f.
template <class F>
double worst_inertia(const F& f, double lo, double hi, int n, int* evals) {
  if (!(hi > lo)) {
    ++*evals;
    return lo;
  }
  std::vector<double> J(static_cast<size_t>(n)), v(J.size());
  for (int k = 0; k < n; ++k) {
    J[static_cast<size_t>(k)] = k == n - 1 ? hi : lo + (hi - lo) * k / (n - 1);
    v[static_cast<size_t>(k)] = f(J[static_cast<size_t>(k)]);
  }
  *evals += n;
  const size_t b = static_cast<size_t>(std::min_element(v.begin(), v.end()) - v.begin());
  double a = J[b == 0 ? 0 : b - 1], c = J[std::min(b + 1, J.size() - 1)];
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = c - g * (c - a), x2 = a + g * (c - a), f1 = f(x1), f2 = f(x2);
  *evals += 2;
  while (c - a > 1e-12 * std::max(std::abs(hi), 1e-300)) {
    if (f1 < f2) {
      c = x2, x2 = x1, f2 = f1, x1 = c - g * (c - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (c - a), f2 = f(x2);
    }
    ++*evals;
  }
  const double xr = f1 < f2 ? x1 : x2;
  return std::min(f1, f2) < v[b] ? xr : J[b];
}

// The pose where w's link inertia is J: an end of the range is its searched pose.
std::vector<double> pose_of(const JointWorkspace& w, double J) {
  if (J <= w.J_min) return w.q_min;
  if (J >= w.J_max) return w.q_max;
  return pose_with_link_inertia(w, w.q_min, w.q_max, J);
}

JointWorkspaceMargins joint_margins(const model::JointParams& joint, size_t index, const JointWorkspace& w,
                                    const io::AnalysisSettings& a, int n) {
  JointWorkspaceMargins m;
  m.name = joint.name;
  m.joint_index = index;
  m.link_inertia_min_kg_m2 = w.J_min;
  m.link_inertia_max_kg_m2 = w.J_max;
  m.nominal = margins_at_pose(joint, w, w.nominal, a);
  bool stable = m.nominal.report.margins.closed_loop_stable;
  auto margin = [&](double analysis::Margins::*field) {
    return [&, field](double Jl) {
      const PoseMargins p = margins_at(joint, Jl, a);
      stable = stable && p.report.margins.closed_loop_stable;
      return score(p.report.margins.*field);
    };
  };
  const double J_gm = worst_inertia(margin(&analysis::Margins::gm_dB), w.J_min, w.J_max, n, &m.evaluations);
  const double J_pm = worst_inertia(margin(&analysis::Margins::pm_deg), w.J_min, w.J_max, n, &m.evaluations);
  m.worst_gm = margins_at_pose(joint, w, pose_of(w, J_gm), a);
  m.worst_pm = margins_at_pose(joint, w, pose_of(w, J_pm), a);
  m.stable_everywhere = stable && m.worst_gm.report.margins.closed_loop_stable && m.worst_pm.report.margins.closed_loop_stable;
  m.margins_met = analysis::engineering_rule(m.worst_gm.report, a.min_gm_dB, a.min_pm_deg) &&
                  analysis::engineering_rule(m.worst_pm.report, a.min_gm_dB, a.min_pm_deg) && m.stable_everywhere;
  return m;
}

io::Json pose_json(const PoseMargins& p, const std::string& name, const io::AnalysisSettings& a) {
  return {{"pose_rad", p.q_rad},
          {"link_inertia_kg_m2", p.link_inertia_kg_m2},
          {"loop", io::loop_json(name, p.loop, true, p.report, a)}};
}

std::string vector_text(const std::vector<double>& q) {
  std::string t;
  for (double v : q) t += (t.empty() ? "" : ", ") + io::format_number(v, 4);
  return "[" + t + "]";
}

std::vector<std::string> pose_joint_names(const io::ArmConfig& arm) {
  std::vector<std::string> n;
  for (const auto* s : arm.arm.moving()) n.push_back(s->joint_name);
  return n;
}

}  // namespace

bool ArmMarginsRun::all_met() const {
  return std::all_of(joints.begin(), joints.end(), [](const JointWorkspaceMargins& j) { return j.margins_met; });
}

std::vector<JointWorkspaceMargins> workspace_margins(const io::ModelConfig& cfg, const std::vector<JointWorkspace>& ws,
                                                     const std::string& joint, int scan_points) {
  if (scan_points < 3) throw InputError("scan_points", "expected >= 3 link inertias per margin, got " + std::to_string(scan_points));
  const size_t only = joint.empty() ? cfg.joints.size() : cfg.joint_index(joint);
  std::vector<JointWorkspaceMargins> out;
  for (size_t i = 0; i < cfg.joints.size() && i < ws.size(); ++i)
    if (joint.empty() || i == only) out.push_back(joint_margins(cfg.joints[i], i, ws[i], cfg.analysis, scan_points));
  return out;
}

ArmMarginsRun run_arm_margins(const ArmMarginsRequest& q) {
  ArmMarginsRun run;
  run.arm = load_arm_with_overrides(q.config, q.set, q.controller);
  const std::vector<JointWorkspace> ws = rigid_arm_workspaces(run.arm.arm);
  run.cfg = rigid_arm_model_config(run.arm, ws);
  run.cfg.warnings.insert(run.cfg.warnings.begin(), run.arm.warnings.begin(), run.arm.warnings.end());
  if (q.delay_s > 0.0) {
    run.cfg.analysis.delay_s = q.delay_s;
    run.cfg.sources.set("analysis.delay_s", io::format_double(q.delay_s), "cli (--delay)");
  }
  apply_analysis_args(q.analysis, &run.cfg);
  apply_rate_args(q.rate, &run.cfg);
  analysis::check_sampling(run.cfg.analysis, "--delay");
  run.joints = workspace_margins(run.cfg, ws, q.joint, q.scan_points);
  return run;
}

io::Json joint_workspace_margins_json(const JointWorkspaceMargins& m, const io::AnalysisSettings& a) {
  const auto& gm = m.worst_gm.report.margins;
  const auto& pm = m.worst_pm.report.margins;
  return {{"name", m.name},
          {"link_inertia_min_kg_m2", io::json_number(m.link_inertia_min_kg_m2)},
          {"link_inertia_max_kg_m2", io::json_number(m.link_inertia_max_kg_m2)},
          {"gain_margin_dB", io::json_number(gm.gm_dB)},
          {"gain_margin_pose_rad", m.worst_gm.q_rad},
          {"gain_margin_link_inertia_kg_m2", m.worst_gm.link_inertia_kg_m2},
          {"phase_margin_deg", io::json_number(pm.pm_deg)},
          {"phase_margin_pose_rad", m.worst_pm.q_rad},
          {"phase_margin_link_inertia_kg_m2", m.worst_pm.link_inertia_kg_m2},
          {"stable_everywhere", m.stable_everywhere},
          {"margins_met", m.margins_met},
          {"evaluations", m.evaluations},
          {"nominal", pose_json(m.nominal, m.name, a)},
          {"worst_gain_margin", pose_json(m.worst_gm, m.name, a)},
          {"worst_phase_margin", pose_json(m.worst_pm, m.name, a)}};
}

io::Json arm_margins_json(const ArmMarginsRun& run) {
  io::Json joints = io::Json::array();
  for (const auto& m : run.joints) joints.push_back(joint_workspace_margins_json(m, run.cfg.analysis));
  return {{"source", run.arm.path},
          {"kind", "arm_workspace_margins"},
          {"units", "SI"},
          {"warnings", run.cfg.warnings},
          {"pose_joints", pose_joint_names(run.arm)},
          {"all_met", run.all_met()},
          {"joints", joints}};
}

std::vector<std::vector<std::string>> arm_margins_rows(const ArmMarginsRun& run) {
  std::vector<std::vector<std::string>> rows{
      {"joint", "case", "gm_db", "wg_rad_s", "pm_deg", "wp_rad_s", "Kv_per_s", "bandwidth_rad_s", "stable",
       "link_inertia_kg_m2", "q_rad"}};
  for (const auto& m : run.joints)
    for (const auto& [which, p] : {std::pair<const char*, const PoseMargins*>{"nominal", &m.nominal},
                                   {"worst_gm", &m.worst_gm}, {"worst_pm", &m.worst_pm}}) {
      const auto& g = p->report.margins;
      std::string q;
      for (double v : p->q_rad) q += (q.empty() ? "" : " ") + io::format_double(v);
      rows.push_back({m.name, which, io::format_double(g.gm_dB), io::format_double(g.wg_rad_s), io::format_double(g.pm_deg),
                      io::format_double(g.wp_rad_s), io::format_double(analysis::velocity_constant(p->loop)),
                      io::format_double(p->report.closed_loop.bandwidth_rad_s), g.closed_loop_stable ? "true" : "false",
                      io::format_double(p->link_inertia_kg_m2), q});
    }
  return rows;
}

std::string arm_margins_text(const ArmMarginsRun& run, const units::DisplayUnits& shown) {
  const units::Quantity fq = units::Quantity::Frequency;
  const std::string fu = shown.label(fq);
  const auto names = pose_joint_names(run.arm);
  std::ostringstream o;
  const auto& a = run.cfg.analysis;
  o << "jointdyn margins: " << run.arm.path << " (rigid-body arm '" << run.arm.arm.name << "'; each joint's loop V -> "
    << analysis::to_string(a.output) << (a.sample_rate_hz > 0 ? ", sampled at " + io::format_number(a.sample_rate_hz, 6) + " Hz" : "")
    << ", worst over the workspace)\n";
  std::string nm;
  for (const auto& n : names) nm += (nm.empty() ? "" : ", ") + n;
  o << "q = (" << nm << ") rad; Jl = M_ii(q), the link inertia the joint model reads (J = n Jm + Jl / n)\n\n";
  std::vector<std::vector<std::string>> rows{{"joint", "case", "GM [dB]", "wg [" + fu + "]", "PM [deg]", "wp [" + fu + "]",
                                              "Kv [1/s]", "bandwidth [" + fu + "]", "stable", "Jl [kg m^2]", "q [rad]"}};
  auto f = [&](double w) { return io::format_number(shown.show(fq, w), 5); };
  for (const auto& m : run.joints)
    for (const auto& [which, p] : {std::pair<const char*, const PoseMargins*>{"nominal", &m.nominal},
                                   {"worst GM", &m.worst_gm}, {"worst PM", &m.worst_pm}}) {
      const auto& g = p->report.margins;
      rows.push_back({p == &m.nominal ? m.name : "", which, io::format_number(g.gm_dB, 5), f(g.wg_rad_s),
                      io::format_number(g.pm_deg, 5), f(g.wp_rad_s),
                      io::format_number(analysis::velocity_constant(p->loop), 5), f(p->report.closed_loop.bandwidth_rad_s),
                      g.closed_loop_stable ? "yes" : "NO", io::format_number(p->link_inertia_kg_m2, 5),
                      // Jl constant over the workspace: every pose is the worst, none to name
                      p != &m.nominal && !(m.link_inertia_max_kg_m2 > m.link_inertia_min_kg_m2 * (1.0 + 1e-9))
                          ? std::string("any pose (Jl constant)")
                          : vector_text(p->q_rad)});
    }
  o << io::format_table(rows) << "\n";
  for (const auto& m : run.joints)
    o << "joint " << m.name << ": Jl over the workspace " << io::format_number(m.link_inertia_min_kg_m2, 5) << " .. "
      << io::format_number(m.link_inertia_max_kg_m2, 5) << " kg m^2; closed loop "
      << (m.stable_everywhere ? "stable at every Jl evaluated" : "UNSTABLE somewhere") << "; engineering verdict (GM >= "
      << io::format_number(a.min_gm_dB, 3) << " dB, PM >= " << io::format_number(a.min_pm_deg, 3)
      << " deg at the worst poses): " << (m.margins_met ? "pass" : "fail") << "\n";
  return o.str();
}

}  // namespace jointdyn::pipeline
