// jointdyn/pipeline/design_json.cpp
#include "pipeline/design_json.hpp"

#include "design/optimize.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::pipeline {
using io::json_number;

std::string objective_unit(const std::string& name) { return name.rfind("peak:", 0) == 0 ? "dB" : "rad/s"; }

std::string constraint_text(const std::string& name) {
  if (name == "paper_rule") return "PM [deg] - GM [dB] (the paper's rule, not sound practice)";
  if (name == "gm_min_dB") return "gain margin [dB]";
  if (name == "pm_min_deg") return "phase margin [deg]";
  if (name == "closed_loop_stable") return "max Re(closed-loop pole) [rad/s]";
  if (name == "peak_min_dB") return "peak gain [dB]";
  if (name == "crossover_min_rad_s" || name == "crossover_max_rad_s") return "gain crossover [rad/s]";
  return name;
}

analysis::RankingFigures design_ranking(const JointDesign& r) {
  const model::JointParams& p = r.summary.x.empty() ? r.problem.joint : r.summary.joint;
  return analysis::ranking_figures(analysis::open_loop({p, r.problem.loop}), r.problem.margins);
}

io::Json design_json(const JointDesign& r, const io::DesignSettings& ds) {
  const auto& s = r.summary;
  io::Json j;
  j["name"] = s.name;
  io::Json d = io::Json::object();
  const model::JointParams& p = s.x.empty() ? r.problem.joint : s.joint;
  d["B"] = json_number(design::get_design_param(p, "B"));
  d["n"] = json_number(p.gear_ratio);
  d["Kp"] = json_number(p.loop_gain_V_per_rad);  // [V/rad], the loop gain (varied or fixed)
  // The controller's other gains, where it has them (a P design's JSON is what it was).
  if (p.controller != model::ControllerKind::P) {
    d["controller"] = model::to_string(p.controller);
    d["Kd"] = json_number(p.derivative_gain_V_s_per_rad);  // [V s/rad]
    d["Tf"] = json_number(p.derivative_filter_s);          // [s]
  }
  if (p.controller == model::ControllerKind::PID) d["Ki"] = json_number(p.integral_gain_V_per_rad_s);  // [V/(rad s)]
  for (size_t i = 0; i < s.x.size(); ++i)
    if (s.variable_names[i] != "B" && s.variable_names[i] != "n" && s.variable_names[i] != "Kp" && !d.contains(s.variable_names[i]))
      d[s.variable_names[i]] = json_number(s.x[i]);
  j["design"] = d;
  const analysis::RankingFigures rf = design_ranking(r);
  j["figures"] = {{"Kv_per_s", json_number(rf.velocity_constant_per_s)},
                  {"bandwidth_rad_s", json_number(rf.bandwidth_rad_s)},
                  {"crossover_rad_s", json_number(rf.crossover_rad_s)}};
  j["objective"] = {{"name", s.objective_name},
                    {"value", json_number(s.objective)},
                    {"unit", objective_unit(s.objective_name)},
                    {"sense", "maximize"}};
  io::Json cs = io::Json::array();
  for (const auto& c : s.constraints)
    cs.push_back({{"name", c.name},
                  {"value", json_number(c.value)},
                  {"bound", json_number(c.bound)},
                  {"active", c.active},
                  {"sense", c.sense},
                  {"satisfied", c.satisfied},
                  {"best_value", json_number(c.best_value)}});
  j["constraints"] = cs;
  io::Json act = io::Json::array();
  for (const auto& c : s.constraints)
    if (c.active) act.push_back(c.name);
  j["active_constraints"] = act;
  j["inertia_matching_n"] = json_number(model::inertia_matching_gear_ratio(p));
  j["evaluations"] = s.evaluations;
  j["status"] = design::to_string(s.status);
  j["message"] = s.message;
  j["preset"] = ds.constraints.preset;
  io::Json vars = io::Json::array();
  for (size_t i = 0; i < r.problem.variables.size(); ++i) {
    const auto& v = r.problem.variables[i];
    const int b = i < s.at_bound.size() ? s.at_bound[i] : 0;
    io::Json jv = {{"name", v.name},
                   {"lo", json_number(v.lo)},
                   {"hi", json_number(v.hi)},
                   {"at_bound", b != 0},
                   {"bound_side", b < 0 ? "lower" : b > 0 ? "upper" : ""}};
    if (v.discrete()) {
      io::Json ch = io::Json::array();
      for (double c : v.choices) ch.push_back(json_number(c));
      jv["choices"] = ch;
    }
    vars.push_back(jv);
  }
  j["variables"] = vars;
  j["margins"] = {{"gm_db", json_number(s.margins.gm_dB)},
                  {"wg_rad_s", json_number(s.margins.wg_rad_s)},
                  {"pm_deg", json_number(s.margins.pm_deg)},
                  {"wp_rad_s", json_number(s.margins.wp_rad_s)},
                  {"stable", s.margins.closed_loop_stable}};
  io::Json st = io::Json::array();
  for (const auto& g : s.stages)
    st.push_back({{"algorithm", g.algorithm},
                  {"nlopt_result", g.nlopt_result},
                  {"nlopt_result_name", g.nlopt_result_name},
                  {"evaluations", g.evaluations}});
  j["stages"] = st;
  j["seed"] = ds.options.seed;
  j["xtol_log10"] = ds.options.xtol_log10;
  j["wall_time_s"] = s.wall_time_s;
  io::Json start = io::Json::object();
  for (size_t i = 0; i < s.start_x.size(); ++i) start[s.variable_names[i]] = json_number(s.start_x[i]);
  j["start"] = {{"design", start}, {"objective", json_number(s.start_objective)}, {"feasible", s.start_feasible}};
  if (s.grid) {
    io::Json gx = io::Json::object();
    for (size_t i = 0; i < s.grid->x.size(); ++i) gx[s.variable_names[i]] = json_number(s.grid->x[i]);
    io::Json sp = io::Json::array();
    for (double v : s.grid->spacing_log10) sp.push_back(v);
    j["verify_grid"] = {{"points_per_axis", s.grid->points_per_axis},
                        {"evaluations", s.grid->evaluations},
                        {"found_feasible", s.grid->found_feasible},
                        {"design", gx},
                        {"objective", json_number(s.grid->objective)},
                        {"spacing_log10", sp}};
  }
  return j;
}

}  // namespace jointdyn::pipeline
