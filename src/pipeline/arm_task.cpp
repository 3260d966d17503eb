// jointdyn/pipeline/arm_task.cpp: --step / --move / --trajectory -> analysis::ArmReference.
#include "pipeline/arm_task.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/data/csv_table.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"
#include "io/config/arm_config.hpp"

namespace jointdyn::pipeline {
namespace {

std::string listed(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

double finite_number(const std::string& text, const std::string& arg, const char* what) {
  double v = 0.0;
  if (!io::parse_double(text, &v) || !std::isfinite(v))
    throw InputError("", arg + ": '" + text + "' is not a finite number (" + what + ")");
  return v;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The joint columns of a trajectory file: table column -> joint index. Every other column is
// refused (a misspelled one would otherwise drop that joint's reference silently), except time_s
// and the <joint>_velocity_rad_s / <joint>_acceleration_rad_s2 columns `jointdyn excite --out`
// writes beside the positions (the spline through the positions gives the reference's q' and q'').
std::vector<std::pair<int, size_t>> joint_columns(const io::CsvTable& t, const std::vector<std::string>& names) {
  const std::string suffix = "_position_rad";
  const std::vector<std::string> excite_suffixes = {"_velocity_rad_s", "_acceleration_rad_s2"};
  std::vector<std::string> known = {"time_s"};  // every column the reader takes
  for (const auto& n : names) {
    known.push_back(n + suffix);
    for (const auto& x : excite_suffixes) known.push_back(n + x);
  }
  const std::string head = t.path + ":" + std::to_string(t.header_line);
  std::vector<std::pair<int, size_t>> cols;
  for (size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    if (std::find(known.begin(), known.end(), h) != known.end()) {
      if (ends_with(h, suffix)) {
        const auto j = static_cast<size_t>(std::find(names.begin(), names.end(), h.substr(0, h.size() - suffix.size())) - names.begin());
        cols.push_back({static_cast<int>(c), j});
      }
      continue;
    }
    if (ends_with(h, suffix)) {  // a position column of a joint the arm does not have
      const std::string stem = h.substr(0, h.size() - suffix.size());
      const std::string hint = io::closest_match(stem, names);
      throw InputError(head, "column '" + h + "': no joint '" + stem + "' in the arm" +
                                 (hint.empty() ? "" : " (did you mean '" + hint + suffix + "'?)") +
                                 "; the arm's joints: " + listed(names));
    }
    const std::string hint = io::closest_match(h, known);
    throw InputError(head, "column '" + h + "': not a trajectory column" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                               "; a trajectory has time_s and <joint>_position_rad (optionally excite's <joint>_velocity_rad_s, "
                               "<joint>_acceleration_rad_s2) for the joints " + listed(names));
  }
  if (cols.empty())
    throw InputError(head, "no <joint>_position_rad column (expected e.g. time_s," + names.front() + "_position_rad; joints: " +
                               listed(names) + ")");
  return cols;
}

void read_trajectory(const std::vector<std::string>& names, const ArmTaskRequest& req, ArmTask* task) {
  const io::CsvTable t = io::read_csv(req.trajectory);
  const int tc = t.find("time_s");
  const std::string head = t.path + ":" + std::to_string(t.header_line);
  if (tc < 0) {
    const std::string near = io::closest_match("time_s", t.header);  // time_ms: in s, from 0
    throw InputError(head, "no 'time_s' column (the trajectory's time [s], from 0, increasing)" +
                               (near.empty() ? std::string() : "; column '" + near + "' is not read (did you mean 'time_s'?)"));
  }
  const auto cols = joint_columns(t, names);
  if (t.rows() < 2) throw InputError(head, "a trajectory needs at least 2 rows (time_s, positions)");
  const std::vector<double>& time = t.columns[static_cast<size_t>(tc)];
  for (size_t r = 0; r < t.rows(); ++r) {
    if (time[r] < 0.0) throw InputError(t.where(r), "column 'time_s': " + io::format_double(time[r]) + " s is before t = 0 (the run starts at 0)");
    if (r > 0 && !(time[r] > time[r - 1]))
      throw InputError(t.where(r), "column 'time_s': " + io::format_double(time[r]) + " s does not increase (previous row " +
                                       io::format_double(time[r - 1]) + " s)");
  }
  const bool q_given = !req.q0_rad.empty();
  for (const auto& [c, j] : cols) {
    const std::vector<double>& q = t.columns[static_cast<size_t>(c)];
    const double start = q_given ? task->q0_rad[static_cast<Eigen::Index>(j)] : q.front();
    if (!q_given) task->q0_rad[static_cast<Eigen::Index>(j)] = q.front();
    else if (std::abs(q.front() - start) > 1e-9)
      task->warnings.push_back(req.trajectory + ": joint '" + names[j] + "' starts at " + io::format_number(q.front(), 6) +
                               " rad but --q puts it at " + io::format_number(start, 6) + " rad: the loop first sees a " +
                               io::format_number(q.front() - start, 6) + " rad error");
    analysis::JointProfile p = analysis::table_profile(time, q);
    p.q0_rad = start;
    task->reference.joints[j] = std::move(p);
    task->duration_s = std::max(task->duration_s, time.back());
  }
}

}  // namespace

std::vector<std::string> reference_out_of_range(const io::ArmConfig& cfg, const analysis::ArmReference& reference) {
  std::vector<std::string> out;
  const auto moving = cfg.arm.moving();
  for (size_t j = 0; j < moving.size() && j < reference.joints.size(); ++j) {
    if (!moving[j]->limited) continue;  // a continuous joint, or no range given
    const double lo = moving[j]->min_rad, hi = moving[j]->max_rad;
    const analysis::JointProfile& p = reference.joints[j];
    const std::string range = "outside its range [" + io::format_number(lo, 6) + ", " + io::format_number(hi, 6) + "] rad";
    const std::string who = "joint '" + moving[j]->joint_name + "': the reference ";
    const double end = p.final_rad();
    if (end < lo || end > hi) {
      out.push_back(who + "q_ref = " + io::format_number(end, 6) + " rad is " + range);
      continue;
    }
    // Steps and rest-to-rest moves are monotone: their end is their extreme. A table's knots.
    for (size_t k = 0; k < p.q_rad.size() && k < p.t_s.size(); ++k)
      if (p.q_rad[k] < lo || p.q_rad[k] > hi) {
        out.push_back(who + "reaches q = " + io::format_number(p.q_rad[k], 6) + " rad at t = " + io::format_number(p.t_s[k], 6) +
                      " s, " + range);
        break;
      }
  }
  return out;
}

std::vector<std::string> task_out_of_range(const io::ArmConfig& cfg, const ArmTaskRequest& request) {
  std::vector<std::string> names;
  for (const auto& m : cfg.arm.motors) names.push_back(m.name);
  return reference_out_of_range(cfg, arm_task(names, request).reference);
}

const std::vector<std::string>& move_profile_names() {
  static const std::vector<std::string> k = {analysis::to_string(analysis::ProfileShape::MinimumJerk),
                                             analysis::to_string(analysis::ProfileShape::Trapezoid)};
  return k;
}

size_t joint_index_in(const std::vector<std::string>& names, const std::string& name, const std::string& arg) {
  for (size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return j;
  const std::string hint = io::closest_match(name, names);
  throw InputError("", arg + ": unknown joint '" + name + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                           "; the arm's joints: " + listed(names));
}

ArmTask arm_task(const std::vector<std::string>& names, const ArmTaskRequest& req) {
  const int n = static_cast<int>(names.size());
  ArmTask task;
  task.q0_rad = Eigen::VectorXd::Zero(n);
  if (!req.q0_rad.empty()) {
    if (static_cast<int>(req.q0_rad.size()) != n)
      throw InputError("", "--q: " + std::to_string(req.q0_rad.size()) + " angles for an arm of " + std::to_string(n) +
                               " joints (" + listed(names) + ")");
    for (int j = 0; j < n; ++j) task.q0_rad[j] = req.q0_rad[static_cast<size_t>(j)];
  }
  // --profile shapes a move: minimum-jerk (the default) or trapezoid, not a step or a table.
  analysis::ProfileShape shape = analysis::ProfileShape::MinimumJerk;
  if (!req.profile.empty() && (!analysis::parse_profile_shape(req.profile, &shape) ||
                               (shape != analysis::ProfileShape::MinimumJerk && shape != analysis::ProfileShape::Trapezoid)))
    throw InputError("--profile " + req.profile, "expected minimum-jerk (quintic, the default) or trapezoid");
  if (!req.profile.empty() && req.moves.empty())
    throw InputError("--profile " + req.profile, "shapes the --move references: give it with --move");
  if (!req.trajectory.empty() && (!req.steps.empty() || !req.moves.empty()))
    throw InputError("--trajectory " + req.trajectory, "gives every joint's reference: give it without --step/--move");
  task.reference.joints.resize(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j) task.reference.joints[static_cast<size_t>(j)] = analysis::step_profile(task.q0_rad[j], 0.0);
  if (!req.trajectory.empty()) {
    read_trajectory(names, req, &task);
    return task;
  }
  std::vector<std::string> given(static_cast<size_t>(n));  // the flag that set each joint
  const auto claim = [&](size_t j, const std::string& arg) {
    const bool both_steps = given[j].rfind("--step", 0) == 0 && arg.rfind("--step", 0) == 0;
    if (!given[j].empty())
      throw InputError("", arg + ": joint " + names[j] + (both_steps ? " is stepped twice" : " already has a reference (" + given[j] + ")"));
    given[j] = arg;
  };
  for (const std::string& s : req.steps) {
    const std::string arg = "--step " + s;
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw InputError("", arg + ": expected JOINT=RAD (e.g. --step " + names.front() + "=0.5)");
    const size_t j = joint_index_in(names, io::trim(s.substr(0, eq)), arg);
    const double v = finite_number(s.substr(eq + 1), arg, "RAD");
    claim(j, arg);
    task.reference.joints[j] = analysis::step_profile(task.q0_rad[static_cast<Eigen::Index>(j)], v);
  }
  for (const std::string& s : req.moves) {
    const std::string arg = "--move " + s;
    const auto eq = s.find('='), colon = s.find(':', eq == std::string::npos ? 0 : eq);
    if (eq == std::string::npos || colon == std::string::npos)
      throw InputError("", arg + ": expected JOINT=DELTA_RAD:DURATION_S (e.g. --move " + names.front() + "=1:1)");
    const size_t j = joint_index_in(names, io::trim(s.substr(0, eq)), arg);
    const double D = finite_number(s.substr(eq + 1, colon - eq - 1), arg, "DELTA_RAD");
    const double T = finite_number(s.substr(colon + 1), arg, "DURATION_S");
    if (!(T > 0.0)) throw InputError("", arg + ": the duration " + io::format_double(T) + " s should be > 0");
    claim(j, arg);
    const double q0 = task.q0_rad[static_cast<Eigen::Index>(j)];
    task.reference.joints[j] = shape == analysis::ProfileShape::Trapezoid ? analysis::trapezoid_profile(q0, D, T) : analysis::minimum_jerk_profile(q0, D, T);
    task.duration_s = std::max(task.duration_s, T);
  }
  return task;
}

}  // namespace jointdyn::pipeline
