// jointdyn/pipeline/arm.cpp: `jointdyn arm` state and workspace reports, and the maps' gnuplot job.
#include "pipeline/arm.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "io/text.hpp"
#include "model/arm_dynamics.hpp"

namespace jointdyn::pipeline {
namespace {

Eigen::VectorXd vector_of(const std::vector<double>& v, int n, const char* flag) {
  if (v.empty()) return Eigen::VectorXd::Zero(n);
  if (static_cast<int>(v.size()) != n)
    throw InputError(flag, "has " + std::to_string(v.size()) + " values; the arm has " + std::to_string(n) +
                               " joints (give one per joint, base to tip, comma-separated)");
  Eigen::VectorXd out(n);
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(v[static_cast<size_t>(k)]))
      throw InputError(flag, "value " + std::to_string(k + 1) + " should be a finite number");
    out[k] = v[static_cast<size_t>(k)];
  }
  return out;
}

io::Json json_vector(const Eigen::VectorXd& v) {
  io::Json a = io::Json::array();
  for (int k = 0; k < v.size(); ++k) a.push_back(io::json_number(v[k]));
  return a;
}

io::Json json_matrix(const Eigen::MatrixXd& m) {
  io::Json a = io::Json::array();
  for (int r = 0; r < m.rows(); ++r) a.push_back(json_vector(m.row(r).transpose()));
  return a;
}

std::vector<std::string> joint_names(const io::ArmConfig& cfg) {
  std::vector<std::string> out;
  for (const auto* s : cfg.arm.moving()) out.push_back(s->joint_name);
  return out;
}

std::string fmt(double v) { return io::format_number(v, 6); }

std::string vector_text(const Eigen::VectorXd& v) {
  std::string s;
  for (int k = 0; k < v.size(); ++k) s += (k ? ", " : "") + fmt(v[k]);
  return "[" + s + "]";
}

}  // namespace

ArmState arm_state(const io::ArmConfig& cfg, const std::vector<double>& q, const std::vector<double>& qd,
                   const std::vector<double>& qdd) {
  const model::ArmDynamics dyn(cfg.arm);
  const int n = dyn.dof();
  if (q.empty()) throw InputError("--q", "give the joint angles, one per joint (rad), e.g. --q 0,0.5,-1");
  ArmState s;
  s.q = vector_of(q, n, "--q");
  s.qd = vector_of(qd, n, "--qd");
  s.qdd = vector_of(qdd, n, "--qdd");
  dyn.mass_matrix(s.q, s.M_link);
  s.M = s.M_link;
  s.M.diagonal() += dyn.rotor_inertia_kg_m2();
  dyn.coriolis(s.q, s.qd, s.coriolis);
  dyn.gravity(s.q, s.gravity);
  s.torque = s.M * s.qdd + s.coriolis + s.gravity;
  // Beyond a double (--qd 1e200: C(q, qd) qd ~ 1e400) the figures would print as "-" with exit 0.
  if (!s.M.allFinite() || !s.coriolis.allFinite() || !s.gravity.allFinite() || !s.torque.allFinite())
    throw InputError(!s.coriolis.allFinite() ? "--qd" : "--qdd",
                     "the torques at this state are beyond a double (not finite): the speeds or accelerations "
                     "are far outside any arm");
  return s;
}

std::vector<std::string> out_of_range(const io::ArmConfig& cfg, const Eigen::VectorXd& q) {
  std::vector<std::string> out;
  const auto moving = cfg.arm.moving();
  for (size_t k = 0; k < moving.size() && static_cast<int>(k) < q.size(); ++k) {
    const auto* s = moving[k];
    if (q[static_cast<int>(k)] < s->min_rad || q[static_cast<int>(k)] > s->max_rad)
      out.push_back("q[" + std::to_string(k + 1) + "] = " + io::format_double(q[static_cast<int>(k)]) +
                    " rad is outside joint '" + s->joint_name + "''s range [" + fmt(s->min_rad) + ", " +
                    fmt(s->max_rad) + "]");
  }
  return out;
}

io::Json arm_state_json(const io::ArmConfig& cfg, const ArmState& s) {
  io::Json j;
  j["source"] = cfg.path;
  j["units"] = "SI";  // link side: rad, rad/s, rad/s^2, kg m^2, N m
  std::vector<std::string> warnings = cfg.warnings;  // as on stderr: the config's, then --q's
  for (auto& w : out_of_range(cfg, s.q)) warnings.push_back(std::move(w));
  j["warnings"] = warnings;
  j["joints"] = joint_names(cfg);
  j["q"] = json_vector(s.q);
  j["qd"] = json_vector(s.qd);
  j["qdd"] = json_vector(s.qdd);
  j["M"] = json_matrix(s.M);
  j["M_link"] = json_matrix(s.M_link);
  j["coriolis"] = json_vector(s.coriolis);
  j["gravity"] = json_vector(s.gravity);
  j["torque"] = json_vector(s.torque);
  return j;
}

std::string arm_state_text(const io::ArmConfig& cfg, const ArmState& s) {
  const auto names = joint_names(cfg);
  std::ostringstream o;
  o << "jointdyn arm: " << cfg.path << " (" << cfg.description << ", " << names.size() << " joints)\n"
    << "q [rad] = " << vector_text(s.q) << "   qd [rad/s] = " << vector_text(s.qd)
    << "   qdd [rad/s^2] = " << vector_text(s.qdd) << "\n\n";
  std::vector<std::vector<std::string>> rows{{"joint", "coriolis_Nm", "gravity_Nm", "torque_Nm", "rotor_n2Jm_kg_m2"}};
  for (size_t k = 0; k < names.size(); ++k) {
    const int i = static_cast<int>(k);
    rows.push_back({names[k], fmt(s.coriolis[i]), fmt(s.gravity[i]), fmt(s.torque[i]), fmt(s.M(i, i) - s.M_link(i, i))});
  }
  o << io::format_table(rows) << "\n";
  const std::pair<const char*, const Eigen::MatrixXd*> mats[] = {{"M [kg m^2] (with rotor inertia n^2 Jm)", &s.M},
                                                                  {"M_link [kg m^2] (links only)", &s.M_link}};
  for (const auto& [which, mp] : mats) {
    const Eigen::MatrixXd& m = *mp;
    std::vector<std::vector<std::string>> mr{{""}};
    for (const auto& n : names) mr[0].push_back(n);
    for (size_t r = 0; r < names.size(); ++r) {
      mr.push_back({names[r]});
      for (size_t c = 0; c < names.size(); ++c) mr.back().push_back(fmt(m(static_cast<int>(r), static_cast<int>(c))));
    }
    o << which << ":\n" << io::format_table(mr) << "\n";
  }
  o << "torque = M qdd + coriolis + gravity (link side); coriolis = C(q, qd) qd\n";
  return o.str();
}

io::Json workspace_json(const io::ArmConfig& cfg, const analysis::WorkspaceSummary& w, int grid) {
  io::Json j;
  j["source"] = cfg.path;
  j["units"] = "SI";
  j["warnings"] = cfg.warnings;
  j["grid"] = grid;
  const auto names = joint_names(cfg);
  io::Json gj = io::Json::array();
  for (int k : w.grid_joints) gj.push_back(names[static_cast<size_t>(k)]);
  j["grid_joints"] = gj;
  j["evaluations"] = w.evaluations;
  io::Json arr = io::Json::array();
  for (const auto& jw : w.joints) {
    io::Json e;
    e["name"] = jw.link.name;
    e["link_inertia_min_kg_m2"] = io::json_number(jw.link.min_kg_m2);
    e["link_inertia_max_kg_m2"] = io::json_number(jw.link.max_kg_m2);
    e["q_at_min"] = json_vector(jw.link.q_at_min);
    e["q_at_max"] = json_vector(jw.link.q_at_max);
    e["reflected_inertia_min_kg_m2"] = io::json_number(jw.reflected_inertia_min_kg_m2);
    e["reflected_inertia_max_kg_m2"] = io::json_number(jw.reflected_inertia_max_kg_m2);
    e["gravity_max_abs_Nm"] = io::json_number(jw.gravity_max_abs_Nm);
    e["q_at_gravity_max"] = json_vector(jw.q_at_gravity_max);
    e["coupling_max"] = io::json_number(jw.coupling_max);
    e["q_at_coupling_max"] = json_vector(jw.q_at_coupling_max);
    arr.push_back(e);
  }
  j["joints"] = arr;
  return j;
}

std::string workspace_text(const io::ArmConfig& cfg, const analysis::WorkspaceSummary& w, int grid) {
  std::ostringstream o;
  const auto names = joint_names(cfg);
  std::string over;
  for (int k : w.grid_joints) over += (over.empty() ? "" : ", ") + names[static_cast<size_t>(k)];
  o << "jointdyn arm --workspace: " << cfg.path << " (" << cfg.description << ")\n"
    << "grid " << grid << " points per joint over " << (over.empty() ? "no joint" : over) << ", refined ("
    << w.evaluations << " evaluations)\n\n";
  std::vector<std::vector<std::string>> rows{{"joint", "Jl_min_kg_m2", "Jl_max_kg_m2", "max/min", "q_at_min_rad",
                                              "q_at_max_rad", "J_min_kg_m2", "J_max_kg_m2", "|g|_max_Nm",
                                              "coupling_max"}};
  for (const auto& jw : w.joints)
    rows.push_back({jw.link.name, fmt(jw.link.min_kg_m2), fmt(jw.link.max_kg_m2),
                    jw.link.min_kg_m2 > 0 ? io::format_number(jw.link.max_kg_m2 / jw.link.min_kg_m2, 4) : "inf",
                    vector_text(jw.link.q_at_min), vector_text(jw.link.q_at_max), fmt(jw.reflected_inertia_min_kg_m2),
                    fmt(jw.reflected_inertia_max_kg_m2), fmt(jw.gravity_max_abs_Nm), fmt(jw.coupling_max)});
  o << io::format_table(rows)
    << "\nJl: link inertia M_ii (links only); J: the joint model's reflected inertia n Jm + Jl/n (eq. 19);\n"
       "coupling: max |M_ij| / M_ii with rotor inertia in M; |g|_max: largest gravity torque (link side).\n";
  return o.str();
}

bool workspace_plot_job(const io::ArmConfig& cfg, int grid, io::PlotJob* job, std::string* why) {
  const model::ArmDynamics dyn(cfg.arm);
  const auto limits = analysis::joint_limits(cfg.arm);
  const auto names = joint_names(cfg);
  const int n = dyn.dof();
  Eigen::VectorXd rest(n);
  for (int k = 0; k < n; ++k) {
    const auto& l = limits[static_cast<size_t>(k)];
    rest[k] = (l.min_rad <= 0.0 && l.max_rad >= 0.0) ? 0.0 : 0.5 * (l.min_rad + l.max_rad);
  }
  std::string panels;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<int> axes;
    for (int k = i + 1; k < n && axes.size() < 2; ++k)
      if (limits[static_cast<size_t>(k)].max_rad > limits[static_cast<size_t>(k)].min_rad) axes.push_back(k);
    if (axes.empty()) continue;
    const auto m = analysis::inertia_map(dyn, limits, i, axes, rest, grid);
    if (m.values_kg_m2.maxCoeff() - m.values_kg_m2.minCoeff() <= 1e-12 * std::abs(m.values_kg_m2.maxCoeff())) continue;
    const std::string file = "m" + std::to_string(i) + ".dat";
    std::ostringstream d;
    d.precision(10);
    const std::string title = "M_" + std::to_string(i + 1) + std::to_string(i + 1) + " (" + names[static_cast<size_t>(i)] +
                              ") [kg m^2]";
    if (axes.size() == 2) {  // gnuplot's nonuniform matrix: first row the column coordinates
      d << grid;
      for (double x : m.q1_rad) d << ' ' << x;
      d << '\n';
      for (int r = 0; r < grid; ++r) {
        d << m.q0_rad[static_cast<size_t>(r)];
        for (int c = 0; c < grid; ++c) d << ' ' << m.values_kg_m2(r, c);
        d << '\n';
      }
      panels += "set title '" + title + "'\nset xlabel 'q " + names[static_cast<size_t>(axes[1])] +
                " [rad]'\nset ylabel 'q " + names[static_cast<size_t>(axes[0])] +
                " [rad]'\nplot '" + file + "' nonuniform matrix with image notitle\n";
    } else {
      for (int r = 0; r < grid; ++r) d << m.q0_rad[static_cast<size_t>(r)] << ' ' << m.values_kg_m2(r, 0) << '\n';
      panels += "set title '" + title + "'\nset xlabel 'q " + names[static_cast<size_t>(axes[0])] +
                " [rad]'\nset ylabel 'kg m^2'\nplot '" + file + "' using 1:2 with lines lw 2 notitle\n";
    }
    job->data.emplace_back(file, d.str());
    ++count;
  }
  if (count == 0) {
    *why = "no joint's link inertia changes over the workspace: nothing to map";
    return false;
  }
  job->script = "set multiplot layout " + std::to_string(count) + ",1 title 'Link inertia over the workspace: " +
                cfg.arm.name + " (other joints at 0)'\nset grid\nset palette rgbformulae 33,13,10\n" + panels +
                "unset multiplot\n";
  job->terminal = "svg size 900," + std::to_string(420 * count) + " dynamic noenhanced font 'Helvetica,12'";
  return true;
}

}  // namespace jointdyn::pipeline
