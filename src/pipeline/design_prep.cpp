// jointdyn/pipeline/design_prep.cpp: config + settings (+ a fit's gear split) -> the design inputs,
// and the nominal or robust run over them.
#include "pipeline/design_prep.hpp"

#include <cmath>

#include "analysis/arm_simulation.hpp"
#include "core/error.hpp"
#include "design/optimize.hpp"
#include "io/config/arm_config.hpp"
#include "io/text/text.hpp"
#include "model/joint_fields.hpp"
#include "pipeline/arm_margins.hpp"
#include "pipeline/design_json.hpp"
#include "pipeline/design_prep_variables.hpp"
#include "pipeline/design_task_run.hpp"

namespace jointdyn::pipeline {
using io::format_number;

std::string GearFromFit::text() const {
  std::string t = "  gear from fit: J = " + format_number(J, 6) + " kg m^2 fitted at n = " + format_number(n0, 6) +
                  ", Jm = " + format_number(Jm, 6) + " (--set): Jl = n (J - n Jm) = " + format_number(Jl, 6) +
                  " kg m^2, so J(n) = n Jm + Jl/n; ";
  t += B_designed && std::isnan(Bm) ? "B is designed (the fitted " + format_number(B, 6) + " N m s/rad is the start)\n"
       : std::isnan(Bm) ? "B kept as the fitted link-side total " + format_number(B, 6) +
                            " N m s/rad at every n (--set Bm= splits it)\n"
                      : "Bm = " + format_number(Bm, 6) + ": Bl = n (B - n Bm) = " + format_number(Bl, 6) +
                            " N m s/rad, so B(n) = n Bm + Bl/n\n";
  return t;
}

io::Json GearFromFit::json() const {
  return {{"n_fit", n0}, {"J_fit", io::json_number(J)}, {"Jm", io::json_number(Jm)}, {"Jl", io::json_number(Jl)},
          {"B_fit", io::json_number(B)}, {"Bm", io::json_number(Bm)}, {"Bl", io::json_number(Bl)}};
}

namespace {

std::string num(double v) { return io::format_double(v); }

// InputError at flag unless word is one of names: "unknown preset 'papr' (did you mean 'paper'?); use ...".
void refuse_unknown(const std::string& word, const std::vector<std::string>& names, const std::string& flag,
                    const std::string& what) {
  for (const auto& n : names)
    if (n == word) return;
  const std::string hint = io::closest_match(word, names);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError(flag, "unknown " + what + " '" + word + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                             "; use one of " + list);
}

//! --set Jm= / Bm= given with --model (NaN: not given).
struct MotorParts {
  double Jm = std::numeric_limits<double>::quiet_NaN();
  double Bm = std::numeric_limits<double>::quiet_NaN();
  std::string Jm_text, Bm_text;
};

std::vector<std::string> take_motor_parts(const std::vector<std::string>& set, MotorParts* m) {
  std::vector<std::string> rest;
  for (const auto& kv : set) {
    const auto eq = kv.find('=');
    const model::JointField* f = model::find_joint_field(io::trim(kv.substr(0, eq == std::string::npos ? 0 : eq)));
    double v = 0.0;
    const bool jm = f && std::string(f->name) == "Jm", bm = f && std::string(f->name) == "Bm";
    if ((jm || bm) && io::parse_double(kv.substr(eq + 1), &v)) {
      if (!(v >= 0.0) || !std::isfinite(v) || (jm && !(v > 0.0)))
        throw InputError("--set " + kv, std::string("'") + f->name + "' should be a finite number " + (jm ? "> 0" : ">= 0"));
      (jm ? m->Jm : m->Bm) = v;
      (jm ? m->Jm_text : m->Bm_text) = kv;
    } else {
      rest.push_back(kv);
    }
  }
  return rest;
}

// The varied n of ds (nullptr: n fixed).
design::Variable* varied_n(io::DesignSettings* ds) {
  for (auto& v : ds->variables)
    if (v.name == "n" && (v.discrete() ? v.choices.size() > 1 : v.hi > v.lo)) return &v;
  return nullptr;
}

bool n_is_varied(const io::DesignSettings& ds) {
  io::DesignSettings copy = ds;
  return varied_n(&copy) != nullptr;
}

// A design on a fit needs every parameter it does not vary; those the data did not determine
// make the answer depend on arbitrary values: exit 2 and name them.
void refuse_undetermined(const std::optional<io::FitResultInfo>& fit, const io::DesignSettings& ds,
                         const std::vector<std::string>& set, const std::string& path) {
  if (!fit || fit->undetermined.empty()) return;
  std::string missing;
  for (const auto& u : fit->undetermined) {
    bool given = false;
    for (const auto& v : ds.variables) given = given || v.name == u;
    for (const auto& kv : set) {
      const model::JointField* f = model::find_joint_field(io::trim(kv.substr(0, kv.find('='))));
      given = given || (f && f->name == u);
    }
    if (!given) missing += (missing.empty() ? "" : ", ") + u;
  }
  if (missing.empty()) return;
  throw InputError(fit->undetermined_where.empty() ? path : fit->undetermined_where,
                   "this design needs " + missing + " individually, which the fit could not determine (" + path +
                       " fit.undetermined): its values are one of many that fit the data equally well, so a design "
                       "on them would be arbitrary. margins, bode and sweep of " + path +
                       " still work (they need only the determined combinations b0, a1, a0). Give datasheet "
                       "values with --set NAME=VALUE, or fit data that determine them (e.g. with a current channel)");
}

// Varying n on a fit: the fit knows J = n0 Jm + Jl/n0 only at its own n0; split it with Jm.
std::optional<GearFromFit> gear_from_fit(const std::string& path, const MotorParts& m, const io::DesignSettings& ds,
                                         io::ModelConfig* cfg) {
  const bool varied = n_is_varied(ds);
  if (!varied) {
    if (!m.Jm_text.empty() || !m.Bm_text.empty())
      throw InputError("--set " + (m.Jm_text.empty() ? m.Bm_text : m.Jm_text),
                       "the motor part of " + path + "'s fitted totals has no effect unless the gear ratio is varied "
                       "(--vary n=LO:HI or n=V1,V2,...)");
    return std::nullopt;
  }
  model::JointParams& j = cfg->joints.at(0);
  if (std::isnan(m.Jm))
    throw InputError(path, "--vary n on a fitted model needs the motor inertia Jm: the fit knows only the lumped J = "
                           "n Jm + Jl/n = " + io::format_number(model::lump(j).J, 6) + " kg m^2 at its gear ratio n = " +
                           io::format_number(j.gear_ratio, 6) + ", so without Jm a new n would change only the "
                           "back-EMF term. Give it from the motor's datasheet: --set Jm=KG_M2 (rotor + gear, motor "
                           "side); --set Bm=NMS_PER_RAD splits the damping the same way");
  GearFromFit g;
  const model::Lumped<double> l = model::lump(j);
  g.n0 = j.gear_ratio;
  g.J = l.J;
  g.B = l.B;
  g.Jm = m.Jm;
  g.Bm = m.Bm;
  for (const auto& v : ds.variables) g.B_designed = g.B_designed || v.name == "B";
  std::string why;
  model::JointParams split;
  if (!model::split_at_gear(j, m.Jm, m.Bm, &split, &why)) throw InputError("--set " + m.Jm_text, why);
  g.Jl = split.link_inertia_kg_m2;
  g.Bl = std::isnan(m.Bm) ? std::numeric_limits<double>::quiet_NaN() : split.link_damping_Nms_per_rad;
  j = split;
  cfg->sources.set("joint.link_inertia_kg_m2", io::format_double(g.Jl), "derived: Jl = n (J - n Jm) from --set Jm");
  return g;
}

// A rigid-body arm config (arm.dh / arm.urdf, read by `jointdyn arm`): its motors as the joints,
// Jl at the nominal pose, and each joint's link inertia over the workspace for --robust workspace.
io::ModelConfig load_rigid_arm(const std::string& config, const std::vector<std::string>& set,
                               const std::string& controller, std::optional<std::vector<JointWorkspace>>* ws,
                               std::optional<io::ArmConfig>* arm_out) {
  if (!controller.empty())
    throw InputError("--controller " + controller, "--controller is not applied to a rigid-body arm config (" +
                                                       config + "); give its arm.controller key instead");
  io::ArmConfig arm = load_arm_with_overrides(config, set);  // as margins, arm and report read it
  *ws = rigid_arm_workspaces(arm.arm);
  io::ModelConfig cfg = rigid_arm_model_config(arm, **ws);
  cfg.warnings.insert(cfg.warnings.begin(), arm.warnings.begin(), arm.warnings.end());  // the URDF's, as margins says
  *arm_out = std::move(arm);
  return cfg;
}

bool has_task(const DesignInputs& in) { return !in.drive.task.moves.empty() || !in.drive.task.trajectory.empty(); }

// One joint's n search inside its drive's gear interval for the task (issue 22 item 5).
struct GearSearch {
  std::string joint;      // the joint's name
  GearBoxEnds ends;       // the drive's limits at the narrowed box's ends
  io::DesignSettings ds;  // the settings with n narrowed to the interval (or fixed at the closest n)
  io::Json json;          // the drive block's "n_searched"
  std::string line;       // the table's line
  std::string error;      // the interval misses the box: the conflict, by how much, the closest n
};

std::string g4(double v) { return io::format_number(v, 4); }

std::string range_text(double lo, double hi) { return "[" + g4(lo) + ", " + g4(hi) + "]"; }

// The distance in log n from n to [lo, hi] (0 inside).
double log_distance(double n, double lo, double hi) { return n < lo ? std::log(lo / n) : n > hi ? std::log(n / hi) : 0.0; }

// The choice of v nearest [lo, hi] in log n.
double nearest_choice(const design::Variable& v, double lo, double hi) {
  double best = v.choices.front();
  for (double c : v.choices)
    if (log_distance(c, lo, hi) < log_distance(best, lo, hi)) best = c;
  return best;
}

// Per joint of idx: the gear interval of its drive for the task over the --vary n box, and the
// settings that search n only inside it.
std::vector<GearSearch> gear_searches(const DesignInputs& in, const std::vector<size_t>& idx) {
  io::DesignSettings base = in.ds;
  const design::Variable box = *varied_n(&base);
  DriveDesignRequest req = in.drive;
  req.search.n_lo = box.lo;  // a list's lo / hi are its min / max
  req.search.n_hi = box.hi;
  const DriveDesignResult r = drive_gear_intervals(*in.arm, req);
  const std::string box_text = "the --vary n " + std::string(box.discrete() ? "values in " : "box ") + range_text(box.lo, box.hi);
  std::vector<GearSearch> out;
  for (size_t j : idx) {
    const JointDriveDesign& d = r.joints.at(j);
    const design::GearInterval& g = d.interval;
    GearSearch s;
    s.joint = in.cfg.joints.at(j).name;
    s.ds = base;
    design::Variable& v = *varied_n(&s.ds);
    const auto end = [](const std::string& b) { return b == "search range" ? std::string("the --vary n box") : b; };
    if (!g.checked) {
      s.line = "  n of " + s.joint + " searched in " + box_text + " (no drive limit given: unchecked)\n";
      s.json = {{"lo", box.lo}, {"hi", box.hi}, {"vary_lo", box.lo}, {"vary_hi", box.hi}, {"checked", false}};
      out.push_back(std::move(s));
      continue;
    }
    double lo = g.n_min, hi = g.n_max;
    std::string why;
    if (g.feasible && v.discrete()) {
      std::vector<double> inside;
      for (double c : v.choices)
        if (c >= g.n_min && c <= g.n_max) inside.push_back(c);
      if (inside.empty()) {
        const double c = nearest_choice(v, g.n_min, g.n_max);
        why = "none of " + box_text + " lies in the drive's range " + range_text(g.n_min, g.n_max) + " (" + g.binding_min +
              " sets the lower end, " + g.binding_max + " the upper); the nearest, " + g4(c) + ", is " +
              g4(100.0 * std::expm1(log_distance(c, g.n_min, g.n_max))) + " % " + (c < g.n_min ? "below" : "above") + " it";
      } else {
        v.choices = inside;
      }
    } else if (g.feasible) {
      v.lo = g.n_min;
      v.hi = g.n_max;
      const auto limit = [](const std::string& b) { return b == "search range" ? std::string() : b; };
      s.ends = {s.joint, limit(g.binding_min), limit(g.binding_max)};
    } else {
      why = "no gear ratio in " + box_text + " meets every limit of its drive for the task: " + g.message;
    }
    if (why.empty()) {
      if (v.discrete()) lo = v.choices.front(), hi = v.choices.back();
      s.line = "  n of " + s.joint + " searched in " + range_text(lo, hi) + ": its drive's gear range for the task within " +
               box_text + " (" + end(g.binding_min) + " sets the lower end, " + end(g.binding_max) + " the upper)\n";
    } else {
      // The closest design: n fixed where the limits are least violated (the box's end nearest the range).
      const double n = !v.discrete() ? g.closest_n : g.feasible ? nearest_choice(v, g.n_min, g.n_max)
                                                                : nearest_choice(v, g.closest_n, g.closest_n);
      v.lo = v.hi = n;
      if (v.discrete()) v.choices = {n};
      lo = hi = n;
      s.error = "joint " + s.joint + ": " + why + "; designed at the closest n = " + g4(n) + " (not certified)";
      s.line = "  n of " + s.joint + " fixed at " + g4(n) + ": " + why + "\n";
    }
    s.json = {{"lo", lo}, {"hi", hi}, {"vary_lo", box.lo}, {"vary_hi", box.hi}, {"checked", true},
              {"inside", s.error.empty()}};
    out.push_back(std::move(s));
  }
  return out;
}

// Design the joint named joint ("" = all) with ds, appended to *o and *joints.
void design_with(const DesignInputs& in, const io::DesignSettings& ds, const std::string& joint, const DesignNoteFn& note,
                 DesignOutcome* o, io::Json* joints) {
  if (ds.is_robust()) {
    // Robust: every constraint over the set; all_ok only when each joint is certified.
    for (auto& r : robust_design_joints(ds, in.cfg, joint, in.fit, in.workspaces ? &*in.workspaces : nullptr)) {
      joints->push_back(robust_json(r, ds));
      o->all_ok = o->all_ok && r.summary.ok();
      if (!r.summary.ok() && note)
        note("joint " + r.problem.name + ": " +
             (r.summary.design.ok() ? "not certified over the set" : r.summary.design.message));
      o->run.joints.push_back({r.joint_index, r.problem, r.summary.design});
      o->robust.push_back(std::move(r));
    }
  } else {
    DesignRun run = design_joints(ds, in.cfg, joint, note);
    o->all_ok = o->all_ok && run.all_ok();
    for (auto& r : run.joints) {
      joints->push_back(design_json(r, ds));
      o->run.joints.push_back(std::move(r));
    }
  }
}

bool is_peak_objective(const std::string& o) { return o == "peak:paper" || o == "peak:kv"; }

// What the design cannot see, as warnings (check_design_inputs).
void add_design_warnings(DesignInputs* in) {
  io::ModelConfig& cfg = in->cfg;
  const io::DesignSettings& ds = in->ds;
  bool ki_free = false;
  for (const auto& v : ds.variables) ki_free = ki_free || v.name == "Ki";
  std::string pid;
  for (const auto& j : cfg.joints)
    if ((in->joint.empty() || j.name == in->joint) && j.controller == model::ControllerKind::PID &&
        (ki_free || j.integral_gain_V_per_rad_s > 0.0))
      pid += (pid.empty() ? "" : ", ") + j.name;
  if (!pid.empty() && is_peak_objective(ds.objective))
    cfg.warnings.push_back("the objective " + ds.objective + " ranks by the velocity constant Kv, but the PID's "
                           "integrator (joint " + pid + ") makes the loop type 2: Kv = inf at every design point, so "
                           "the objective cannot rank them and the optimum is arbitrary; use --objective crossover "
                           "(or bandwidth)");
  if (!in->arm || in->arm->arm.gravity_m_s2.norm() == 0.0) return;
  bool any_drive = false;
  for (const auto& d : in->arm->drives) any_drive = any_drive || d.any();
  if (!any_drive)
    cfg.warnings.push_back(in->arm->path + ": no joint has drive data (" + model::missing_drive_fields({}) +
                           "): the design is each joint's linear loop at the pose only; holding the links against "
                           "gravity and the drive's limits are unchecked (give the drive keys in arm.joints and a "
                           "task, --move or --trajectory, to check them)");
}

}  // namespace

const GearBoxEnds* DesignOutcome::ends_of(const std::string& joint) const {
  for (const auto& e : n_ends)
    if (e.joint == joint) return &e;
  return nullptr;
}

void apply_design_args(const DesignSettingsArgs& a, DesignInputs* in) {
  io::ModelConfig& cfg = in->cfg;
  io::DesignSettings& ds = in->ds;
  // CLI > YAML > defaults.
  if (!a.preset.empty()) {
    refuse_unknown(a.preset, design::preset_names(), "--preset", "preset");
    ds.constraints.preset = a.preset;
    cfg.sources.set("design.preset", a.preset, "cli (--preset)");
  }
  for (const auto& v : a.vary) io::apply_vary(v, &ds, &cfg.sources);
  if (!a.objective.empty()) {
    refuse_unknown(a.objective, design::objective_names(), "--objective", "objective");
    ds.objective = a.objective;
    cfg.sources.set("design.objective", a.objective, "cli (--objective)");
  }
  if (a.analysis.min_gm_dB > -1e299) ds.constraints.min_gm_dB = a.analysis.min_gm_dB;
  if (a.analysis.min_pm_deg > -1e299) ds.constraints.min_pm_deg = a.analysis.min_pm_deg;
  if (!std::isnan(a.min_peak_dB)) ds.constraints.min_peak_dB = a.min_peak_dB;
  if (!a.crossover_band.empty()) {
    analysis::MarginOptions band;
    parse_band(a.crossover_band, "--crossover-band", &band);
    if (!(band.band_lo_rad_s > 0.0) || !std::isfinite(band.band_hi_rad_s))
      throw InputError("--crossover-band " + a.crossover_band, "expected LO:HI with 0 < LO < HI < inf [rad/s]");
    ds.constraints.crossover_min_rad_s = band.band_lo_rad_s;
    ds.constraints.crossover_max_rad_s = band.band_hi_rad_s;
  }
  if (!a.global.empty() && !design::parse_global_algorithm(a.global, &ds.options.global))
    refuse_unknown(a.global, {"isres", "direct", "none"}, "--global", "global algorithm");
  if (!a.local.empty() && !design::parse_local_algorithm(a.local, &ds.options.local))
    refuse_unknown(a.local, {"cobyla", "slsqp", "none"}, "--local", "local algorithm");
  if (a.seed >= 0) ds.options.seed = static_cast<unsigned>(a.seed);
  if (a.global_evals >= 0) ds.options.global_max_evals = a.global_evals;
  if (a.local_evals >= 0) ds.options.local_max_evals = a.local_evals;
  if (a.verify_grid >= 0) ds.options.verify_grid = a.verify_grid;
  for (const auto& r : a.ranges) io::apply_range(r, &ds, &cfg.sources);
  if (!a.robust.empty()) io::apply_robust(a.robust, &ds, &cfg.sources);
  if (a.check_points >= 0) ds.robust.check_points = a.check_points;
}

void check_design_inputs(DesignInputs* in) {
  io::ModelConfig& cfg = in->cfg;
  const io::DesignSettings& ds = in->ds;
  for (size_t i = 0; i < ds.variables.size(); ++i) {
    const std::string& v = ds.variables[i].name;
    const std::string where = i < ds.variable_where.size() && ds.variable_where[i] != "cli (--vary)"
                                  ? ds.variable_where[i] + ": design.vary." + v
                                  : "--vary " + v;
    refuse_shadowed_component(where, v, cfg, in->joint);
  }
  for (const auto& r : ds.ranges) {
    refuse_shadowed_component("--range " + r.name, r.name, cfg, in->joint);
    const model::JointField* f = model::find_joint_field(r.name);
    if (ds.robust_workspace && f && f->member == &model::JointParams::link_inertia_kg_m2)
      throw InputError("--range " + r.name, "--robust workspace already gives each joint its link inertia over the "
                                            "workspace; a --range of Jl as well would replace it: give one of them");
  }
  {
    std::string err;
    if (!ds.options.IsValid(&err)) throw InputError("design options", err);
  }
  // Built once up front so bad settings fail before any output (exit 2).
  const design::DesignProblem probe = io::make_design_problem(ds, cfg, 0);
  cfg.sources.set("design.constraints", [&] {
    std::string t;
    for (const auto& c : probe.constraints)
      t += (t.empty() ? "" : ", ") + std::string(design::to_string(c.kind)) + " " + num(c.bound);
    return t;
  }(), "preset " + ds.constraints.preset + " + overrides");
  add_design_warnings(in);
}

DesignInputs design_inputs(const DesignSettingsArgs& a) {
  if (a.config.empty() && a.model.empty())
    throw InputError("", "design needs a CONFIG (e.g. configs/paper_joint1.yaml) or --model FIT.yaml");
  const std::string joints_from = a.model.empty() ? a.config : a.model;  // joints from the fitted model
  // On a fit (link-side totals), the motor parts Jm / Bm are not --set on the joint: they split it.
  MotorParts motor;
  const std::vector<std::string> set = a.model.empty() ? a.set : take_motor_parts(a.set, &motor);
  DesignInputs in;
  in.joint = a.joint;
  in.drive = a.drive;
  in.tracking_tolerance_pct = a.tracking_tolerance_pct;
  if (!a.drive.task.moves.empty() || !a.drive.task.trajectory.empty())
    if (a.model.empty() && !a.config.empty() && !io::is_rigid_body_arm_config(a.config))
      throw InputError("--move", "the drive check needs a rigid-body arm config (arm.urdf or arm.dh)");
  {  // checked here for every front end (the CLI's flags and Python's keywords)
    const double h = a.drive.search.voltage_headroom, tol = a.tracking_tolerance_pct;
    if (!(h >= 0.0 && h <= 0.99))
      throw InputError("--voltage-headroom", "expected the fraction of the supply kept for the loop in [0, 0.99], got " + num(h));
    if (!(tol > 0.0 && std::isfinite(tol)))
      throw InputError("--tracking-tolerance", "expected a number > 0 (% of the move), got " + num(tol));
    analysis::Feedforward ff;
    if (!a.drive.feedforward.empty() && !analysis::parse_feedforward(a.drive.feedforward, &ff))
      refuse_unknown(a.drive.feedforward, analysis::feedforward_names(), "--feedforward", "feed-forward");
  }
  in.source = a.model.empty() ? a.config : (a.config.empty() ? a.model : a.config + " + " + a.model);
  const bool rigid = a.model.empty() && !a.config.empty() && io::is_rigid_body_arm_config(a.config);
  in.cfg = rigid ? load_rigid_arm(a.config, set, a.controller, &in.workspaces, &in.arm)
                 : load_with_overrides(joints_from, set, a.controller);
  if (in.drive.feedforward.empty()) {  // the arm's own arm.feedforward (a designed arm's, design --out)
    in.drive.feedforward = in.arm ? in.arm->feedforward : "none";
  }
  if (!a.model.empty()) in.fit = io::load_fit_result_info(a.model);
  io::ModelConfig& cfg = in.cfg;
  const std::string settings_file = a.config.empty() ? a.model : a.config;
  if (!a.model.empty() && !a.config.empty()) {
    const io::ModelConfig base = io::load_model_config(a.config);
    cfg.analysis = base.analysis;  // analysis and design settings from CONFIG, joints from --model
    cfg.sources.set("joints", a.model, "cli (--model)");
  }
  apply_analysis_args(a.analysis, &cfg);
  apply_rate_args(a.rate, &cfg);
  in.ds = io::load_design_settings(settings_file, &cfg);
  apply_design_args(a, &in);
  if (!a.model.empty()) {
    refuse_undetermined(in.fit, in.ds, a.set, a.model);
    in.gear = gear_from_fit(a.model, motor, in.ds, &cfg);
  }
  check_design_inputs(&in);
  return in;
}

namespace {

// Certified means the margins hold over the workspace, not at the nominal pose only (issue 22 item
// 6): each designed joint's worst GM and PM over its link-inertia range (pipeline/arm_margins, the
// figures of `jointdyn margins`), in the joint's JSON "workspace_margins"; a joint whose worst pose
// misses them is not certified, with the pose and the way out.
void check_workspace_margins(const DesignInputs& in, DesignOutcome* o, io::Json* joints, const DesignNoteFn& note) {
  io::ModelConfig designed = in.cfg;
  for (const auto& r : o->run.joints)
    if (!r.summary.x.empty()) designed.joints[r.joint_index] = r.summary.joint;
  for (const auto& r : o->run.joints) {
    if (r.summary.x.empty()) continue;  // no design: not certified already
    const std::string& name = designed.joints[r.joint_index].name;
    const auto m = workspace_margins(designed, *in.workspaces, name);
    if (m.empty()) continue;
    for (auto& j : *joints)
      if (j.value("name", "") == name) {
        j["workspace_margins"] = joint_workspace_margins_json(m[0], designed.analysis);
        if (!m[0].margins_met) j["certified"] = false;
      }
    if (m[0].margins_met) continue;
    const auto& a = designed.analysis;
    const PoseMargins& gm = m[0].worst_gm;
    const PoseMargins& pm = m[0].worst_pm;
    const bool gm_bad = !(gm.report.margins.gm_dB >= a.min_gm_dB) || !gm.report.margins.closed_loop_stable;
    const PoseMargins& at = gm_bad ? gm : pm;
    std::string q;
    for (size_t k = 0; k < at.q_rad.size(); ++k) q += (k ? ", " : "") + io::format_number(at.q_rad[k], 4);
    const std::string e = "joint " + name + ": the margins hold at the nominal pose but not over the workspace: " +
                          (gm_bad ? "worst GM " + io::format_number(gm.report.margins.gm_dB, 4) + " dB (min " +
                                        io::format_number(a.min_gm_dB, 4) + ")"
                                  : "worst PM " + io::format_number(pm.report.margins.pm_deg, 4) + " deg (min " +
                                        io::format_number(a.min_pm_deg, 4) + ")") +
                          " at q = [" + q + "] rad; design --robust workspace designs for every pose";
    o->drive_errors.push_back(e);
    o->certified = false;
    o->all_ok = false;
    if (note) note(e);
  }
}

}  // namespace

DesignOutcome run_design(const DesignInputs& in, const DesignNoteFn& note) {
  const io::ModelConfig& cfg = in.cfg;
  DesignOutcome o;
  o.all_ok = true;
  io::Json joints = io::Json::array();
  // With a task and n varied: each joint's n only inside its drive's gear interval.
  io::DesignSettings probe = in.ds;
  std::vector<GearSearch> searches;
  if (in.arm && has_task(in) && varied_n(&probe)) {
    std::vector<size_t> idx;
    if (!in.joint.empty()) idx.push_back(cfg.joint_index(in.joint));
    else
      for (size_t j = 0; j < cfg.joints.size(); ++j) idx.push_back(j);
    searches = gear_searches(in, idx);
  }
  if (searches.empty()) design_with(in, in.ds, in.joint, note, &o, &joints);
  for (const GearSearch& s : searches) {
    o.search_text += s.line;
    if (!s.ends.lower.empty() || !s.ends.upper.empty()) o.n_ends.push_back(s.ends);
    design_with(in, s.ds, s.joint, note, &o, &joints);
    if (!s.error.empty()) {
      o.all_ok = false;
      o.drive_errors.push_back(s.error);
      if (note) note(s.error);
    }
  }
  // With a task: each joint's drive check and the task simulated at the design (issue 22 items 5-6).
  if (in.workspaces && has_task(in)) {
    const io::ArmConfig arm = in.arm ? *in.arm : io::load_arm_config(cfg.path);
    o.warnings = task_out_of_range(arm, in.drive.task);
    const auto c = design_drive_certificate(arm, in.drive,
                                            in.tracking_tolerance_pct, cfg.analysis.sample_rate_hz, o.run, &joints,
                                            &o.drive_text);
    for (size_t i = 0; i < searches.size() && i < joints.size(); ++i) {
      joints[i]["drive"]["n_searched"] = searches[i].json;
      if (!searches[i].error.empty()) joints[i]["certified"] = false;
    }
    o.certified = c.certified && o.drive_errors.empty();
    o.task_run = c.run;
    o.drive_errors.insert(o.drive_errors.end(), c.errors.begin(), c.errors.end());
    o.all_ok = o.all_ok && c.certified;
    if (note)
      for (const auto& e : c.errors) note(e);
    if (!in.ds.robust_workspace) check_workspace_margins(in, &o, &joints, note);  // --robust workspace holds there already
  }
  const DesignFreeSet free_set = design_free_set(in);
  o.variables_text = free_set.text();
  o.json = io::Json{{"source", in.source}, {"units", "SI"}, {"free", free_set.free_json()},
                    {"fixed", free_set.fixed_json()}, {"joints", joints}};
  std::vector<std::string> warnings = cfg.warnings;  // what the command prints: the config's, the task's, the drive's
  warnings.insert(warnings.end(), o.warnings.begin(), o.warnings.end());
  warnings.insert(warnings.end(), o.drive_errors.begin(), o.drive_errors.end());
  o.json["warnings"] = warnings;
  if (o.certified) o.json["certified"] = *o.certified;
  if (in.gear) o.json["gear_from_fit"] = in.gear->json();
  return o;
}

}  // namespace jointdyn::pipeline
