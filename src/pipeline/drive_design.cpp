// jointdyn/pipeline/drive_design.cpp: task -> inverse dynamics -> gear interval per joint.
#include "pipeline/drive_design.hpp"

#include <cmath>

#include "analysis/arm_workspace.hpp"
#include "core/error.hpp"
#include "io/text/text.hpp"
#include "model/arm_dynamics.hpp"
#include "pipeline/arm.hpp"

namespace jointdyn::pipeline {
namespace {

std::string g4(double v) { return io::format_number(v, 4); }

// The interval's ends are bisected to rel 1e-12 (design/drive_limits.hpp) and a design's n comes
// back through log10: n within rel 1e-9 of an end is at that end.
constexpr double kEndTol = 1e-9;
bool below(double n, const design::GearInterval& g) { return n < g.n_min * (1.0 - kEndTol); }
bool above(double n, const design::GearInterval& g) { return n > g.n_max * (1.0 + kEndTol); }

io::Json num_or_null(double v) { return std::isfinite(v) ? io::Json(v) : io::Json(nullptr); }

}  // namespace

bool DriveDesignResult::feasible() const {
  for (const auto& j : joints)
    if (!j.interval.feasible) return false;
  return true;
}

DriveDesignResult drive_gear_intervals(const io::ArmConfig& cfg, const DriveDesignRequest& req) {
  std::vector<std::string> names;
  for (const auto& m : cfg.arm.motors) names.push_back(m.name);
  if (!req.task.steps.empty())
    throw InputError("--step " + req.task.steps.front(),
                     "a step asks an infinite acceleration of ideal tracking: give the task as --move or --trajectory");
  if (req.task.moves.empty() && req.task.trajectory.empty())
    throw InputError("--move", "the drive check needs a task: --move JOINT=DELTA_RAD:DURATION_S or --trajectory FILE.csv");
  if (!(req.dt_s > 0.0 && std::isfinite(req.dt_s))) throw InputError("--dt", "the task's sampling should be > 0 s");
  if (!(req.duration_s >= 0.0 && std::isfinite(req.duration_s))) throw InputError("--duration", "should be >= 0 s (0: the task's length)");
  if (req.holding != "workspace" && req.holding != "task")
    throw InputError("--holding " + req.holding, "expected workspace (the worst gravity pose over the joint limits) or task");
  std::string err;
  if (!req.search.IsValid(&err)) throw InputError("--voltage-headroom", err);
  const ArmTask task = arm_task(names, req.task);
  DriveDesignResult r;
  r.duration_s = req.duration_s > 0.0 ? req.duration_s : task.duration_s;
  r.dt_s = req.dt_s;
  r.holding = req.holding;
  r.voltage_headroom = req.search.voltage_headroom;
  r.warnings = task.warnings;
  if (!req.task.q0_rad.empty())  // a start outside a range, then the task's reference: as --simulate
    for (auto& w : out_of_range(cfg, task.q0_rad)) r.warnings.push_back(std::move(w));
  for (auto& w : reference_out_of_range(cfg, task.reference)) r.warnings.push_back(std::move(w));
  if (r.duration_s / r.dt_s > 1e7) throw InputError("--dt", "more than 1e7 task samples: a coarser --dt");
  const model::ArmDynamics dyn(cfg.arm);
  std::vector<double> holding;
  if (req.holding == "workspace" && req.gravity) {
    analysis::WorkspaceOptions wo;
    wo.grid = 37;
    for (const auto& w : analysis::arm_workspace(cfg.arm, wo).joints)  // a joint gravity cannot turn: 0, not 1e-15
      holding.push_back(w.gravity_max_abs_Nm < 1e-9 ? 0.0 : w.gravity_max_abs_Nm);
  }
  const std::vector<design::JointTask> tasks = design::task_link_torques(dyn, task.reference, r.duration_s, r.dt_s, req.gravity, holding);
  for (size_t j = 0; j < names.size(); ++j) {
    JointDriveDesign d;
    d.name = names[j];
    d.limits = j < cfg.drives.size() ? cfg.drives[j] : model::DriveLimits{};
    const double Fc = j < cfg.arm.coulomb_friction_Nm.size() ? cfg.arm.coulomb_friction_Nm[j] : 0.0;
    const design::DriveMotor motor = design::drive_motor(cfg.arm.motors[j], Fc);
    d.interval = design::gear_interval(motor, d.limits, tasks[j], req.search);
    if (!req.gear_ratios.empty() && req.gear_ratios.size() != names.size())
      throw InputError("gear_ratios", std::to_string(req.gear_ratios.size()) + " gear ratios for " + std::to_string(names.size()) + " joints");
    d.config_gear_ratio = req.gear_ratios.empty() ? cfg.arm.motors[j].gear_ratio : req.gear_ratios[j];
    d.at_config = design::task_demand(motor, tasks[j], d.config_gear_ratio);
    d.holding_torque_Nm = tasks[j].holding_torque_Nm;
    r.joints.push_back(d);
  }
  return r;
}

io::Json drive_design_json(const DriveDesignResult& r) {
  io::Json out;
  out["voltage_headroom"] = r.voltage_headroom;
  out["holding"] = r.holding;
  out["duration_s"] = r.duration_s;
  out["dt_s"] = r.dt_s;
  out["feasible"] = r.feasible();
  out["warnings"] = r.warnings;
  io::Json joints = io::Json::array();
  for (const auto& d : r.joints) {
    io::Json o, limits, unchecked = io::Json::array(), violations = io::Json::array();
    o["name"] = d.name;
    for (const model::DriveField& f : model::drive_fields()) {
      limits[f.key] = num_or_null(d.limits.*f.member);
      if (!model::DriveLimits::given(d.limits.*f.member)) unchecked.push_back(f.key);
    }
    o["limits"] = limits;
    o["unchecked"] = unchecked;
    const design::GearInterval& g = d.interval;
    o["feasible"] = g.feasible;
    o["gear_ratio_min"] = num_or_null(g.n_min);
    o["gear_ratio_max"] = num_or_null(g.n_max);
    o["binding_min"] = g.feasible ? io::Json(g.binding_min) : io::Json(nullptr);
    o["binding_max"] = g.feasible ? io::Json(g.binding_max) : io::Json(nullptr);
    o["message"] = g.message;
    o["closest_gear_ratio"] = num_or_null(g.closest_n);
    for (const auto& c : g.at_closest)
      if (c.excess > 0.0) violations.push_back({{"limit", c.limit}, {"value", c.value}, {"allowed", c.allowed}, {"excess", c.excess}});
    o["violations"] = violations;
    o["gear_ratio"] = d.config_gear_ratio;
    o["peak_current_A"] = d.at_config.peak_current_A;
    o["rms_current_A"] = d.at_config.rms_current_A;
    o["peak_voltage_V"] = d.at_config.peak_voltage_V;
    o["peak_motor_speed_rad_s"] = d.at_config.peak_motor_speed_rad_s;
    o["holding_current_A"] = d.at_config.holding_current_A;
    o["holding_torque_Nm"] = d.holding_torque_Nm;
    joints.push_back(o);
  }
  out["joints"] = joints;
  return out;
}

io::Json joint_drive_json(const JointDriveDesign& d, double headroom) {
  const design::GearInterval& g = d.interval;
  io::Json o, unchecked = io::Json::array();
  for (const model::DriveField& f : model::drive_fields())
    if (!model::DriveLimits::given(d.limits.*f.member)) unchecked.push_back(f.key);
  o["gear_ratio_min"] = num_or_null(g.n_min);
  o["gear_ratio_max"] = num_or_null(g.n_max);
  o["binding_min"] = g.feasible ? io::Json(g.binding_min) : io::Json(nullptr);
  o["binding_max"] = g.feasible ? io::Json(g.binding_max) : io::Json(nullptr);
  o["voltage_headroom"] = headroom;
  o["gear_ratio"] = d.config_gear_ratio;
  o["inside"] = g.feasible && !below(d.config_gear_ratio, g) && !above(d.config_gear_ratio, g);
  o["peak_current_A"] = d.at_config.peak_current_A;
  o["rms_current_A"] = d.at_config.rms_current_A;
  o["peak_voltage_V"] = d.at_config.peak_voltage_V;
  o["peak_motor_speed_rad_s"] = d.at_config.peak_motor_speed_rad_s;
  o["holding_current_A"] = d.at_config.holding_current_A;
  o["unchecked"] = unchecked;
  o["message"] = g.message;
  return o;
}

std::string drive_design_text(const DriveDesignResult& r, const units::DisplayUnits& u) {
  using units::Quantity;
  const std::string A = u.label(Quantity::Current);
  const auto I = [&u](double a) { return g4(u.show(Quantity::Current, a)); };
  std::vector<std::vector<std::string>> rows = {{"joint", "n_min", "binding_min", "n_max", "binding_max", "n", "peak_" + A,
                                                 "rms_" + A, "peak_V", std::string("motor_speed_") + u.label(Quantity::AngularVelocity),
                                                 "holding_" + A}};
  std::string notes;
  for (const auto& d : r.joints) {
    const auto& g = d.interval;
    rows.push_back({d.name, g.feasible ? g4(g.n_min) : "none", g.feasible ? g.binding_min : "-", g.feasible ? g4(g.n_max) : "none",
                    g.feasible ? g.binding_max : "-", g4(d.config_gear_ratio), I(d.at_config.peak_current_A),
                    I(d.at_config.rms_current_A), g4(d.at_config.peak_voltage_V),
                    g4(u.show(Quantity::AngularVelocity, d.at_config.peak_motor_speed_rad_s)), I(d.at_config.holding_current_A)});
    const std::string missing = model::missing_drive_fields(d.limits);
    if (!missing.empty()) notes += "joint " + d.name + ": " + missing + " not given, unchecked\n";
  }
  if (!r.feasible()) notes += "none: no gear ratio meets every limit of that joint (the errors say which conflict and by how much)\n";
  return "gear ratios the drives can execute the task with (ideal tracking, " + g4(r.duration_s) + " s, voltage headroom " +
         g4(100.0 * r.voltage_headroom) + " %, holding at the " + r.holding + "'s worst gravity); the task at the config's n:\n" +
         io::format_table(rows) + notes;
}

DesignDriveCheck design_drive_check(const io::ArmConfig& cfg, DriveDesignRequest req,
                                    const std::vector<std::pair<size_t, double>>& designed) {
  req.gear_ratios.clear();
  for (const auto& m : cfg.arm.motors) req.gear_ratios.push_back(m.gear_ratio);
  for (const auto& [j, n] : designed) req.gear_ratios.at(j) = n;
  const DriveDesignResult r = drive_gear_intervals(cfg, req);
  DesignDriveCheck c;
  for (const auto& [j, n] : designed) {
    const JointDriveDesign& d = r.joints.at(j);
    const design::GearInterval& g = d.interval;
    c.drive.push_back(joint_drive_json(d, r.voltage_headroom));
    const std::string who = "joint " + d.name + ": ";
    if (!g.feasible) c.errors.push_back(who + g.message);
    else if (below(n, g))
      c.errors.push_back(who + "n = " + g4(n) + " is below the drive's range [" + g4(g.n_min) + ", " + g4(g.n_max) + "] (" +
                         g.binding_min + " sets the lower end)");
    else if (above(n, g))
      c.errors.push_back(who + "n = " + g4(n) + " is above the drive's range [" + g4(g.n_min) + ", " + g4(g.n_max) + "] (" +
                         g.binding_max + " sets the upper end)");
  }
  return c;
}

}  // namespace jointdyn::pipeline
