// jointdyn/pipeline/arm_held.cpp: the held joints of an arm config and the torque that holds them.
#include "pipeline/arm_held.hpp"
#include "pipeline/arm_json.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/text/text.hpp"
#include "model/arm_dynamics.hpp"

namespace jointdyn::pipeline {
namespace {

// q of the motorised joints -> the full chain's, the held joints at `held` (their speed 0).
Eigen::VectorXd spread(const io::ArmConfig& cfg, const Eigen::VectorXd& v, bool angles) {
  Eigen::VectorXd out = angles ? io::full_pose(cfg, v) : Eigen::VectorXd::Zero(cfg.full.dof());
  if (!angles && v.size() > 0)
    for (Eigen::Index k = 0, m = 0; k < out.size(); ++k)
      if (cfg.motorised[static_cast<size_t>(k)]) out[k] = v[m++];
  return out;
}

}  // namespace

std::vector<HeldJoint> held_joints(const io::ArmConfig& cfg, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                   const Eigen::VectorXd& qdd) {
  const Eigen::MatrixXd Q = q.transpose();
  const Eigen::MatrixXd Qd = qd.size() ? Eigen::MatrixXd(qd.transpose()) : Eigen::MatrixXd::Zero(1, q.size());
  const Eigen::MatrixXd Qdd = qdd.size() ? Eigen::MatrixXd(qdd.transpose()) : Eigen::MatrixXd::Zero(1, q.size());
  auto out = held_joints_over(cfg, Q, Qd, Qdd);
  for (auto& h : out) h.torque_max_abs_Nm = std::numeric_limits<double>::quiet_NaN(), h.over.clear();
  return out;
}

std::vector<HeldJoint> held_joints_over(const io::ArmConfig& cfg, const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd,
                                        const Eigen::MatrixXd& qdd) {
  std::vector<HeldJoint> out;
  if (cfg.held_joints.empty()) return out;
  for (size_t h = 0; h < cfg.held_joints.size(); ++h) out.push_back({cfg.held_joints[h], cfg.held_rad[h], 0.0, 0.0, ""});
  const model::ArmDynamics full(cfg.full);
  Eigen::VectorXd tau;
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(q.cols());
  // Row -1: the first pose at rest (the torque that holds it there), then every row as recorded.
  for (Eigen::Index r = -1; r < q.rows(); ++r) {
    const Eigen::Index row = std::max<Eigen::Index>(r, 0);
    full.inverse_dynamics(spread(cfg, q.row(row).transpose(), true),
                          spread(cfg, r < 0 ? none : Eigen::VectorXd(qd.row(row).transpose()), false),
                          spread(cfg, r < 0 ? none : Eigen::VectorXd(qdd.row(row).transpose()), false), tau, false);
    for (size_t k = 0, h = 0; k < cfg.motorised.size(); ++k) {
      if (cfg.motorised[k]) continue;
      const double t = std::abs(tau[static_cast<Eigen::Index>(k)]) < 1e-12 ? 0.0 : tau[static_cast<Eigen::Index>(k)];
      if (r < 0) out[h].torque_Nm = t;
      else out[h].torque_max_abs_Nm = std::max(out[h].torque_max_abs_Nm, std::abs(t)), out[h].over = "run";
      ++h;
    }
  }
  return out;
}

void add_workspace_gravity(const io::ArmConfig& cfg, const analysis::WorkspaceOptions& options,
                           std::vector<HeldJoint>* held) {
  if (held->empty()) return;
  std::vector<analysis::JointLimits> limits = analysis::joint_limits(cfg.full);
  for (size_t k = 0, h = 0; k < limits.size(); ++k)
    if (!cfg.motorised[k]) limits[k] = {cfg.held_rad[h], cfg.held_rad[h], false}, ++h;  // no span: not searched
  const model::ArmDynamics full(cfg.full);
  const auto w = analysis::arm_workspace(full, limits, analysis::joint_drives(cfg.full), options);
  for (size_t k = 0, h = 0; k < limits.size(); ++k)
    if (!cfg.motorised[k]) {
      const double g = w.joints[k].gravity_max_abs_Nm;
      (*held)[h].torque_max_abs_Nm = g < 1e-12 ? 0.0 : g;
      (*held)[h++].over = "workspace";
    }
}

void add_held_json(const io::ArmConfig& cfg, const std::vector<HeldJoint>& held, io::Json* j) {
  io::Json names = io::Json::array(), list = io::Json::array();
  for (const auto& m : cfg.arm.motors) names.push_back(m.name);
  for (const auto& h : held) {
    io::Json e = {{"name", h.name}, {"q_rad", h.q_rad}, {"torque_Nm", io::json_number(h.torque_Nm)}};
    if (!std::isnan(h.torque_max_abs_Nm)) e["torque_max_abs_Nm"] = io::json_number(h.torque_max_abs_Nm), e["over"] = h.over;
    list.push_back(e);
  }
  (*j)["motorised_joints"] = names;
  (*j)["held_joints"] = list;
}

std::string held_text(const io::ArmConfig& cfg, const std::vector<HeldJoint>& held) {
  if (held.empty()) return "";
  std::string s = "motorised:";
  for (size_t m = 0; m < cfg.arm.motors.size(); ++m) s += (m ? ", " : " ") + cfg.arm.motors[m].name;
  s += "; held (no motor data, locked by the gearbox):";
  for (size_t h = 0; h < held.size(); ++h) {
    s += (h ? ", " : " ") + held[h].name + " at " + io::format_number(held[h].q_rad, 6) + " rad (holding " +
         io::format_number(held[h].torque_Nm, 6) + " N m";
    if (!std::isnan(held[h].torque_max_abs_Nm))
      s += " at rest, up to " + io::format_number(held[h].torque_max_abs_Nm, 6) + " N m over the " + held[h].over;
    s += ")";
  }
  return s + "\n";
}

Eigen::VectorXd motorised_pose(const io::ArmConfig& cfg, const std::vector<double>& q) {
  const auto moving = cfg.arm.moving();
  if (q.size() == moving.size()) return Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  Eigen::VectorXd out(static_cast<Eigen::Index>(moving.size()));
  for (size_t k = 0; k < moving.size(); ++k) {
    const auto& s = *moving[k];
    out[static_cast<Eigen::Index>(k)] = (s.min_rad <= 0.0 && s.max_rad >= 0.0) ? 0.0 : 0.5 * (s.min_rad + s.max_rad);
  }
  return out;
}

void refuse_held_specs(const io::ArmConfig& cfg, const std::vector<std::string>& specs, const std::string& flag) {
  for (const auto& spec : specs) {
    const std::string name = spec.substr(0, spec.find('='));
    for (size_t h = 0; h < cfg.held_joints.size(); ++h)
      if (cfg.held_joints[h] == name)
        throw InputError(flag, spec + ": joint '" + name + "' has no motor data, so its gearbox holds it at " +
                                   io::format_number(cfg.held_rad[h], 6) + " rad; give it motor data (arm.joints." +
                                   name + ") to move it");
  }
}

io::Json state_json_with_held(const io::ArmConfig& cfg, const ArmState& s) {
  io::Json j = arm_state_json(cfg, s);
  add_held_json(cfg, held_joints(cfg, s.q, s.qd, s.qdd), &j);
  return j;
}

io::Json workspace_json_with_held(const io::ArmConfig& cfg, const WorkspaceRun& run) {
  auto held = held_joints(cfg, motorised_pose(cfg));
  add_workspace_gravity(cfg, run.options, &held);
  io::Json j = workspace_json(cfg, run);
  add_held_json(cfg, held, &j);
  return j;
}

io::Json simulation_json_with_held(const io::ArmConfig& cfg, const ArmSimulateResult& r) {
  io::Json j = arm_simulation_json(r);
  add_held_json(cfg, r.held, &j);
  return j;
}

io::Json gear_range_json_with_held(const io::ArmConfig& cfg, const DriveDesignResult& r, const std::vector<double>& q) {
  io::Json j = drive_design_json(r);
  // As on stderr: the config's load notes (printed by the command before the run) first.
  std::vector<std::string> warnings = cfg.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  j["warnings"] = warnings;
  add_held_json(cfg, held_joints(cfg, motorised_pose(cfg, q)), &j);
  return j;
}

}  // namespace jointdyn::pipeline
