// jointdyn/design/design_problem.hpp: what a design search is asked (decision variables with
// bounds, a named objective, named inequality constraints) and one model evaluation of it.
// Pure math: no files, no stdout, no NLopt here (that lives in nlopt_backend.cpp).
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "analysis/loop_spec.hpp"
#include "analysis/margins.hpp"
#include "analysis/peak_gain.hpp"
#include "model/joint.hpp"
#include "model/transfer_function.hpp"

namespace jointdyn::design {

//! What is maximised. Peak gains are in dB, frequencies in rad/s (optimised as log10 w).
enum class ObjectiveKind {
  PeakPaper,  //!< "peak:paper": 20 log10 |G(j w_lo)| (monotone in Kv = Kt / (B R + n Ke Kt))
  PeakKv,     //!< "peak:kv": 20 log10 Kv
  PeakBand,   //!< "peak:band": max over [w_lo, w_hi] of 20 log10 |G(jw)|
  Crossover,  //!< "crossover": gain-crossover frequency wp [rad/s]
  Bandwidth,  //!< "bandwidth": closed-loop -3 dB bandwidth [rad/s]
};
const char* to_string(ObjectiveKind k);
//! "peak:paper" | "peak:kv" | "peak:band" | "crossover" | "bandwidth"; false when unknown.
bool parse_objective(const std::string& name, ObjectiveKind* out);
const std::vector<std::string>& objective_names();

//! Each constraint is an NLopt inequality constraint g(x) <= 0 built from a named quantity.
enum class ConstraintKind {
  MinGainMargin,     //!< "gm_min_dB":   GM [dB] >= bound; GM must exist
  MinPhaseMargin,    //!< "pm_min_deg":  PM [deg] >= bound; PM must exist
  PaperRule,         //!< "paper_rule":  PM [deg] - GM [dB] > bound (0); both must exist. The paper's rule,
                     //!<                comparing degrees with decibels: not sound practice.
  MinCrossover,      //!< "crossover_min_rad_s": wp >= bound
  MaxCrossover,      //!< "crossover_max_rad_s": wp <= bound
  ClosedLoopStable,  //!< "closed_loop_stable": max Re(closed-loop pole) [rad/s] < bound (0)
  MinPeak,           //!< "peak_min_dB": the objective's peak gain [dB] >= bound (the paper's "peak gain >> 0")
};
const char* to_string(ConstraintKind k);

struct ConstraintSpec {
  ConstraintKind kind = ConstraintKind::MinGainMargin;
  double bound = 0.0;  //!< in the quantity's unit (dB, deg, rad/s)
};

//! Presets and overrides. paper: both margins exist and PM [deg] > GM [dB], peak gain >= 20 dB
//! (the paper's section 3.3 rule, which compares degrees with decibels: documented as the
//! paper's rule, not sound practice). classic: GM >= 6 dB, PM >= 45 deg, closed loop stable.
struct ConstraintSettings {
  std::string preset = "classic";  //!< "paper" or "classic"
  double min_gm_dB = std::numeric_limits<double>::quiet_NaN();    //!< NaN: the preset's (classic 6, paper none)
  double min_pm_deg = std::numeric_limits<double>::quiet_NaN();   //!< NaN: the preset's (classic 45, paper none)
  double min_peak_dB = std::numeric_limits<double>::quiet_NaN();  //!< NaN: the preset's (paper 20, classic none)
  int paper_rule = -1;           //!< -1: the preset's (paper on), 0 off, 1 on
  int closed_loop_stable = -1;   //!< -1: the preset's (classic on), 0 off, 1 on
  double crossover_min_rad_s = std::numeric_limits<double>::quiet_NaN();  //!< NaN: none
  double crossover_max_rad_s = std::numeric_limits<double>::quiet_NaN();  //!< NaN: none
};
const std::vector<std::string>& preset_names();
//! The constraint list; false (with a message) for an unknown preset or contradictory bounds.
bool build_constraints(const ConstraintSettings& s, std::vector<ConstraintSpec>* out, std::string* error);

//! A decision variable, optimised in log10 space over [lo, hi] (lo > 0), or restricted to a
//! list of available values (choices, e.g. the gear ratios on offer).
struct Variable {
  std::string name;  //!< a short name of model::joint_fields(): J, Jm, Jl, B, Bm, Bl, R, L, Kt, Ke, n, Kp, Kd, Ki, Tf
  double lo = 0.0;
  double hi = 0.0;
  std::vector<double> choices;  //!< non-empty: only these values (lo/hi are then their min/max)
  bool discrete() const { return !choices.empty(); }
};

//! Set a joint parameter by its short name in model::joint_fields() (B = total link-side damping,
//! n = gear ratio, ...). False when the name is unknown (YAML keys are not design variables).
bool set_design_param(model::JointParams* p, const std::string& name, double value);
//! The current value of a parameter (B and J as the lumped link-side totals); NaN when unknown.
double get_design_param(const model::JointParams& p, const std::string& name);
//! model::joint_field_names().
const std::vector<std::string>& design_param_names();

//! One point of an uncertainty set (robust design): joint parameters by short name
//! (model::joint_fields()), set after the design variables, e.g. {{"Jl", 0.35}} for one arm pose.
struct Scenario {
  std::vector<std::pair<std::string, double>> values;
};
//! "Jl = 0.35, R = 2.4" (no text for the empty, nominal scenario).
std::string to_string(const Scenario& s);

struct DesignProblem {
  std::string name = "joint";   //!< printed with the result
  model::JointParams joint;     //!< the starting design; variables overwrite its fields
  std::vector<Variable> variables;
  ObjectiveKind objective = ObjectiveKind::PeakPaper;
  analysis::PeakOptions peak;        //!< w_lo / w_hi for peak:paper and peak:band (definition is set from objective)
  analysis::MarginOptions margins;   //!< band and Pade order
  std::vector<ConstraintSpec> constraints;
  //! How the loop around the joint is closed (output, dead time, sampling): at a point x the loop
  //! analysed is analysis::LoopSpec{apply(*this, x), loop}, its open loop analysis::open_loop().
  analysis::LoopSettings loop;
  //! Robust design (design/robust.hpp): when non-empty, every constraint is its worst value
  //! over these points (max of g) and the objective its worst (min); empty: the joint as it is.
  std::vector<Scenario> scenarios;
  bool IsValid(std::string* error) const;
};

//! A constraint's state at one point: raw value in its unit, the bound, and g <= 0 form.
struct ConstraintValue {
  std::string name;
  double value = std::numeric_limits<double>::quiet_NaN();  //!< the quantity (NaN/inf when it does not exist)
  double bound = 0.0;
  std::string sense;  //!< ">=", "<=", ">" or "<"
  double g = 0.0;     //!< NLopt form: feasible when g <= 0 (g < 0 for strict senses)
  bool exists = true; //!< false when the quantity is undefined there (no crossover): g = kMissing
  int scenario = -1;  //!< robust: index into DesignProblem::scenarios where g is worst; -1 without scenarios
};

//! g for a quantity that does not exist at x (a margin with no crossing): a violation of fixed
//! size, so the constraint stays a plain inequality (no penalty is added to the objective).
constexpr double kMissing = 1e3;

struct Evaluation {
  std::vector<double> x;  //!< variable values (not logs), in problem order
  double objective = std::numeric_limits<double>::quiet_NaN();  //!< dB or rad/s
  double objective_internal = std::numeric_limits<double>::quiet_NaN();  //!< maximised: dB or log10(rad/s)
  std::vector<ConstraintValue> constraints;
  double max_violation = 0.0;  //!< max over constraints of max(g, 0); strict ones count g == 0
  bool feasible = false;
  analysis::Margins margins;
  double peak_dB = std::numeric_limits<double>::quiet_NaN();
  double bandwidth_rad_s = std::numeric_limits<double>::quiet_NaN();
  //! Robust: objective_internal at each scenario (the epigraph stage constrains t <= each).
  std::vector<double> scenario_objectives;
};

//! The joint with x applied.
model::JointParams apply(const DesignProblem& p, const std::vector<double>& x);
//! One model evaluation: objective and every constraint at x (values, not logs); with
//! scenarios, the worst of each over them (margins reported at the worst constraint's scenario).
Evaluation evaluate(const DesignProblem& p, const std::vector<double>& x);
//! One evaluation at x with scenario s applied (p.scenarios ignored).
Evaluation evaluate_at(const DesignProblem& p, const std::vector<double>& x, const Scenario& s);

}  // namespace jointdyn::design
