// jointdyn/design/drive_limits.cpp: the gear-ratio interval of a joint's drive for a task.
#include "design/drive_limits.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

#include "core/format.hpp"

namespace jointdyn::design {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string g4(double v) { return core::format_g(v, 4); }

// The task's samples in the form i(n) = (a / n + n b + c) / Kt, di/dt(n) = (a' / n + n b') / Kt.
struct Prepared {
  std::vector<double> a, b, c, da, db, qd, w;  // w: trapezoid weights / T
  double qd_max = 0.0, hold_Nm = 0.0;
};

std::vector<double> derivative(const std::vector<double>& t, const std::vector<double>& y) {
  const size_t N = t.size();
  std::vector<double> d(N, 0.0);
  for (size_t k = 0; k < N; ++k) {
    const size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == N ? k : k + 1;
    d[k] = (y[hi] - y[lo]) / (t[hi] - t[lo]);
  }
  return d;
}

Prepared prepare(const DriveMotor& m, const JointTask& task) {
  const size_t N = task.t_s.size();
  assert(N >= 2 && task.qd_rad_s.size() == N && task.qdd_rad_s2.size() == N && task.tau_Nm.size() == N);
  Prepared p;
  p.a = task.tau_Nm;
  p.b.resize(N);
  p.c.resize(N);
  p.w.assign(N, 0.0);
  p.qd = task.qd_rad_s;
  for (size_t k = 0; k < N; ++k) {
    const double v = task.qd_rad_s[k];
    p.b[k] = m.Jm_kg_m2 * task.qdd_rad_s2[k] + m.Bm_Nms_per_rad * v;
    p.c[k] = m.Tc_Nm * static_cast<double>((v > 0.0) - (v < 0.0));
    p.qd_max = std::max(p.qd_max, std::abs(v));
  }
  const double T = task.t_s.back() - task.t_s.front();
  for (size_t k = 0; k + 1 < N; ++k) {
    const double h = 0.5 * (task.t_s[k + 1] - task.t_s[k]) / T;
    p.w[k] += h;
    p.w[k + 1] += h;
  }
  p.da = derivative(task.t_s, p.a);
  p.db = derivative(task.t_s, p.b);
  p.hold_Nm = std::abs(task.holding_torque_Nm);
  return p;
}

TaskDemand demand(const DriveMotor& m, const Prepared& p, double n) {
  TaskDemand d;
  d.gear_ratio = n;
  double i2 = 0.0;
  for (size_t k = 0; k < p.a.size(); ++k) {
    const double i = (p.a[k] / n + n * p.b[k] + p.c[k]) / m.Kt_Nm_per_A;
    const double di = (p.da[k] / n + n * p.db[k]) / m.Kt_Nm_per_A;
    const double V = m.R_ohm * i + m.L_H * di + n * m.Ke_V_s_per_rad * p.qd[k];
    d.peak_current_A = std::max(d.peak_current_A, std::abs(i));
    d.peak_voltage_V = std::max(d.peak_voltage_V, std::abs(V));
    i2 += p.w[k] * i * i;
  }
  d.rms_current_A = std::sqrt(i2);
  d.peak_motor_speed_rad_s = n * p.qd_max;
  d.holding_current_A = p.hold_Nm / (n * m.Kt_Nm_per_A);
  return d;
}

// The checked limits: name, the demand's value, the allowed value.
struct Limit {
  const char* name;
  double TaskDemand::*value;
  double allowed;
};

std::vector<Limit> checked_limits(const model::DriveLimits& lim, double headroom) {
  std::vector<Limit> out;
  const auto given = model::DriveLimits::given;
  if (given(lim.peak_current_A)) out.push_back({"peak_current", &TaskDemand::peak_current_A, lim.peak_current_A});
  if (given(lim.continuous_current_A)) out.push_back({"rms_current", &TaskDemand::rms_current_A, lim.continuous_current_A});
  if (given(lim.supply_voltage_V))
    out.push_back({"voltage", &TaskDemand::peak_voltage_V, (1.0 - headroom) * lim.supply_voltage_V});
  if (given(lim.max_motor_speed_rad_s))
    out.push_back({"motor_speed", &TaskDemand::peak_motor_speed_rad_s, lim.max_motor_speed_rad_s});
  if (given(lim.continuous_current_A))
    out.push_back({"holding_current", &TaskDemand::holding_current_A, lim.continuous_current_A});
  return out;
}

class Search {
 public:
  Search(const DriveMotor& m, const Prepared& p, std::vector<Limit> limits) : m_(m), p_(p), limits_(std::move(limits)) {}
  //! Excess of limit j at n (j < 0: the largest over all).
  double excess(double n, int j = -1) const { return excess_of(demand(m_, p_, n), j); }
  double excess_of(const TaskDemand& d, int j) const {
    if (j >= 0) return d.*limits_[static_cast<size_t>(j)].value / limits_[static_cast<size_t>(j)].allowed - 1.0;
    double e = -kInf;
    for (const Limit& l : limits_) e = std::max(e, d.*l.value / l.allowed - 1.0);
    return e;
  }
  //! The most violated limit at n.
  std::string worst(double n) const {
    const TaskDemand d = demand(m_, p_, n);
    double e = -kInf;
    std::string w;
    for (const Limit& l : limits_)
      if (d.*l.value / l.allowed - 1.0 > e) {
        e = d.*l.value / l.allowed - 1.0;
        w = l.name;
      }
    return w;
  }
  //! Bisection (in log n) between a feasible and an infeasible n for limit j (-1: all); returns
  //! the feasible end, *outside the infeasible one.
  double edge(double ok, double bad, int j, double* outside) const {
    for (int it = 0; it < 200 && std::abs(bad / ok - 1.0) > 1e-13; ++it) {
      const double mid = std::sqrt(ok * bad);
      (excess(mid, j) <= 0.0 ? ok : bad) = mid;
    }
    *outside = bad;
    return ok;
  }
  const std::vector<Limit>& limits() const { return limits_; }
  TaskDemand at(double n) const { return demand(m_, p_, n); }

 private:
  const DriveMotor& m_;
  const Prepared& p_;
  std::vector<Limit> limits_;
};

// The feasible runs of limit j (-1: all) on the grid: [first index, last index] pairs.
std::vector<std::pair<size_t, size_t>> runs(const std::vector<double>& e) {
  std::vector<std::pair<size_t, size_t>> r;
  for (size_t k = 0; k < e.size(); ++k) {
    if (e[k] > 0.0) continue;
    if (r.empty() || r.back().second + 1 != k) r.push_back({k, k});
    else r.back().second = k;
  }
  return r;
}

// Golden-section search of min excess(n) in log n over [a, b].
double golden_min(const Search& s, double a, double b) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double la = std::log(a), lb = std::log(b);
  for (int it = 0; it < 100 && lb - la > 1e-12; ++it) {
    const double l1 = lb - phi * (lb - la), l2 = la + phi * (lb - la);
    if (s.excess(std::exp(l1)) <= s.excess(std::exp(l2))) lb = l2;
    else la = l1;
  }
  return std::exp(0.5 * (la + lb));
}

std::string pct(double excess) { return (excess >= 0 ? "+" : "") + g4(100.0 * excess) + " %"; }

void explain_none(const Search& s, GearInterval* g) {
  std::string m = "no gear ratio meets every limit:";
  for (const LimitRange& r : g->alone) {
    if (std::isnan(r.lo)) m += " " + r.limit + " alone is never met (at best " + pct(r.best_excess) + ");";
  }
  for (const LimitCheck& c : g->at_closest) {
    if (c.excess <= 0.0) continue;
    const auto it = std::find_if(g->alone.begin(), g->alone.end(), [&](const LimitRange& r) { return r.limit == c.limit; });
    if (it != g->alone.end() && !std::isnan(it->lo)) m += " " + c.limit + " needs n in [" + g4(it->lo) + ", " + g4(it->hi) + "];";
  }
  m += " closest n = " + g4(g->closest_n) + ":";
  for (const LimitCheck& c : g->at_closest)
    if (c.excess > 0.0) m += " " + c.limit + " " + g4(c.value) + " > " + g4(c.allowed) + " (" + pct(c.excess) + ")";
  (void)s;
  g->message = m;
}

}  // namespace

bool GearSearchOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(voltage_headroom >= 0.0 && voltage_headroom < 1.0)) return fail("voltage_headroom: need 0 <= headroom < 1");
  if (!(n_lo > 0.0 && n_hi > n_lo && std::isfinite(n_hi))) return fail("n_lo, n_hi: need 0 < n_lo < n_hi < inf");
  if (!(points_per_decade >= 2 && points_per_decade <= 100000)) return fail("points_per_decade: need 2..100000");
  return true;
}

DriveMotor drive_motor(const model::JointParams& j, double coulomb_link_Nm) {
  DriveMotor m;
  m.R_ohm = j.resistance_ohm;
  m.L_H = j.inductance_H;
  m.Kt_Nm_per_A = j.torque_constant_Nm_per_A;
  m.Ke_V_s_per_rad = j.back_emf_V_s_per_rad;
  m.Jm_kg_m2 = j.motor_inertia_kg_m2;
  m.Bm_Nms_per_rad = j.motor_damping_Nms_per_rad;
  m.Tc_Nm = j.gear_ratio > 0.0 ? coulomb_link_Nm / j.gear_ratio : 0.0;
  return m;
}

TaskDemand task_demand(const DriveMotor& motor, const JointTask& task, double n) {
  return demand(motor, prepare(motor, task), n);
}

const std::vector<std::string>& drive_limit_names() {
  static const std::vector<std::string> k = {"peak_current", "rms_current", "voltage", "motor_speed", "holding_current"};
  return k;
}

GearInterval gear_interval(const DriveMotor& motor, const model::DriveLimits& limits, const JointTask& task,
                           const GearSearchOptions& o) {
  assert(o.IsValid(nullptr));
  const Prepared p = prepare(motor, task);
  const Search s(motor, p, checked_limits(limits, o.voltage_headroom));
  GearInterval g;
  g.checked = !s.limits().empty();
  const int N = static_cast<int>(std::ceil(std::log10(o.n_hi / o.n_lo) * o.points_per_decade)) + 1;
  std::vector<double> n(static_cast<size_t>(N)), all(static_cast<size_t>(N));
  for (int k = 0; k < N; ++k) n[static_cast<size_t>(k)] = o.n_lo * std::pow(o.n_hi / o.n_lo, static_cast<double>(k) / (N - 1));
  if (!g.checked) {
    g.feasible = true;
    g.n_min = o.n_lo;
    g.n_max = o.n_hi;
    g.binding_min = g.binding_max = "search range";
    g.runs = 1;
    g.message = "no drive limits given: every ratio in the search range passes (unchecked)";
    return g;
  }
  std::vector<TaskDemand> grid(n.size());
  for (size_t k = 0; k < n.size(); ++k) {
    grid[k] = s.at(n[k]);
    all[k] = s.excess_of(grid[k], -1);
  }
  // Each limit alone.
  for (size_t j = 0; j < s.limits().size(); ++j) {
    LimitRange r;
    r.limit = s.limits()[j].name;
    std::vector<double> e(n.size());
    for (size_t k = 0; k < n.size(); ++k) e[k] = s.excess_of(grid[k], static_cast<int>(j));
    r.best_excess = *std::min_element(e.begin(), e.end());
    const auto rr = runs(e);
    double outside = 0.0;
    if (!rr.empty()) {
      r.lo = rr.front().first == 0 ? n.front() : s.edge(n[rr.front().first], n[rr.front().first - 1], static_cast<int>(j), &outside);
      r.hi = rr.back().second + 1 == n.size() ? n.back()
                                              : s.edge(n[rr.back().second], n[rr.back().second + 1], static_cast<int>(j), &outside);
    }
    g.alone.push_back(r);
  }
  const auto rr = runs(all);
  g.runs = static_cast<int>(rr.size());
  if (!rr.empty()) {
    const auto widest = *std::max_element(rr.begin(), rr.end(), [](const auto& a, const auto& b) {
      return a.second - a.first < b.second - b.first;
    });
    double outside = 0.0;
    g.feasible = true;
    if (widest.first == 0) {
      g.n_min = n.front();
      g.binding_min = "search range";
    } else {
      g.n_min = s.edge(n[widest.first], n[widest.first - 1], -1, &outside);
      g.binding_min = s.worst(outside);
    }
    if (widest.second + 1 == n.size()) {
      g.n_max = n.back();
      g.binding_max = "search range";
    } else {
      g.n_max = s.edge(n[widest.second], n[widest.second + 1], -1, &outside);
      g.binding_max = s.worst(outside);
    }
    // An end no limit sets is the search's own bound: say so, not as if it were a limit of the drive.
    const bool free_lo = g.binding_min == "search range", free_hi = g.binding_max == "search range";
    g.message = "n in [" + g4(g.n_min) + ", " + g4(g.n_max) + "]: " +
                (free_lo ? "no drive limit sets the lower end (searched from n = " + g4(g.n_min) + ")"
                         : g.binding_min + " sets the lower end") +
                (free_hi ? ", no drive limit the upper (searched to n = " + g4(g.n_max) + ")" : ", " + g.binding_max + " the upper") +
                (g.runs > 1 ? " (the widest of " + std::to_string(g.runs) + " feasible runs)" : "");
    return g;
  }
  const size_t k = static_cast<size_t>(std::min_element(all.begin(), all.end()) - all.begin());
  g.closest_n = golden_min(s, n[k == 0 ? 0 : k - 1], n[std::min(k + 1, n.size() - 1)]);
  const TaskDemand d = s.at(g.closest_n);
  for (const Limit& l : s.limits()) g.at_closest.push_back({l.name, d.*l.value, l.allowed, d.*l.value / l.allowed - 1.0});
  explain_none(s, &g);
  return g;
}

std::vector<JointTask> task_link_torques(const model::RigidBodyDynamics& arm, const analysis::ArmReference& ref,
                                         double duration_s, double dt_s, bool gravity, const std::vector<double>& holding_Nm) {
  const int n = arm.dof();
  assert(ref.dof() == n && duration_s > 0.0 && dt_s > 0.0);
  const long K = std::max(1L, std::lround(duration_s / dt_s));
  std::vector<JointTask> out(static_cast<size_t>(n));
  Eigen::VectorXd q, qd, qdd, c(n), g = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd M(n, n);
  std::vector<double> g_max(static_cast<size_t>(n), 0.0);
  for (long k = 0; k <= K; ++k) {
    const double t = duration_s * static_cast<double>(k) / static_cast<double>(K);
    ref.sample(t, &q, &qd, &qdd);
    arm.mass_matrix(q, M);
    arm.coriolis(q, qd, c);
    if (gravity) arm.gravity(q, g);
    const Eigen::VectorXd tau = M * qdd + c + g;
    for (int j = 0; j < n; ++j) {
      JointTask& jt = out[static_cast<size_t>(j)];
      jt.t_s.push_back(t);
      jt.qd_rad_s.push_back(qd[j]);
      jt.qdd_rad_s2.push_back(qdd[j]);
      jt.tau_Nm.push_back(tau[j]);
      g_max[static_cast<size_t>(j)] = std::max(g_max[static_cast<size_t>(j)], std::abs(g[j]));
    }
  }
  for (int j = 0; j < n; ++j)
    out[static_cast<size_t>(j)].holding_torque_Nm =
        static_cast<size_t>(j) < holding_Nm.size() ? holding_Nm[static_cast<size_t>(j)] : g_max[static_cast<size_t>(j)];
  return out;
}

}  // namespace jointdyn::design
