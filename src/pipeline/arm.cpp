// jointdyn/pipeline/arm.cpp: `jointdyn arm` state and workspace reports (the maps' figure: pipeline/figures.hpp).
#include "pipeline/arm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "io/text/text.hpp"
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
    if (!std::isfinite(v[static_cast<size_t>(k)])) {
      std::string example;  // one value per joint
      for (int e = 0; e < n; ++e) example += std::string(e ? "," : "") + (e == 1 ? "0.3" : e == 2 ? "-0.5" : "0");
      throw InputError(flag, "value " + std::to_string(k + 1) + " (joint " + std::to_string(k + 1) + " from the base) is " +
                                 io::format_double(v[static_cast<size_t>(k)]) + "; expected a finite number, e.g. " + flag +
                                 " " + example);
    }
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
    if (!s->limited) continue;  // continuous: every angle is in range
    if (q[static_cast<int>(k)] < s->min_rad || q[static_cast<int>(k)] > s->max_rad)
      out.push_back("q[" + std::to_string(k + 1) + "] = " + io::format_double(q[static_cast<int>(k)]) +
                    " rad is outside the range [" + fmt(s->min_rad) + ", " + fmt(s->max_rad) + "] of joint '" +
                    s->joint_name + "'");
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

namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

// Seconds per evaluation (M and g at one pose), the median of 5 timings of 40 poses each.
double seconds_per_evaluation(const model::ArmDynamics& dyn) {
  const int n = dyn.dof();
  Eigen::MatrixXd M;
  Eigen::VectorXd q(n), g;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  std::vector<double> t;
  for (int rep = 0; rep < 5; ++rep) {
    const double t0 = now_s();
    for (int i = 0; i < 40; ++i) {
      for (int k = 0; k < n; ++k) q[k] = std::sin(1.7 * (i + 40 * rep) + 0.9 * k);
      dyn.mass_matrix_and_bias(q, zero, M, g);  // as the search evaluates
    }
    t.push_back((now_s() - t0) / 40.0);
  }
  std::sort(t.begin(), t.end());
  return t[2];
}

std::string duration_text(double s) {
  if (s < 120.0) return io::format_number(s, 3) + " s";
  if (s < 7200.0) return io::format_number(s / 60.0, 3) + " min";
  if (s < 172800.0) return io::format_number(s / 3600.0, 3) + " h";
  return io::format_number(s / 86400.0, 3) + " days";
}

// The largest grid that fits the evaluations: floor(e^(1/d)).
long largest_grid(double evaluations, size_t dims) {
  if (dims == 0) return 100000;
  long g = static_cast<long>(std::floor(std::pow(evaluations, 1.0 / static_cast<double>(dims)) + 1e-9));
  return std::max(1L, g);
}

std::string searched_names(const io::ArmConfig& cfg, const analysis::WorkspaceSummary& w) {
  const auto names = joint_names(cfg);
  std::string over;
  for (int k : w.grid_joints) over += (over.empty() ? "" : ", ") + names[static_cast<size_t>(k)];
  return over.empty() ? "no joint" : over;
}

io::Json check_json(const analysis::ExtremeCheck& c) {
  return io::Json{{"refinements", c.refinements}, {"agreeing", c.agreeing}, {"gain", io::json_number(c.gain)}};
}

}  // namespace

WorkspaceRun run_workspace(const io::ArmConfig& cfg, const WorkspaceRequest& request) {
  std::string err;
  if (!request.options.IsValid(&err)) throw InputError(request.flag, err);
  const model::ArmDynamics dyn(cfg.arm);
  const auto limits = analysis::joint_limits(cfg.arm);
  WorkspaceRun run;
  run.options = request.options;
  run.budget_s = request.budget_s;
  run.seconds_per_evaluation = seconds_per_evaluation(dyn);
  const long planned = analysis::planned_evaluations(dyn, limits, request.options);
  // A search's refinement is inside its evaluations; a grid's compass refinement is small beside it.
  const double total = analysis::resolved_method(dyn, limits, request.options) == analysis::WorkspaceMethod::Search
                           ? static_cast<double>(request.options.evaluations)
                           : static_cast<double>(planned);
  run.estimate_s = total * run.seconds_per_evaluation;
  if (run.estimate_s > request.budget_s) {
    std::ostringstream m;
    m << io::format_number(total, 3) << " evaluations at " << io::format_number(run.seconds_per_evaluation * 1e6, 3)
      << " us each (measured here) would take about " << duration_text(run.estimate_s) << ", over the budget of "
      << io::format_number(request.budget_s, 4) << " s (--budget SECONDS); nothing was run. ";
    const double affordable = request.budget_s / run.seconds_per_evaluation;
    if (request.options.method == analysis::WorkspaceMethod::Grid) {
      const size_t d = analysis::searched_joints(dyn, limits).size();
      m << "--grid " << request.options.grid << " over " << d << " joints is " << request.options.grid << "^" << d
        << "; within the budget: --grid " << largest_grid(affordable, d)
        << " or less, or the default search (no --grid), or a larger --budget";
    } else {
      m << "Within the budget: --evaluations " << static_cast<long>(affordable) << " or less, or a larger --budget";
    }
    throw InputError(request.flag, m.str());
  }
  const double t0 = now_s();
  run.summary = analysis::arm_workspace(dyn, limits, analysis::joint_drives(cfg.arm), request.options);
  run.time_s = now_s() - t0;
  return run;
}

io::Json workspace_json(const io::ArmConfig& cfg, const WorkspaceRun& run) {
  const analysis::WorkspaceSummary& w = run.summary;
  const bool search = w.method == analysis::WorkspaceMethod::Search;
  io::Json j;
  j["source"] = cfg.path;
  j["units"] = "SI";
  j["warnings"] = cfg.warnings;
  j["method"] = analysis::to_string(w.method);
  j["grid"] = search ? io::Json() : io::Json(run.options.grid);
  const auto names = joint_names(cfg);
  io::Json gj = io::Json::array();
  for (int k : w.grid_joints) gj.push_back(names[static_cast<size_t>(k)]);
  j["grid_joints"] = gj;
  j["evaluations"] = w.evaluations;
  j["sample_evaluations"] = w.sample_evaluations;
  j["time_s"] = io::json_number(run.time_s);
  j["estimate_s"] = io::json_number(run.estimate_s);
  j["budget_s"] = io::json_number(run.budget_s);
  if (search)
    j["confirmation"] = {{"confirmed", w.confirmed},
                         {"extremes_confirmed", w.extremes_confirmed},
                         {"extremes", 4 * static_cast<int>(w.joints.size())},
                         {"starts", run.options.starts},
                         {"rule", "an extreme is confirmed when refinements from at least two sample points a quarter "
                                  "range apart agree to 1e-6 relative in value, or nothing changes it"}};
  else
    j["confirmation"] = io::Json();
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
    if (search)
      e["checks"] = {{"link_inertia_min", check_json(jw.check_link_min)},
                     {"link_inertia_max", check_json(jw.check_link_max)},
                     {"gravity_max_abs", check_json(jw.check_gravity_max)},
                     {"coupling_max", check_json(jw.check_coupling_max)}};
    arr.push_back(e);
  }
  j["joints"] = arr;
  return j;
}

std::string workspace_text(const io::ArmConfig& cfg, const WorkspaceRun& run) {
  const analysis::WorkspaceSummary& w = run.summary;
  std::ostringstream o;
  o << "jointdyn arm --workspace: " << cfg.path << " (" << cfg.description << ")\n";
  if (w.method == analysis::WorkspaceMethod::Grid) {
    o << "grid " << run.options.grid << " points per joint over " << searched_names(cfg, w) << ", refined ("
      << w.evaluations << " evaluations, " << io::format_number(run.time_s, 3) << " s)\n\n";
  } else {
    o << "Halton sample of " << w.sample_evaluations << " poses over " << searched_names(cfg, w)
      << ", each extreme refined from its " << run.options.starts << " best distinct poses (" << w.evaluations
      << " evaluations, " << io::format_number(run.time_s, 3) << " s)\n";
    const int all = 4 * static_cast<int>(w.joints.size());
    if (w.confirmed)
      o << "confirmed: all " << all << " extremes reached from at least two distinct starts (or constant)\n\n";
    else
      o << "not confirmed: " << w.extremes_confirmed << " of " << all
        << " extremes reached from two distinct starts; the others from one (see the JSON's checks)\n\n";
  }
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

}  // namespace jointdyn::pipeline
