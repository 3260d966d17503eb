// jointdyn/pipeline/arm_task.cpp: --step / --move / --trajectory -> analysis::ArmReference.
#include "pipeline/arm_task.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/data/csv_table.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"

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

// The joint columns of a trajectory file: table column -> joint index.
std::vector<std::pair<int, size_t>> joint_columns(const io::CsvTable& t, const std::vector<std::string>& names) {
  const std::string suffix = "_position_rad";
  std::vector<std::pair<int, size_t>> cols;
  for (size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    if (h.size() <= suffix.size() || h.compare(h.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const std::string stem = h.substr(0, h.size() - suffix.size());
    size_t j = 0;
    while (j < names.size() && names[j] != stem) ++j;
    if (j < names.size()) {
      cols.push_back({static_cast<int>(c), j});
      continue;
    }
    // `arm --simulate --out` writes <joint>_independent_position_rad beside it: not a reference.
    const std::string ind = "_independent";
    if (stem.size() > ind.size() && stem.compare(stem.size() - ind.size(), ind.size(), ind) == 0) continue;
    const std::string hint = io::closest_match(stem, names);
    throw InputError(t.path + ":" + std::to_string(t.header_line), "column '" + h + "': no joint '" + stem + "' in the arm" +
                                                                      (hint.empty() ? "" : " (did you mean '" + hint + suffix + "'?)") +
                                                                      "; the arm's joints: " + listed(names));
  }
  if (cols.empty())
    throw InputError(t.path + ":" + std::to_string(t.header_line),
                     "no <joint>_position_rad column (expected e.g. time_s," + names.front() + "_position_rad; joints: " +
                         listed(names) + ")");
  return cols;
}

void read_trajectory(const std::vector<std::string>& names, const ArmTaskRequest& req, ArmTask* task) {
  const io::CsvTable t = io::read_csv(req.trajectory);
  const int tc = t.find("time_s");
  const std::string head = t.path + ":" + std::to_string(t.header_line);
  if (tc < 0) throw InputError(head, "no 'time_s' column (the trajectory's time [s], from 0, increasing)");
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
