// jointdyn/pipeline/design_task_run.cpp: a design's joints on the coupled arm over the task.
#include "pipeline/design_task_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace jointdyn::pipeline {

DesignTaskRun simulate_design_task(const io::ArmConfig& cfg, const DesignTaskRequest& req,
                                   const std::vector<std::pair<size_t, model::JointParams>>& designed) {
  if (!(req.tracking_tolerance_pct > 0.0 && std::isfinite(req.tracking_tolerance_pct)))
    throw InputError("--tracking-tolerance", "should be > 0 (% of the move)");
  io::ArmConfig c = cfg;
  for (const auto& [j, p] : designed) {
    model::JointParams m = p;
    m.name = cfg.arm.motors.at(j).name;
    m.link_inertia_kg_m2 = 0.0;  // the arm's links carry it
    m.total_inertia_kg_m2 = std::numeric_limits<double>::quiet_NaN();
    c.arm.motors[j] = m;
  }
  c.warnings.clear();
  std::vector<std::string> names;
  for (const auto& m : c.arm.motors) names.push_back(m.name);
  const double T = arm_task(names, req.task).duration_s;
  ArmSimulateRequest sim;
  sim.moves = req.task.moves;
  sim.profile = req.task.profile;
  sim.trajectory = req.task.trajectory;
  sim.q0_rad = req.task.q0_rad;
  sim.sample_rate_hz = req.sample_rate_hz;
  sim.duration_s = T * (1.0 + req.settle_fraction);
  sim.feedforward = req.feedforward;
  DesignTaskRun out;
  out.run = simulate_arm(c, sim);
  const double tol = req.tracking_tolerance_pct;
  double largest = 0.0;  // a held joint is held to the tolerance of the task's largest move
  for (const auto& p : out.run.reference.joints) largest = std::max(largest, p.move_size_rad());
  for (const auto& [j, p] : designed) {
    const ArmJointSummary& s = out.run.joints.at(j);
    const analysis::DriveFigures& f = s.drive;
    io::Json exceeded = io::Json::array();
    if (!std::isnan(f.rms_budget_spent_s)) exceeded.push_back("continuous_current_A");
    if (!std::isnan(f.speed_exceeded_s)) exceeded.push_back("max_motor_speed_rad_s");
    const double end_pct = s.tracking.end_error_pct;
    const bool tracks = std::isnan(end_pct) ? s.tracking.end_error_rad <= 0.01 * tol * largest : end_pct <= tol;
    const bool ok = out.run.ok() && exceeded.empty() && tracks;
    out.joints.push_back({{"peak_voltage_V", f.peak_voltage_V},
                          {"peak_current_A", f.peak_current_A},
                          {"rms_current_A", f.rms_current_A},
                          {"peak_motor_speed_rad_s", f.peak_motor_speed_rad_s},
                          {"saturated_fraction", f.saturated_fraction},
                          {"exceeded", exceeded},
                          {"max_error_pct", io::json_number(s.tracking.max_error_pct)},
                          {"end_error_pct", io::json_number(end_pct)},
                          {"end_error_rad", io::json_number(s.tracking.end_error_rad)},
                          {"tracking_tolerance_pct", tol},
                          {"duration_s", sim.duration_s},
                          {"within_ratings", exceeded.empty()},
                          {"tracks", tracks}});
    out.passed.push_back(ok);
    out.verdicts.push_back(!out.run.ok()    ? "stopped early"
                           : !exceeded.empty() ? "exceeds a rating"
                           : !tracks           ? "ends " + io::format_number(std::isnan(end_pct) ? 100.0 * s.tracking.end_error_rad / largest : end_pct, 3) +
                                                     " % of the move off, over the " + io::format_number(tol, 3) + " % tolerance"
                                               : "inside every rating, tracking within " + io::format_number(tol, 3) + " %");
    const std::string who = "joint " + s.name + ": ";
    if (!out.run.ok()) out.errors.push_back(who + "the task's simulation stopped early: " + out.run.message);
    if (!exceeded.empty())
      for (const auto& w : out.run.warnings)
        if (w.find("joint '" + s.name + "'") == 0 && w.find("exceeds") != std::string::npos) out.errors.push_back(w);
    if (!tracks)
      out.errors.push_back(who + "the simulated task ends " + io::format_number(s.tracking.end_error_rad, 4) + " rad (" +
                           (std::isnan(end_pct) ? io::format_number(100.0 * s.tracking.end_error_rad / largest, 4) +
                                                      " % of the task's largest move: this joint does not move, its loop "
                                                      "holds it against the others"
                                                : io::format_number(end_pct, 4) + " % of the move") +
                           ") from its reference at t = " +
                           io::format_number(sim.duration_s, 4) + " s, over the " + io::format_number(tol, 4) +
                           " % tolerance (--tracking-tolerance)");
  }
  return out;
}

DesignDriveCertificate design_drive_certificate(const io::ArmConfig& cfg, const DriveDesignRequest& drive, double tol,
                                                double rate, const DesignRun& run, io::Json* joints, std::string* text) {
  std::vector<std::pair<size_t, double>> designed;
  std::vector<std::pair<size_t, model::JointParams>> params;
  for (const auto& r : run.joints) {
    designed.push_back({r.joint_index, r.summary.joint.gear_ratio});
    params.push_back({r.joint_index, r.summary.joint});
  }
  const DesignDriveCheck check = design_drive_check(cfg, drive, designed);
  DesignTaskRequest tr;
  tr.task = drive.task;
  tr.sample_rate_hz = rate;
  tr.tracking_tolerance_pct = tol;
  tr.feedforward = drive.feedforward;
  const DesignTaskRun sim = simulate_design_task(cfg, tr, params);
  DesignDriveCertificate c;
  c.certified = true;
  for (size_t i = 0; i < check.drive.size(); ++i) {
    io::Json& j = (*joints)[i];
    j["drive"] = check.drive[i];
    j["drive"]["simulated"] = sim.joints[i];
    bool ok = run.joints[i].summary.ok() && check.drive[i]["inside"].get<bool>() && sim.passed[i];
    if (j.contains("robust")) ok = ok && j["robust"]["certified"].get<bool>();  // a robust design: its certificate too
    j["certified"] = ok;
    c.certified = c.certified && ok;
    *text += "  drive of " + run.joints[i].problem.name + ": " + check.drive[i]["message"].get<std::string>() +
             "; the task simulated at the design: " + sim.verdicts[i] + "\n";
  }
  c.errors = check.errors;
  c.errors.insert(c.errors.end(), sim.errors.begin(), sim.errors.end());
  c.run = sim.run;
  return c;
}

}  // namespace jointdyn::pipeline
