// jointdyn/cli/design_presentation.cpp
#include "cli/design_presentation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "io/text/text.hpp"
#include "model/joint_fields.hpp"
#include "pipeline/design_json.hpp"

namespace jointdyn::cli {
namespace {
using io::format_number;

std::string unit_of(const std::string& var) {
  const model::JointField* f = model::find_joint_field_by_name(var);
  return f ? f->unit : "";
}
std::string num(double v) { return io::format_double(v); }
std::string short_num(double v) { return format_number(v, 6); }

std::string indent_table(const std::vector<std::vector<std::string>>& rows) {
  const std::string table = io::format_table(rows);
  std::string t;
  size_t pos = 0;
  while (pos < table.size()) {
    const size_t e = table.find('\n', pos);
    t += "    " + table.substr(pos, e - pos) + "\n";
    if (e == std::string::npos) break;
    pos = e + 1;
  }
  return t;
}

//! The unit of a constraint's value and bound (the paper's rule subtracts dB from deg; shown as such).
std::string constraint_unit(const std::string& name, bool crossover, const std::string& fu) {
  auto ends = [&](const std::string& x) { return name.size() > x.size() && name.substr(name.size() - x.size()) == x; };
  return crossover                       ? fu
         : name == "paper_rule"          ? "deg - dB"
         : name == "closed_loop_stable"  ? "rad/s"
         : ends("_dB")                   ? "dB"
         : ends("_deg")                  ? "deg"
                                         : "-";
}

// What the optimum is made of: variables at a bound (with a hint), the active constraints, and
// the inertia-matching gear ratio beside the designed n.
// " N m s/rad" ("" for the dimensionless n).
std::string unit_suffix(const std::string& var) {
  const std::string u = unit_of(var);
  return u.empty() ? "" : " " + u;
}

std::string optimum_notes(const pipeline::JointDesign& r, const units::DisplayUnits& shown,
                          const pipeline::GearBoxEnds* n_ends) {
  const auto& s = r.summary;
  const auto& p = r.problem;
  std::string t;
  if (s.x.empty()) return t;
  for (size_t i = 0; i < s.at_bound.size() && i < p.variables.size(); ++i) {
    if (s.at_bound[i] == 0) continue;
    const auto& v = p.variables[i];
    const bool lower = s.at_bound[i] < 0;
    const std::string side = lower ? "lower" : "upper";
    const std::string limit = v.name != "n" || !n_ends ? "" : lower ? n_ends->lower : n_ends->upper;
    t += "  at bound    " + v.name + " = " + short_num(s.x[i]) + unit_suffix(v.name);
    if (!limit.empty())  // the drive's gear interval, not the --vary box, ends here
      t += " is at the " + side + " end of its drive's gear range for the task, which the drive's " + limit +
           " limit sets (not the --vary n box): the objective wants n " + (lower ? "smaller" : "larger") +
           " and the drive cannot execute the task beyond it (jointdyn arm --gear-range shows the range)\n";
    else
      t += " is at its " + side + " bound: the objective wants it " + (lower ? "smaller" : "larger") +
           " and no constraint stops it there; the box decides this value (widen --vary " + v.name +
           "=LO:HI if a value beyond it is buildable)\n";
  }
  std::string act;
  for (const auto& c : s.constraints)
    if (c.active) {
      const bool crossover = c.name == "crossover_min_rad_s" || c.name == "crossover_max_rad_s";
      const units::Quantity fq = units::Quantity::Frequency;
      const std::string u = constraint_unit(c.name, crossover, shown.label(fq));
      act += (act.empty() ? "" : ", ") + c.name + " (" + short_num(crossover ? shown.show(fq, c.value) : c.value) +
             (u == "-" ? "" : " " + u) + ")";
    }
  bool any_bound = false;
  for (int b : s.at_bound) any_bound = any_bound || b != 0;
  t += "  active      " +
       (act.empty() ? std::string("none: ") + (any_bound ? "the variables' bounds make the optimum"
                                                          : "the optimum is interior (the objective's own maximum)")
                    : act + ": the optimum sits on these constraints") +
       "\n";
  bool n_designed = false;
  for (const auto& v : p.variables) n_designed = n_designed || v.name == "n";
  const double nm = model::inertia_matching_gear_ratio(s.joint);
  if (std::isfinite(nm))
    t += "  gear        n = " + short_num(s.joint.gear_ratio) + (n_designed ? " designed" : " (fixed)") +
         "; inertia matching sqrt(Jl/Jm) = " +
         short_num(nm) + " (reflected link inertia Jl/n^2 equal to the rotor's Jm: the most link acceleration per "
         "unit motor torque). They differ because the design maximises " + s.objective_name +
         " under the margins, not acceleration per torque: the back-EMF term n Ke Kt grows with n and the margins "
         "move with J = n Jm + Jl/n\n";
  return t;
}
}  // namespace

std::string constraints_text(const design::DesignProblem& p) {
  std::string t;
  for (const auto& c : p.constraints) {
    std::string e;
    switch (c.kind) {
      case design::ConstraintKind::MinGainMargin: e = "GM >= " + short_num(c.bound) + " dB"; break;
      case design::ConstraintKind::MinPhaseMargin: e = "PM >= " + short_num(c.bound) + " deg"; break;
      case design::ConstraintKind::PaperRule: e = "PM [deg] - GM [dB] > " + short_num(c.bound); break;
      case design::ConstraintKind::MinCrossover: e = "wp >= " + short_num(c.bound) + " rad/s"; break;
      case design::ConstraintKind::MaxCrossover: e = "wp <= " + short_num(c.bound) + " rad/s"; break;
      case design::ConstraintKind::ClosedLoopStable: e = "closed loop stable"; break;
      case design::ConstraintKind::MinPeak: e = "peak gain >= " + short_num(c.bound) + " dB"; break;
    }
    t += (t.empty() ? "" : ", ") + e;
  }
  return t.empty() ? "no constraint" : t;
}

//! The design parameters B, n and Kp when they are not varied: "n = 1 (fixed)", at the design (a B
//! from the motor's Bm, NaN total, is n Bm + Bl/n and moves with a varied n: given at the designed n).
static std::vector<std::string> fixed_text(const design::DesignProblem& p, const design::DesignSummary& s) {
  bool n_varied = false, b_varied = false, kp_varied = false;
  for (const auto& v : p.variables) {
    n_varied = n_varied || v.name == "n";
    b_varied = b_varied || v.name == "B";
    kp_varied = kp_varied || v.name == "Kp";
  }
  std::vector<std::string> fixed;
  if (!n_varied) fixed.push_back("n = " + short_num(p.joint.gear_ratio) + " (fixed)");
  const model::JointParams& at = s.x.empty() ? p.joint : s.joint;
  if (!b_varied)
    fixed.push_back("B = " + short_num(design::get_design_param(at, "B")) + " N m s/rad" +
                    (std::isnan(at.total_damping_Nms_per_rad) && n_varied ? " (not varied: n Bm + Bl/n at the designed n)"
                                                                          : " (fixed)"));
  if (!kp_varied) fixed.push_back("Kp = " + short_num(p.joint.loop_gain_V_per_rad) + " V/rad (fixed)");
  return fixed;
}

//! --verify-grid's lines: the grid's best feasible point against the optimiser's.
static std::string verify_text(const design::DesignSummary& s, const std::function<double(double)>& objective_shown,
                               const std::string& unit) {
  const auto& g = *s.grid;
  std::string gx;
  for (size_t i = 0; i < g.x.size(); ++i) gx += (gx.empty() ? "" : ", ") + s.variable_names[i] + " = " + short_num(g.x[i]);
  std::string t = "  verify      " + std::to_string(g.points_per_axis) + "-point log grid per axis, " +
                  std::to_string(g.evaluations) + " evaluations: " +
                  (g.found_feasible ? "best feasible " + gx + ", " + s.objective_name + " = " +
                                          short_num(objective_shown(g.objective)) + " " + unit
                                    : std::string("no feasible grid point")) +
                  "\n";
  if (g.found_feasible && !s.x.empty()) {
    double worst = 0.0;
    for (size_t i = 0; i < g.x.size(); ++i)
      if (g.spacing_log10[i] > 0.0)
        worst = std::max(worst, std::abs(std::log10(s.x[i]) - std::log10(g.x[i])) / g.spacing_log10[i]);
    t += "              optimiser vs grid: " + format_number(worst, 3) + " grid spacings apart; objective " +
         (s.objective >= g.objective ? "at least the grid's" : "BELOW the grid's") + "; " +
         format_number(100.0 * s.evaluations / std::max(1, g.evaluations), 3) + " % of the grid's evaluations\n";
  }
  return t;
}

std::string summary_text(const pipeline::JointDesign& r, const io::DesignSettings& ds, const units::DisplayUnits& shown,
                         const pipeline::GearBoxEnds* n_ends) {
  const auto& s = r.summary;
  const auto& p = r.problem;
  const units::Quantity fq = units::Quantity::Frequency;
  const std::string fu = shown.label(fq);
  const bool freq_objective = pipeline::objective_unit(s.objective_name) == "rad/s";
  // Objective values in rad/s are frequencies (the crossover, the bandwidth).
  std::function<double(double)> objective_shown = [&](double v) { return freq_objective ? shown.show(fq, v) : v; };
  std::string t = "joint " + s.name + ": preset " + ds.constraints.preset +
                  (ds.constraints.preset == "paper"
                       ? " (the paper's rule: both margins exist and PM in deg > GM in dB; not sound practice)"
                       : " (" + constraints_text(p) + ")") +
                  "\n";
  std::string unit = freq_objective ? fu : pipeline::objective_unit(s.objective_name);
  // The paper's peak gain 20 log10 |G(j 1e-20)| (= 20 log10 Kv + 400 dB) is shown as such only
  // where the paper is reproduced (--preset paper); elsewhere peak:paper and peak:kv, which rank
  // designs exactly as Kv does, show Kv [1/s].
  const bool paper_number = s.objective_name == "peak:paper" && ds.constraints.preset == "paper";
  std::string objective_line = s.objective_name + " = " + short_num(objective_shown(s.objective)) + " " + unit;
  if (paper_number) {
    objective_line += " (the paper's peak gain 20 log10 |G(jw)| at w = " + short_num(p.peak.w_lo_rad_s) + " rad/s)";
  } else if (s.objective_name == "peak:paper" || s.objective_name == "peak:kv") {
    const double w = s.objective_name == "peak:paper" ? p.peak.w_lo_rad_s : 1.0;
    objective_shown = [w](double v) { return std::pow(10.0, v / 20.0) * w; };  // |G(j w)| w = Kv
    unit = "1/s (Kv)";
    objective_line = s.objective_name + ", which ranks as the velocity constant: Kv = " +
                     short_num(objective_shown(s.objective)) + " 1/s";
    if (std::isinf(pipeline::design_ranking(r).velocity_constant_per_s))  // an integrator: |G| ~ 1/w^2 at low w
      objective_line += " (a type-2 loop: the PID's integrator makes |G(jw)| w grow without bound as w -> 0, so "
                        "the true Kv is infinite at every point and this objective cannot rank designs; use "
                        "--objective crossover)";
  }
  t += "  objective   maximise " + objective_line + "\n";
  std::string dv;
  for (size_t i = 0; i < p.variables.size(); ++i) {
    const auto& v = p.variables[i];
    dv += (dv.empty() ? "" : ", ") + v.name + " = " + (s.x.empty() ? "-" : short_num(s.x[i])) + unit_suffix(v.name) +
          (v.discrete() ? " (from " + std::to_string(v.choices.size()) + " available values)"
                        : " (in [" + short_num(v.lo) + ", " + short_num(v.hi) + "])");
  }
  for (const auto& f : fixed_text(p, s)) dv += ", " + f;
  t += "  design      " + dv + "\n";
  std::string st;
  for (size_t i = 0; i < s.start_x.size(); ++i) st += (st.empty() ? "" : ", ") + s.variable_names[i] + " = " + short_num(s.start_x[i]);
  t += "  start       " + st + ": " + s.objective_name + " = " + short_num(objective_shown(s.start_objective)) + " " + unit +
       (s.start_feasible ? ", feasible" : ", infeasible") + "\n";
  t += "  margins     GM = " + short_num(s.margins.gm_dB) + " dB at wg = " + short_num(shown.show(fq, s.margins.wg_rad_s)) +
       " " + fu + ", PM = " + short_num(s.margins.pm_deg) + " deg at wp = " + short_num(shown.show(fq, s.margins.wp_rad_s)) +
       " " + fu + ", closed loop " + (s.margins.closed_loop_stable ? "stable" : "UNSTABLE") + "\n";
  const analysis::RankingFigures rf = pipeline::design_ranking(r);
  t += "  figures     Kv = " + short_num(rf.velocity_constant_per_s) + " 1/s, bandwidth = " +
       short_num(shown.show(fq, rf.bandwidth_rad_s)) + " " + fu + ", crossover wp = " +
       short_num(shown.show(fq, rf.crossover_rad_s)) + " " + fu + "\n";
  std::vector<std::vector<std::string>> rows{{"constraint", "value", "sense", "bound", "unit", "active", "satisfied", "quantity"}};
  for (const auto& c : s.constraints) {
    const bool crossover = c.name == "crossover_min_rad_s" || c.name == "crossover_max_rad_s";
    const double k = crossover ? shown.show(fq, 1.0) : 1.0;
    rows.push_back({c.name, io::format_number(k * c.value, 8), c.sense, num(k * c.bound), constraint_unit(c.name, crossover, fu),
                    c.active ? "active" : "-", c.satisfied ? "yes" : "NO",
                    crossover ? "gain crossover" : pipeline::constraint_text(c.name)});
  }
  t += indent_table(rows);
  std::string stages;
  for (const auto& g : s.stages)
    stages += (stages.empty() ? "" : "; ") + g.algorithm + " " + g.nlopt_result_name + " (" +
              std::to_string(g.nlopt_result) + ", " + std::to_string(g.evaluations) + " evals)";
  t += "  search      " + stages + "\n";
  t += "              seed " + std::to_string(ds.options.seed) + ", local stop: |step log10 x| < " +
       num(ds.options.xtol_log10) + "; " + std::to_string(s.evaluations) + " model evaluations, " +
       format_number(s.wall_time_s * 1e3, 3) + " ms\n";
  t += "  status      " + std::string(design::to_string(s.status)) + ": " + s.message + "\n";
  t += optimum_notes(r, shown, n_ends);
  if (s.grid) t += verify_text(s, objective_shown, unit);
  return t;
}

std::string robust_text(const pipeline::RobustJointDesign& r, const io::DesignSettings& ds,
                        const units::DisplayUnits& shown, const pipeline::GearBoxEnds* n_ends) {
  const design::RobustSummary& s = r.summary;
  std::string t = summary_text(pipeline::JointDesign{r.joint_index, r.problem, s.design}, ds, shown, n_ends);
  t += "  robust      " + s.set.kind + ": " + s.set.coverage + "; " + std::to_string(s.rounds) + " round(s), " +
       std::to_string(s.scenarios.size()) + " scenarios in the last; the objective above is its worst over them\n";
  const design::Certificate& c = s.certificate;
  std::vector<std::vector<std::string>> rows{
      {"constraint", "bound", "worst", "where (refined search)", "ok", "check worst", "where (check)", "violations"}};
  const units::Quantity fq = units::Quantity::Frequency;
  for (const auto& e : c.entries) {
    // Crossover bounds and values in the --units frequency unit, as in summary_text above.
    const bool crossover = e.name == "crossover_min_rad_s" || e.name == "crossover_max_rad_s";
    const double k = crossover ? shown.show(fq, 1.0) : 1.0;
    const std::string u = constraint_unit(e.name, crossover, shown.label(fq));
    const std::string unit = u == "-" ? "" : " " + u;
    rows.push_back({e.name, e.sense + " " + num(k * e.bound) + unit, short_num(k * e.worst_value) + unit, e.worst_where,
                    e.satisfied ? "yes" : "NO", short_num(k * e.check_worst_value) + unit, e.check_where,
                    std::to_string(e.check_violations) + "/" + std::to_string(c.check_points)});
  }
  t += "  certificate (" + std::to_string(c.search_evaluations) + " search evaluations; dense check: " +
       std::to_string(c.check_points) + " random points, violation = g > " + num(ds.robust.check_slack) + ")\n";
  t += indent_table(rows);
  t += "  verdict     " + std::string(s.ok() ? "certified: every constraint holds over the whole set"
                                             : "NOT certified: a constraint fails somewhere in the set") + "\n";
  if (!s.nominal.x.empty()) {
    const bool freq = pipeline::objective_unit(s.nominal.objective_name) == "rad/s";
    const std::string& on = s.nominal.objective_name;
    // As summary_text: peak:paper / peak:kv as Kv [1/s] unless the paper is reproduced.
    const bool kv = (on == "peak:paper" || on == "peak:kv") && ds.constraints.preset != "paper";
    const double w = on == "peak:paper" ? r.problem.peak.w_lo_rad_s : 1.0;
    const std::function<double(double)> ko = [&](double v) {
      return kv ? std::pow(10.0, v / 20.0) * w : freq ? shown.show(fq, v) : v;
    };
    const std::string ou = kv ? "1/s (Kv)" : freq ? shown.label(fq) : pipeline::objective_unit(on);
    std::string x;
    for (size_t i = 0; i < s.nominal.x.size(); ++i)
      x += (x.empty() ? "" : ", ") + s.nominal.variable_names[i] + " = " + short_num(s.nominal.x[i]);
    t += "  nominal     optimum at " + (s.set.nominal.values.empty() ? std::string("the configured joint")
                                                                       : design::to_string(s.set.nominal)) + ": " + x +
         ", " + s.nominal.objective_name + " = " + short_num(ko(s.nominal.objective)) + " " + ou + " (robust: " +
         short_num(ko(s.design.objective)) + " " + ou + "; robustness costs " +
         short_num(ko(s.nominal.objective) - ko(s.design.objective)) + " " + ou + ")\n";
    for (const auto& e : s.nominal_certificate.entries) {
      const bool crossover = e.name == "crossover_min_rad_s" || e.name == "crossover_max_rad_s";
      const double k = crossover ? shown.show(fq, 1.0) : 1.0;
      const std::string u = constraint_unit(e.name, crossover, shown.label(fq));
      const std::string unit = u == "-" ? "" : " " + u;
      t += "              its worst " + e.name + " = " + short_num(k * e.worst_value) + unit + " (bound " +
           num(k * e.bound) + unit + ", " + (e.satisfied ? "holds" : "FAILS") + ") at " + e.worst_where + "\n";
    }
  }
  return t;
}

}  // namespace jointdyn::cli
