// jointdyn/pipeline/arm_simulation.cpp: the request checked against the arm, both runs, their
// figures, and the JSON / text / CSV of `jointdyn arm --simulate` (its plot: pipeline/figures.hpp).
#include "pipeline/arm_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.hpp"
#include "io/text/text.hpp"
#include "model/arm_dynamics.hpp"
#include "model/drive.hpp"
#include "model/joint_fields.hpp"
#include "pipeline/arm.hpp"
#include "pipeline/arm_task.hpp"

namespace jointdyn::pipeline {
namespace {

std::vector<std::string> joint_names(const std::vector<analysis::JointServo>& drives) {
  std::vector<std::string> names;
  for (const auto& d : drives) names.push_back(d.motor.name);
  return names;
}

// "JOINT=VALUE" (or, with allow_bare, "VALUE" for every joint) -> (index or -1, value).
std::pair<long, double> joint_value(const std::vector<std::string>& names, const std::string& text,
                                    const std::string& flag, const char* unit, bool allow_bare) {
  const std::string arg = flag + " " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos && !allow_bare)
    throw InputError("", arg + ": expected JOINT=" + unit + " (e.g. " + flag + " " + names.front() + "=0.5)");
  double v = 0.0;
  const std::string number = eq == std::string::npos ? text : text.substr(eq + 1);
  if (!io::parse_double(number, &v) || !std::isfinite(v))
    throw InputError("", arg + ": '" + number + "' is not a finite number (" + unit + ")");
  if (eq == std::string::npos) return {-1, v};
  return {static_cast<long>(joint_index_in(names, io::trim(text.substr(0, eq)), arg)), v};
}

constexpr double kStepsPerSecond = 200000;  //!< the coupled run's step budget per simulated second

analysis::ArmSimulationOptions options_of(ArmSimulateRequest r) {
  if (std::isnan(r.sample_rate_hz)) r.sample_rate_hz = 0.0;  // not given, no config: continuous
  if (r.feedforward.empty()) r.feedforward = "none";
  analysis::ArmSimulationOptions o;
  o.duration_s = r.duration_s;
  o.sample_rate_hz = r.sample_rate_hz;
  const bool dt_given = !std::isnan(r.dt_s);
  o.output_dt_s = dt_given ? r.dt_s : 1e-3;
  o.gravity = r.gravity;
  // The integrator's budget: kStepsPerSecond steps per simulated second (at least one second's).
  // The stiffest runs here (the RE 40 trial's 0.28 ms electrical time constant at a 1 kHz loop) take
  // about 15 000 per second, so a run this budget stops is far stiffer than an arm should be (a huge
  // --loop-gain): it stops within seconds, where 10 million steps took minutes (issue 26).
  o.ode.max_steps = static_cast<long>(kStepsPerSecond * std::max(1.0, std::min(r.duration_s, 1e6)));
  if (!analysis::parse_feedforward(r.feedforward, &o.feedforward))
    throw InputError("", "--feedforward " + r.feedforward + ": expected one of none, gravity, gravity+task");
  std::string e;
  if (!(r.duration_s > 0.0 && std::isfinite(r.duration_s)))
    throw InputError("", "--duration " + io::format_double(r.duration_s) + ": need a simulated time > 0 (s)");
  if (!(r.sample_rate_hz >= 0.0 && std::isfinite(r.sample_rate_hz)))
    throw InputError("", "--sample-rate " + io::format_double(r.sample_rate_hz) + ": need a rate >= 0 (Hz; 0 = continuous loop)");
  if (dt_given && !(r.dt_s > 0.0 && std::isfinite(r.dt_s)))
    throw InputError("", "--dt " + io::format_double(r.dt_s) + ": need a record interval > 0 (s)");
  if (dt_given && r.sample_rate_hz > 0.0)
    throw InputError("", "--dt with a sampled loop (--sample-rate, or the config's analysis.sample_rate_hz): it records "
                         "once per period (1/rate); give one of them (--sample-rate 0 for a continuous loop)");
  if (!o.IsValid(&e)) throw InputError("", "--duration/--sample-rate/--dt: " + e);
  return o;
}

double max_abs_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int col) {
  const Eigen::Index rows = std::min(a.rows(), b.rows());
  if (rows == 0) return 0.0;
  return (a.col(col).head(rows) - b.col(col).head(rows)).cwiseAbs().maxCoeff();
}

//! run_complete false (a coupled run that stopped early): "settled" is null, not true or false,
//! since the run never reached --duration.
io::Json figures_json(const analysis::StepFigures& f, bool run_complete = true) {
  io::Json j;
  j["max_error_rad"] = io::json_number(f.max_error_rad);
  j["overshoot_pct"] = io::json_number(f.overshoot_pct);
  // Not settled by the end of the run (settling_s = inf): null with "settled": false, never "inf"
  // (a time that did not happen); a zero step has neither (null, null).
  const bool defined = !std::isnan(f.settling_s);
  j["settling_s"] = std::isfinite(f.settling_s) ? io::Json(f.settling_s) : io::Json(nullptr);
  const bool known = defined && run_complete;  // settled before a stop: it may have left the band after
  j["settled"] = known ? io::Json(std::isfinite(f.settling_s)) : io::Json(nullptr);
  return j;
}

// A settling cell: the time, "-" for a zero step, or what an inf means.
std::string settling_cell(double settling_s, double duration_s) {
  if (std::isinf(settling_s)) return "not settled within " + io::format_number(duration_s, 4) + " s";
  return io::format_number(settling_s, 4);
}

// An overshoot cell: the figure, marked "(not settled)" when the step was still moving at the end
// of the run (the overshoot so far, not the step's: a later peak may be higher).
std::string overshoot_cell(const analysis::StepFigures& f) {
  const std::string v = io::format_number(f.overshoot_pct, 4);
  return std::isinf(f.settling_s) ? v + " (not settled)" : v;
}

std::string status_text(analysis::OdeStatus s) {
  switch (s) {
    case analysis::OdeStatus::Ok: return "";
    case analysis::OdeStatus::TooManySteps: return "the integrator spent its step budget (200 000 steps per simulated second): a loop or arm this stiff (a huge --loop-gain, friction smoothing, a tiny inertia) needs a gentler loop or --sample-rate";
    case analysis::OdeStatus::NotFinite: return "the state became NaN or infinite (an unstable loop?)";
    case analysis::OdeStatus::StepTooSmall: return "the integrator's step shrank to nothing (a singular mass matrix?)";
  }
  return "";
}

std::string g4(double v) { return io::format_number(v, 4); }

// A rating a run exceeds, and the amplifier limiting the loop: the joint, the rating, the time.
std::vector<std::string> drive_warnings(const ArmJointSummary& s, const model::DriveLimits& lim, double run_s) {
  std::vector<std::string> w;
  const analysis::DriveFigures& f = s.drive;
  const std::string who = "joint '" + s.name + "': ";
  if (!std::isnan(f.rms_budget_spent_s))
    w.push_back(who + "rms current " + g4(f.rms_current_A) + " A over the " + g4(run_s) +
                " s run exceeds continuous_current_A = " + g4(lim.continuous_current_A) +
                " A (the motor's thermal rating; the run's budget Ic^2 T is spent at t = " + g4(f.rms_budget_spent_s) + " s)");
  if (!std::isnan(f.speed_exceeded_s))
    w.push_back(who + "motor speed " + g4(f.peak_motor_speed_rad_s) + " rad/s exceeds max_motor_speed_rad_s = " +
                g4(lim.max_motor_speed_rad_s) + " rad/s, first at t = " + g4(f.speed_exceeded_s) + " s");
  if (f.saturated_fraction > 0.0) {
    std::string what;
    if (model::DriveLimits::given(lim.supply_voltage_V) && f.peak_command_V > lim.supply_voltage_V)
      what = "the loop commands up to " + g4(f.peak_command_V) + " V against supply_voltage_V = " + g4(lim.supply_voltage_V) + " V";
    if (model::DriveLimits::given(lim.peak_current_A) && f.peak_current_A >= lim.peak_current_A * (1.0 - 1e-9))
      what += (what.empty() ? "" : "; ") + std::string("the current is held at peak_current_A = ") + g4(lim.peak_current_A) + " A";
    w.push_back(who + "the amplifier limits the loop at " + g4(100.0 * f.saturated_fraction) + " % of the loop instants, first at t = " +
                g4(f.first_saturated_s) + " s (" + what + "): the loop is not the linear one its margins describe there");
  }
  return w;
}

io::Json limit_json(double v) { return model::DriveLimits::given(v) ? io::Json(v) : io::Json(nullptr); }

io::Json drive_json(const analysis::DriveFigures& f, const model::DriveLimits& lim) {
  io::Json d;
  io::Json limits, unchecked = io::Json::array(), exceeded = io::Json::array();
  for (const model::DriveField& fld : model::drive_fields()) {
    limits[fld.key] = limit_json(lim.*fld.member);
    if (!model::DriveLimits::given(lim.*fld.member)) unchecked.push_back(fld.key);
  }
  if (!std::isnan(f.rms_budget_spent_s)) exceeded.push_back("continuous_current_A");
  if (!std::isnan(f.speed_exceeded_s)) exceeded.push_back("max_motor_speed_rad_s");
  d["limits"] = limits;
  d["unchecked"] = unchecked;
  d["exceeded"] = exceeded;
  d["peak_voltage_V"] = f.peak_voltage_V;
  d["peak_command_V"] = f.peak_command_V;
  d["peak_current_A"] = f.peak_current_A;
  d["rms_current_A"] = f.rms_current_A;
  d["peak_motor_speed_rad_s"] = f.peak_motor_speed_rad_s;
  d["saturated_fraction"] = f.saturated_fraction;
  d["first_saturated_s"] = io::json_number(f.first_saturated_s);
  return d;
}

io::Json tracking_json(const analysis::TrackingFigures& t) {
  return {{"max_error_rad", io::json_number(t.max_error_rad)}, {"end_error_rad", io::json_number(t.end_error_rad)},
          {"max_error_pct", io::json_number(t.max_error_pct)}, {"end_error_pct", io::json_number(t.end_error_pct)}};
}

// "still" for a joint with no reference of its own (a step of 0: its loop keeps it at its start;
// not a held joint, which has no motor and is locked by its gearbox), else the profile's shape.
std::string profile_name(const analysis::JointProfile& p) {
  return p.shape == analysis::ProfileShape::Step && p.delta_rad == 0.0 ? "still" : analysis::to_string(p.shape);
}

io::Json reference_json(const analysis::JointProfile& p) {
  return {{"profile", profile_name(p)}, {"move_rad", p.final_rad() - p.q0_rad}, {"size_rad", p.move_size_rad()},
          {"duration_s", p.duration_s}};
}

// The drive table: per joint what the run asked and the ratings, speeds and currents in `u`.
std::string drive_text(const ArmSimulateResult& r, const units::DisplayUnits& u) {
  using units::Quantity;
  const std::string A = u.label(Quantity::Current), W = u.label(Quantity::AngularVelocity);
  std::vector<std::vector<std::string>> rows = {{"joint", "peak_V", "supply_V", "peak_" + A, "peak_limit_" + A, "rms_" + A,
                                                 "continuous_" + A, "motor_speed_" + W, "max_speed_" + W, "saturated_%"}};
  const auto lim = [](double v, double shown) { return model::DriveLimits::given(v) ? io::format_number(shown, 5) : std::string("-"); };
  std::string unchecked;
  for (size_t j = 0; j < r.joints.size(); ++j) {
    const auto& f = r.joints[j].drive;
    const model::DriveLimits& d = r.drives[j].drive;
    const auto I = [&u](double a) { return u.show(Quantity::Current, a); };
    const auto w = [&u](double v) { return u.show(Quantity::AngularVelocity, v); };
    rows.push_back({r.joints[j].name, g4(f.peak_voltage_V), lim(d.supply_voltage_V, d.supply_voltage_V), g4(I(f.peak_current_A)),
                    lim(d.peak_current_A, I(d.peak_current_A)), g4(I(f.rms_current_A)),
                    lim(d.continuous_current_A, I(d.continuous_current_A)), g4(w(f.peak_motor_speed_rad_s)),
                    lim(d.max_motor_speed_rad_s, w(d.max_motor_speed_rad_s)), g4(100.0 * f.saturated_fraction)});
    const std::string missing = model::missing_drive_fields(d);
    if (!missing.empty()) unchecked += "joint " + r.joints[j].name + ": " + missing + " not given, unchecked\n";
  }
  return "drive (applied voltage, current, motor speed = n |q'|; '-': no rating given):\n" + io::format_table(rows) + unchecked;
}

std::string tracking_text(const ArmSimulateResult& r) {
  std::vector<std::vector<std::string>> rows = {{"joint", "profile", "move_rad", "T_s", "max_err_rad", "max_err_%", "end_err_rad", "end_err_%"}};
  bool table = false;
  for (size_t j = 0; j < r.joints.size(); ++j) {
    const auto& p = r.reference.joints[j];
    const auto& t = r.joints[j].tracking;
    const bool tab = p.shape == analysis::ProfileShape::Table;
    table = table || tab;
    // A trajectory's size is its peak-to-peak range (what its % are of), not end minus start.
    rows.push_back({r.joints[j].name, profile_name(p), tab ? g4(p.move_size_rad()) + " p-p" : g4(p.final_rad() - p.q0_rad),
                    g4(p.duration_s), g4(t.max_error_rad), g4(t.max_error_pct), g4(t.end_error_rad), g4(t.end_error_pct)});
  }
  return std::string("tracking (error against the reference at each instant, % of the move") +
         (table ? "; a trajectory's: of its peak-to-peak range, 'p-p'" : "") + "):\n" + io::format_table(rows);
}

}  // namespace

ArmSimulateResult simulate_arm(const model::RigidBodyDynamics& arm, std::vector<analysis::JointServo> drives,
                               const ArmSimulateRequest& request) {
  const int n = arm.dof();
  if (static_cast<int>(drives.size()) != n || n == 0)
    throw InputError("", "the arm has " + std::to_string(n) + " joints but motor data for " + std::to_string(drives.size()));
  const std::vector<std::string> names = joint_names(drives);
  ArmSimulateResult r;
  r.options = options_of(request);
  ArmTaskRequest treq;
  treq.steps = request.steps;
  treq.moves = request.moves;
  treq.profile = request.profile;
  treq.trajectory = request.trajectory;
  treq.q0_rad = request.q0_rad;
  ArmTask task = arm_task(names, treq);
  analysis::ArmStart start;
  start.q_rad = task.q0_rad;
  const Eigen::VectorXd q_ref = task.reference.final_rad();
  r.reference = std::move(task.reference);
  r.warnings = std::move(task.warnings);
  if (task.duration_s > r.options.duration_s)
    r.warnings.push_back("the task lasts " + io::format_number(task.duration_s, 6) + " s but the run --duration " +
                         io::format_number(r.options.duration_s, 6) + " s: the figures are of the run, not of the whole task");
  for (const std::string& s : request.loop_gains) {
    const auto [j, v] = joint_value(names, s, "--loop-gain", "V/rad", true);
    if (!(v > 0.0))
      throw InputError("", "--loop-gain " + s + ": Kp should be > 0 V/rad (V = Kp (q_ref - q): 0 opens the loop, a negative "
                           "gain is positive feedback)");
    for (long k = 0; k < n; ++k)
      if (j < 0 || j == k) drives[static_cast<size_t>(k)].loop_gain_V_per_rad = v;
  }
  if (!request.controller.empty()) {
    model::ControllerKind k = model::ControllerKind::P;
    if (!model::parse_controller(request.controller, &k))
      throw InputError("", "--controller " + request.controller + ": expected one of p, pd, pid");
    for (auto& d : drives) d.motor.controller = k;
  }
  const std::vector<std::string> issues = analysis::validate_servos(drives);
  if (!issues.empty()) throw InputError("", "motor data: " + issues.front());
  r.coupled = analysis::simulate_coupled(arm, drives, start, r.reference, r.options);
  r.independent = analysis::predict_independent(arm, drives, start, r.reference, r.options);
  r.message = status_text(r.coupled.status);
  for (int j = 0; j < n; ++j) {
    ArmJointSummary s;
    s.name = names[static_cast<size_t>(j)];
    s.q0_rad = start.q_rad[j];
    s.q_ref_rad = q_ref[j];
    s.coupled = analysis::step_figures(r.coupled.t_s, r.coupled.q_rad.col(j), s.q0_rad, s.q_ref_rad);
    s.independent = analysis::step_figures(r.independent.t_s, r.independent.q_rad.col(j), s.q0_rad, s.q_ref_rad);
    s.coupling_torque_ratio_max = analysis::coupling_torque_ratio_max(r.coupled, j);
    s.prediction_error_rad = max_abs_difference(r.independent.q_rad, r.coupled.q_rad, j);
    const analysis::JointServo& dj = drives[static_cast<size_t>(j)];
    const analysis::JointProfile& pj = r.reference.joints[static_cast<size_t>(j)];
    s.tracking = analysis::tracking_figures(r.coupled, j, pj);
    // The error against the reference at each instant: for a step what step_figures gives, for a
    // move or a trajectory the tracking error (not the distance to where the move ends).
    s.coupled.max_error_rad = s.tracking.max_error_rad;
    s.independent.max_error_rad = analysis::tracking_figures(r.independent, j, pj).max_error_rad;
    s.drive = analysis::drive_figures(r.coupled, j, dj.motor.gear_ratio, dj.drive);
    for (auto& w : drive_warnings(s, dj.drive, r.coupled.t_s.empty() ? 0.0 : r.coupled.t_s.back())) r.warnings.push_back(w);
    r.joints.push_back(s);
  }
  r.drives = std::move(drives);
  return r;
}

ArmSimulateResult simulate_arm(const io::ArmConfig& cfg, const ArmSimulateRequest& given) {
  ArmSimulateRequest request = given;  // what the flags leave open, from the config (a designed arm's)
  if (std::isnan(request.sample_rate_hz)) request.sample_rate_hz = cfg.analysis.sample_rate_hz;
  if (request.feedforward.empty()) request.feedforward = cfg.feedforward;
  refuse_held_specs(cfg, request.steps, "--step");
  refuse_held_specs(cfg, request.moves, "--move");
  refuse_held_specs(cfg, request.loop_gains, "--loop-gain");
  const model::ArmDynamics dynamics(cfg.arm);
  std::vector<analysis::JointServo> drives;
  for (size_t j = 0; j < cfg.arm.motors.size(); ++j) {
    const model::JointParams& m = cfg.arm.motors[j];
    analysis::JointServo d;
    d.motor = m;
    if (j < cfg.arm.coulomb_friction_Nm.size()) d.coulomb_friction_Nm = cfg.arm.coulomb_friction_Nm[j];
    d.loop_gain_V_per_rad = m.loop_gain_V_per_rad;  // the joint key loop_gain_V_per_rad (default 1); --loop-gain overrides
    if (j < cfg.drives.size()) d.drive = cfg.drives[j];
    drives.push_back(d);
  }
  ArmSimulateResult r = simulate_arm(dynamics, std::move(drives), request);
  const auto moving = cfg.arm.moving();
  const auto& c = r.coupled;
  if (c.qdd_rad_s2.rows() == c.q_rad.rows() && c.qd_rad_s.rows() == c.q_rad.rows())
    r.held = held_joints_over(cfg, c.q_rad, c.qd_rad_s, c.qdd_rad_s2);
  for (auto& w : reference_out_of_range(cfg, r.reference)) r.warnings.push_back(std::move(w));
  for (size_t j = 0; j < moving.size() && static_cast<Eigen::Index>(j) < c.q_rad.cols(); ++j) {
    if (!moving[j]->limited) continue;  // a continuous joint, or no range given: no stops to leave for
    const double lo = moving[j]->min_rad, hi = moving[j]->max_rad;
    const double q0 = r.joints[j].q0_rad;
    for (Eigen::Index k = 0; q0 >= lo && q0 <= hi && k < static_cast<Eigen::Index>(c.samples()); ++k) {
      const double q = c.q_rad(k, static_cast<Eigen::Index>(j));
      if (q >= lo && q <= hi) continue;
      r.warnings.push_back("joint '" + moving[j]->joint_name + "' leaves its range [" + io::format_number(lo, 6) + ", " +
                           io::format_number(hi, 6) + "] rad at t = " + io::format_number(c.t_s[static_cast<size_t>(k)], 6) +
                           " s (q = " + io::format_number(q, 6) +
                           " rad): the simulation has no end stops, so from there on it is not the real arm");
      break;
    }
  }
  // The config's load notes (a non-physical inertia) and a --q outside the ranges come first, as on
  // stderr, so the JSON's warnings hold every note the run printed.
  std::vector<std::string> notes = cfg.warnings;
  if (!request.q0_rad.empty()) {
    Eigen::VectorXd q0(static_cast<Eigen::Index>(r.joints.size()));
    for (size_t j = 0; j < r.joints.size(); ++j) q0[static_cast<Eigen::Index>(j)] = r.joints[j].q0_rad;
    for (auto& w : out_of_range(cfg, q0)) notes.push_back(std::move(w));
  }
  notes.insert(notes.end(), r.warnings.begin(), r.warnings.end());
  r.warnings = std::move(notes);
  return r;
}

io::Json arm_simulation_json(const ArmSimulateResult& r) {
  io::Json out;
  out["units"] = "SI";
  out["warnings"] = r.warnings;
  out["duration_s"] = r.options.duration_s;
  out["sample_rate_hz"] = r.options.sample_rate_hz;
  out["record_interval_s"] = r.options.interval_s();
  out["gravity"] = r.options.gravity;
  if (r.options.feedforward != analysis::Feedforward::None) out["feedforward"] = analysis::to_string(r.options.feedforward);
  out["status"] = r.ok() ? "ok" : "stopped";
  if (!r.ok()) out["message"] = r.message;
  out["integrator"] = {{"method", "runge_kutta_dopri5"}, {"abs_tol", r.options.ode.abs_tol},
                       {"rel_tol", r.options.ode.rel_tol}, {"accepted_steps", r.coupled.steps},
                       {"rejected_steps", r.coupled.rejected}};
  io::Json joints = io::Json::array();
  for (size_t j = 0; j < r.joints.size(); ++j) {
    const ArmJointSummary& s = r.joints[j];
    io::Json o;
    o["name"] = s.name;
    o["q0_rad"] = s.q0_rad;
    o["q_ref_rad"] = s.q_ref_rad;
    o["loop_gain_V_per_rad"] = r.drives[j].loop_gain_V_per_rad;
    o["coulomb_friction_Nm"] = r.drives[j].coulomb_friction_Nm;
    const model::JointParams& m = r.drives[j].motor;
    if (m.controller != model::ControllerKind::P) {  // a P run's JSON is what it was
      o["controller"] = model::to_string(m.controller);
      o["derivative_gain_V_s_per_rad"] = m.derivative_gain_V_s_per_rad;
      o["derivative_filter_s"] = m.derivative_filter_s;
      if (m.controller == model::ControllerKind::PID) o["integral_gain_V_per_rad_s"] = m.integral_gain_V_per_rad_s;
    }
    o["coupled"] = figures_json(s.coupled, r.ok());
    o["independent"] = figures_json(s.independent);
    o["coupling_torque_ratio_max"] = io::json_number(s.coupling_torque_ratio_max);
    o["prediction_error_rad"] = io::json_number(s.prediction_error_rad);
    o["reference"] = reference_json(r.reference.joints[j]);
    o["tracking"] = tracking_json(s.tracking);
    o["drive"] = drive_json(s.drive, r.drives[j].drive);
    joints.push_back(o);
  }
  out["joints"] = joints;
  return out;
}

std::string arm_simulation_text(const ArmSimulateResult& r, const units::DisplayUnits& units) {
  // A task (moves, a trajectory): each joint's profile in place of its step; the errors are against
  // the reference at each instant either way, overshoot and settling against where it ends.
  const bool steps = r.reference.steps_only();
  std::vector<std::vector<std::string>> rows = {{"joint", steps ? "step_rad" : "profile", "max_err_rad", "overshoot_%", "settling_s",
                                                 "ind_max_err_rad", "ind_overshoot_%", "ind_settling_s",
                                                 "coupling_ratio", "pred_err_rad"}};
  const auto f = [](double v) { return io::format_number(v, 4); };
  const double d = r.options.duration_s;
  // A coupled run that stopped early was not settled by where it stopped, not by --duration.
  const double dc = r.ok() || r.coupled.t_s.empty() ? d : r.coupled.t_s.back();
  bool unsettled = false;
  std::string away;  // joints whose error grew past the step: they will not settle
  for (const auto& s : r.joints) {
    const double step = std::abs(s.q_ref_rad - s.q0_rad);
    // An error past the step without an overshoot past the reference: the joint went back beyond
    // its start, away from the reference.
    if (steps && std::isinf(s.coupled.settling_s) && step > 0 && s.coupled.max_error_rad > 1.01 * step &&
        !(s.coupled.overshoot_pct > 100.0))
      away += "joint " + s.name + ": its error grew to " + f(s.coupled.max_error_rad) + " rad, past the " + f(step) +
              " rad step: it moved away from its reference, back past its start (gravity beats the loop gain, or "
              "the loop is unstable); a longer --duration may not help: raise --loop-gain or check the margins\n";
    const std::string what = steps ? f(s.q_ref_rad - s.q0_rad) : profile_name(r.reference.joints[rows.size() - 1]);
    rows.push_back({s.name, what, f(s.coupled.max_error_rad), overshoot_cell(s.coupled),
                    settling_cell(s.coupled.settling_s, dc), f(s.independent.max_error_rad),
                    overshoot_cell(s.independent), settling_cell(s.independent.settling_s, d),
                    f(s.coupling_torque_ratio_max), f(s.prediction_error_rad)});
    unsettled = unsettled || std::isinf(s.coupled.settling_s) || std::isinf(s.independent.settling_s);
  }
  std::ostringstream o;
  o << "coupled arm (dopri5, " << r.coupled.steps << " steps) vs independent joints, " << r.options.duration_s << " s, "
    << (r.options.sample_rate_hz > 0 ? io::format_number(r.options.sample_rate_hz) + " Hz loop" : std::string("continuous loop"))
    << ", gravity " << (r.options.gravity ? "on" : "off") << "\n"
    << (steps ? "" : "max_err: against the reference at each instant; overshoot and settling: against the end of the move\n")
    << io::format_table(rows);
  if (unsettled && r.ok())
    o << "not settled within " << io::format_number(d, 4) << " s: still outside the 2 % band at the end of the run "
      << "(--duration), its overshoot is the overshoot so far"
      << (away.empty() ? "; a longer --duration shows when it settles" : "") << "\n";
  else if (unsettled)
    o << "not settled: still outside the 2 % band where the run ended (the coupled run at " << io::format_number(dc, 4)
      << " s, the independent one at --duration " << io::format_number(d, 4) << " s); overshoot is the overshoot so far\n";
  o << away;
  if (!r.reference.steps_only()) o << tracking_text(r);
  o << drive_text(r, units);
  if (!r.ok()) o << "stopped early: " << r.message << "\n";
  return o.str();
}

std::string arm_simulation_csv(const ArmSimulateResult& r) {
  std::ostringstream o;
  o << "time_s";
  for (const auto& s : r.joints)
    o << "," << s.name << "_position_rad," << s.name << "_velocity_rad_s," << s.name << "_current_A," << s.name << "_voltage_V";
  for (const auto& s : r.joints) o << "," << s.name << "_independent_position_rad";
  for (const auto& s : r.joints) o << "," << s.name << "_reference_rad," << s.name << "_command_V";
  o << "\n";
  const auto& c = r.coupled;
  char buf[32];
  const auto num = [&buf](double v) {
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(c.samples()); ++k) {
    o << num(c.t_s[static_cast<size_t>(k)]);
    for (Eigen::Index j = 0; j < c.q_rad.cols(); ++j)
      o << "," << num(c.q_rad(k, j)) << "," << num(c.qd_rad_s(k, j)) << "," << num(c.i_A(k, j)) << "," << num(c.V_V(k, j));
    for (Eigen::Index j = 0; j < c.q_rad.cols(); ++j) o << "," << num(r.independent.q_rad(k, j));
    for (Eigen::Index j = 0; j < c.q_rad.cols(); ++j) o << "," << num(c.q_ref_rad(k, j)) << "," << num(c.V_command_V(k, j));
    o << "\n";
  }
  return o.str();
}

}  // namespace jointdyn::pipeline
