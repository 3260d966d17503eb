// jointdyn/design/design_problem.cpp: one model evaluation = exact margins (roots, ~us) plus the
// objective and the constraints in NLopt's g(x) <= 0 form.
#include "design/design_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/closed_loop.hpp"
#include "core/format.hpp"
#include "core/polynomial.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::design {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool is_peak(ObjectiveKind k) {
  return k == ObjectiveKind::PeakPaper || k == ObjectiveKind::PeakKv || k == ObjectiveKind::PeakBand;
}

analysis::PeakOptions peak_options(const DesignProblem& p) {
  analysis::PeakOptions o = p.peak;
  if (p.objective == ObjectiveKind::PeakPaper) o.definition = analysis::PeakDefinition::Paper;
  if (p.objective == ObjectiveKind::PeakKv) o.definition = analysis::PeakDefinition::Kv;
  if (p.objective == ObjectiveKind::PeakBand) o.definition = analysis::PeakDefinition::Band;
  return o;
}

// Largest real part of the closed-loop poles (unity negative feedback), Pade for a delay;
// *modulus = the largest pole modulus (the scale that makes g O(1)). A digital loop's poles z are
// read as their s-plane equivalents ln(z)/dt: real part ln|z|/dt [1/s], stable when < 0.
double closed_loop_abscissa(const model::TransferFunction& g, int pade_order, double* modulus) {
  if (g.discrete()) {
    double m = -std::numeric_limits<double>::infinity();
    *modulus = 0.0;
    for (const auto& z : roots(add(g.den, g.num))) {
      const std::complex<double> s = std::log(z) / g.dt_s;  // z = 0 gives -inf: deadbeat, stable
      m = std::max(m, s.real());
      if (std::isfinite(std::abs(s))) *modulus = std::max(*modulus, std::abs(s));
    }
    return m;
  }
  Poly cl;
  if (g.delay_s == 0.0) {
    cl = add(g.den, g.num);
  } else {
    const auto [pn, pd] = analysis::pade(g.delay_s, pade_order);
    cl = add(multiply(g.den, pd), multiply(g.num, pn));
  }
  double m = -std::numeric_limits<double>::infinity();
  *modulus = 0.0;
  for (const auto& r : roots(cl)) {
    m = std::max(m, r.real());
    *modulus = std::max(*modulus, std::abs(r));
  }
  return m;
}
}  // namespace

namespace {
//! The objectives' names, in the order `--help` lists them: the one table behind to_string,
//! objective_names and parse_objective.
struct ObjectiveName {
  ObjectiveKind kind;
  const char* name;
};
constexpr ObjectiveName kObjectiveNames[] = {{ObjectiveKind::PeakPaper, "peak:paper"},
                                             {ObjectiveKind::PeakKv, "peak:kv"},
                                             {ObjectiveKind::PeakBand, "peak:band"},
                                             {ObjectiveKind::Crossover, "crossover"},
                                             {ObjectiveKind::Bandwidth, "bandwidth"}};
}  // namespace

const char* to_string(ObjectiveKind k) {
  for (const auto& o : kObjectiveNames)
    if (o.kind == k) return o.name;
  return "?";
}

const std::vector<std::string>& objective_names() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& o : kObjectiveNames) v.push_back(o.name);
    return v;
  }();
  return k;
}

bool parse_objective(const std::string& s, ObjectiveKind* out) {
  for (const auto& o : kObjectiveNames)
    if (s == o.name) {
      *out = o.kind;
      return true;
    }
  return false;
}

const char* to_string(ConstraintKind k) {
  switch (k) {
    case ConstraintKind::MinGainMargin: return "gm_min_dB";
    case ConstraintKind::MinPhaseMargin: return "pm_min_deg";
    case ConstraintKind::PaperRule: return "paper_rule";
    case ConstraintKind::MinCrossover: return "crossover_min_rad_s";
    case ConstraintKind::MaxCrossover: return "crossover_max_rad_s";
    case ConstraintKind::ClosedLoopStable: return "closed_loop_stable";
    case ConstraintKind::MinPeak: return "peak_min_dB";
  }
  return "?";
}

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> k = {"paper", "classic"};
  return k;
}

bool build_constraints(const ConstraintSettings& s, std::vector<ConstraintSpec>* out, std::string* error) {
  const bool paper = s.preset == "paper";
  if (!paper && s.preset != "classic") {
    if (error) *error = "unknown preset '" + s.preset + "' (use paper or classic)";
    return false;
  }
  out->clear();
  auto pick = [](double given, double preset) { return std::isnan(given) ? preset : given; };
  const double gm = pick(s.min_gm_dB, paper ? kNaN : 6.0);
  const double pm = pick(s.min_pm_deg, paper ? kNaN : 45.0);
  const double peak = pick(s.min_peak_dB, paper ? 20.0 : kNaN);
  const bool rule = s.paper_rule < 0 ? paper : s.paper_rule == 1;
  const bool stable = s.closed_loop_stable < 0 ? !paper : s.closed_loop_stable == 1;
  if (rule) out->push_back({ConstraintKind::PaperRule, 0.0});
  if (!std::isnan(gm)) out->push_back({ConstraintKind::MinGainMargin, gm});
  if (!std::isnan(pm)) out->push_back({ConstraintKind::MinPhaseMargin, pm});
  if (stable) out->push_back({ConstraintKind::ClosedLoopStable, 0.0});
  if (!std::isnan(peak)) out->push_back({ConstraintKind::MinPeak, peak});
  const double lo = s.crossover_min_rad_s, hi = s.crossover_max_rad_s;
  if ((!std::isnan(lo) && !(lo > 0.0)) || (!std::isnan(hi) && !(hi > 0.0)) ||
      (!std::isnan(lo) && !std::isnan(hi) && !(hi > lo))) {
    if (error) *error = "crossover band must satisfy 0 < lo < hi [rad/s]";
    return false;
  }
  if (!std::isnan(lo)) out->push_back({ConstraintKind::MinCrossover, lo});
  if (!std::isnan(hi)) out->push_back({ConstraintKind::MaxCrossover, hi});
  for (const auto& c : *out)
    if (!std::isfinite(c.bound)) {
      if (error) *error = std::string("bound of '") + to_string(c.kind) + "' must be finite";
      return false;
    }
  return true;
}

// The design variables are the joint fields by short name (model::joint_fields()).
const std::vector<std::string>& design_param_names() { return model::joint_field_names(); }

bool set_design_param(model::JointParams* p, const std::string& name, double v) {
  const model::JointField* f = model::find_joint_field_by_name(name);
  if (!f) return false;
  model::set_field(p, *f, v);
  return true;
}

double get_design_param(const model::JointParams& p, const std::string& name) {
  const model::JointField* f = model::find_joint_field_by_name(name);
  return f ? model::effective_value(p, *f) : kNaN;
}

bool DesignProblem::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (variables.empty()) return fail("no decision variable (vary at least B or n)");
  for (size_t i = 0; i < variables.size(); ++i) {
    const Variable& v = variables[i];
    model::JointParams probe;
    if (!set_design_param(&probe, v.name, 1.0)) return fail("unknown decision variable '" + v.name + "'");
    const model::JointField* f = model::find_joint_field_by_name(v.name);
    if (!model::field_applies(joint, *f))
      return fail("decision variable '" + v.name + "' is a term the joint's controller (" +
                  model::to_string(joint.controller) + ") does not have: use a PD or PID controller (--controller " +
                  (f->member == &model::JointParams::integral_gain_V_per_rad_s ? "pid" : "pd") + ")");
    for (size_t k = 0; k < i; ++k)
      if (variables[k].name == v.name) return fail("decision variable '" + v.name + "' is given twice");
    if (v.discrete()) {
      for (double c : v.choices)
        if (!(c > 0.0) || !std::isfinite(c)) return fail("'" + v.name + "' choices must be finite and > 0");
    } else if (!(v.lo > 0.0) || !(v.hi >= v.lo) || !std::isfinite(v.hi)) {
      return fail("'" + v.name + "' bounds must satisfy 0 < lo <= hi < inf (the search is in log space)");
    }
  }
  for (const auto& sc : scenarios)
    for (const auto& [name, v] : sc.values) {
      model::JointParams probe;
      if (!set_design_param(&probe, name, 1.0)) return fail("unknown scenario parameter '" + name + "'");
      if (!model::field_applies(joint, *model::find_joint_field_by_name(name)))
        return fail("scenario parameter '" + name + "' is a gain the joint's controller (" +
                    model::to_string(joint.controller) + ") does not have");
      if (!std::isfinite(v) || v < 0.0) return fail("scenario value of '" + name + "' must be finite and >= 0");
    }
  std::string e;
  if (!margins.IsValid(&e)) return fail(e);
  if (!peak.IsValid(&e) && (objective == ObjectiveKind::PeakPaper || objective == ObjectiveKind::PeakBand))
    return fail(e);
  return true;
}

model::JointParams apply(const DesignProblem& p, const std::vector<double>& x) {
  model::JointParams j = p.joint;
  for (size_t i = 0; i < p.variables.size() && i < x.size(); ++i) set_design_param(&j, p.variables[i].name, x[i]);
  return j;
}

std::string to_string(const Scenario& s) {
  std::string t;
  for (const auto& [name, v] : s.values) {
    t += (t.empty() ? "" : ", ") + name + " = " + core::format_g(v, 6);
  }
  return t;
}

namespace {
Evaluation evaluate_joint(const DesignProblem& p, const model::JointParams& j, const std::vector<double>& x);

// The worst case over the scenarios: per constraint the largest g, objective the smallest.
Evaluation worst_case(const DesignProblem& p, const std::vector<double>& x) {
  Evaluation w;
  for (size_t k = 0; k < p.scenarios.size(); ++k) {
    Evaluation e = evaluate_at(p, x, p.scenarios[k]);
    const int ik = static_cast<int>(k);
    if (k == 0) {
      w = e;
      for (auto& c : w.constraints) c.scenario = 0;
    } else {
      if (e.objective_internal < w.objective_internal) {
        w.objective_internal = e.objective_internal;
        w.objective = e.objective;
        w.peak_dB = e.peak_dB;
        w.bandwidth_rad_s = e.bandwidth_rad_s;
      }
      for (size_t i = 0; i < e.constraints.size(); ++i)
        if (e.constraints[i].g > w.constraints[i].g) {
          w.constraints[i] = e.constraints[i];
          w.constraints[i].scenario = ik;
          if (i == 0) w.margins = e.margins;
        }
      w.max_violation = std::max(w.max_violation, e.max_violation);
      w.feasible = w.feasible && e.feasible;
    }
    w.scenario_objectives.push_back(e.objective_internal);
  }
  w.x = x;
  return w;
}
}  // namespace

Evaluation evaluate_at(const DesignProblem& p, const std::vector<double>& x, const Scenario& s) {
  model::JointParams j = apply(p, x);
  for (const auto& [name, v] : s.values) set_design_param(&j, name, v);
  return evaluate_joint(p, j, x);
}

Evaluation evaluate(const DesignProblem& p, const std::vector<double>& x) {
  if (!p.scenarios.empty()) return worst_case(p, x);
  return evaluate_joint(p, apply(p, x), x);
}

namespace {
Evaluation evaluate_joint(const DesignProblem& p, const model::JointParams& j, const std::vector<double>& x) {
  Evaluation e;
  e.x = x;
  const model::TransferFunction g = analysis::open_loop({j, p.loop});
  e.margins = analysis::stability_margins(g, p.margins);
  const analysis::Margins& m = e.margins;

  bool need_peak = is_peak(p.objective);
  bool need_abscissa = false;
  for (const auto& c : p.constraints) {
    need_peak = need_peak || c.kind == ConstraintKind::MinPeak;
    need_abscissa = need_abscissa || c.kind == ConstraintKind::ClosedLoopStable;
  }
  if (need_peak) e.peak_dB = analysis::peak_gain(g, peak_options(p)).value_dB;

  // Objective (maximised). Crossover and bandwidth are maximised as log10(w); when the
  // quantity does not exist the point gets a finite, very poor value.
  switch (p.objective) {
    case ObjectiveKind::PeakPaper:
    case ObjectiveKind::PeakKv:
    case ObjectiveKind::PeakBand: e.objective = e.peak_dB; e.objective_internal = e.peak_dB; break;
    case ObjectiveKind::Crossover:
      e.objective = m.wp_rad_s;
      e.objective_internal = (m.wp_rad_s > 0.0 && std::isfinite(m.wp_rad_s)) ? std::log10(m.wp_rad_s) : -1e3;
      break;
    case ObjectiveKind::Bandwidth:
      e.bandwidth_rad_s = analysis::closed_loop_figures(g).bandwidth_rad_s;
      e.objective = e.bandwidth_rad_s;
      e.objective_internal =
          (e.bandwidth_rad_s > 0.0 && std::isfinite(e.bandwidth_rad_s)) ? std::log10(e.bandwidth_rad_s) : -1e3;
      break;
  }
  if (!std::isfinite(e.objective_internal)) e.objective_internal = -1e3;

  const bool wp_ok = std::isfinite(m.wp_rad_s) && m.wp_rad_s > 0.0;
  e.feasible = true;
  for (const auto& c : p.constraints) {
    ConstraintValue v;
    v.name = to_string(c.kind);
    v.bound = c.bound;
    bool strict = false;
    switch (c.kind) {
      case ConstraintKind::MinGainMargin:
        v.sense = ">=";
        v.value = m.gm_dB;
        v.exists = std::isfinite(m.gm_dB);
        v.g = c.bound - m.gm_dB;
        break;
      case ConstraintKind::MinPhaseMargin:
        v.sense = ">=";
        v.value = m.pm_deg;
        v.exists = std::isfinite(m.pm_deg);
        v.g = c.bound - m.pm_deg;
        break;
      case ConstraintKind::PaperRule:
        v.sense = ">";
        strict = true;
        v.value = m.pm_deg - m.gm_dB;
        v.exists = std::isfinite(m.pm_deg) && std::isfinite(m.gm_dB);
        v.g = c.bound - v.value;
        break;
      case ConstraintKind::MinCrossover:
        v.sense = ">=";
        v.value = m.wp_rad_s;
        v.exists = wp_ok;
        if (wp_ok) v.g = std::log10(c.bound) - std::log10(m.wp_rad_s);
        break;
      case ConstraintKind::MaxCrossover:
        v.sense = "<=";
        v.value = m.wp_rad_s;
        v.exists = wp_ok;
        if (wp_ok) v.g = std::log10(m.wp_rad_s) - std::log10(c.bound);
        break;
      case ConstraintKind::ClosedLoopStable: {
        v.sense = "<";
        strict = true;
        double scale = 0.0;
        v.value = need_abscissa ? closed_loop_abscissa(g, p.margins.pade_order, &scale) : kNaN;
        v.exists = std::isfinite(v.value);
        // Scaled by the largest closed-loop pole modulus so g is O(1) (a damping-ratio-like number).
        v.g = (v.value - c.bound) / std::max(scale, 1e-12);
        break;
      }
      case ConstraintKind::MinPeak:
        v.sense = ">=";
        v.value = e.peak_dB;
        v.exists = std::isfinite(e.peak_dB);
        v.g = c.bound - e.peak_dB;
        break;
    }
    if (!v.exists || !std::isfinite(v.g)) v.g = kMissing;
    const double viol = (strict && v.g >= 0.0) ? std::max(v.g, 1e-300) : std::max(v.g, 0.0);
    e.max_violation = std::max(e.max_violation, viol);
    if (viol > 0.0) e.feasible = false;
    e.constraints.push_back(v);
  }
  return e;
}
}  // namespace

}  // namespace jointdyn::design
