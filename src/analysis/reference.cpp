// jointdyn/analysis/reference.cpp: step, minimum-jerk, trapezoid and spline references.
#include "analysis/reference.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace jointdyn::analysis {
namespace {

ReferencePoint minimum_jerk_at(const JointProfile& p, double t) {
  const double T = p.duration_s, D = p.delta_rad;
  if (t <= 0.0) return {p.q0_rad, 0.0, 0.0};
  if (t >= T) return {p.q0_rad + D, 0.0, 0.0};
  const double s = t / T, s2 = s * s, s3 = s2 * s;
  return {p.q0_rad + D * s3 * (10.0 - 15.0 * s + 6.0 * s2), D / T * 30.0 * s2 * (1.0 - 2.0 * s + s2),
          D / (T * T) * 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2)};
}

ReferencePoint trapezoid_at(const JointProfile& p, double t) {
  const double T = p.duration_s, D = p.delta_rad, Ta = p.accel_fraction * T;
  const double v = D / (T - Ta), a = v / Ta;
  if (t <= 0.0) return {p.q0_rad, 0.0, 0.0};
  if (t >= T) return {p.q0_rad + D, 0.0, 0.0};
  if (t < Ta) return {p.q0_rad + 0.5 * a * t * t, a * t, a};
  if (t <= T - Ta) return {p.q0_rad + 0.5 * a * Ta * Ta + v * (t - Ta), v, 0.0};
  const double r = T - t;
  return {p.q0_rad + D - 0.5 * a * r * r, a * r, -a};
}

ReferencePoint table_at(const JointProfile& p, double t) {
  const auto& x = p.t_s;
  const auto& y = p.q_rad;
  const auto& m = p.m_rad_s2;
  if (t <= x.front()) return {y.front(), 0.0, 0.0};
  if (t >= x.back()) return {y.back(), 0.0, 0.0};
  const size_t k = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), t) - x.begin()) - 1;
  const double h = x[k + 1] - x[k], a = (x[k + 1] - t) / h, b = (t - x[k]) / h;
  // S(t) = a y_k + b y_k+1 + ((a^3 - a) m_k + (b^3 - b) m_k+1) h^2 / 6
  const double q = a * y[k] + b * y[k + 1] + ((a * a * a - a) * m[k] + (b * b * b - b) * m[k + 1]) * h * h / 6.0;
  const double qd = (y[k + 1] - y[k]) / h - (3.0 * a * a - 1.0) * h / 6.0 * m[k] + (3.0 * b * b - 1.0) * h / 6.0 * m[k + 1];
  const double qdd = a * m[k] + b * m[k + 1];
  return {q, qd, qdd};
}

}  // namespace

const char* to_string(ProfileShape s) {
  switch (s) {
    case ProfileShape::Step: return "step";
    case ProfileShape::MinimumJerk: return "minimum-jerk";
    case ProfileShape::Trapezoid: return "trapezoid";
    case ProfileShape::Table: return "table";
  }
  return "?";
}
bool parse_profile_shape(const std::string& word, ProfileShape* out) {
  for (ProfileShape s : {ProfileShape::Step, ProfileShape::MinimumJerk, ProfileShape::Trapezoid, ProfileShape::Table})
    if (word == to_string(s)) return *out = s, true;
  return false;
}

ReferencePoint JointProfile::at(double t) const {
  switch (shape) {
    case ProfileShape::Step: return {q0_rad + delta_rad, 0.0, 0.0};
    case ProfileShape::MinimumJerk: return minimum_jerk_at(*this, t);
    case ProfileShape::Trapezoid: return trapezoid_at(*this, t);
    case ProfileShape::Table: return table_at(*this, t);
  }
  return {};
}

double JointProfile::move_size_rad() const {
  if (shape != ProfileShape::Table) return std::abs(delta_rad);
  // Peak to peak, the start included: a periodic trajectory back at its start still has a size.
  double lo = q0_rad, hi = q0_rad;
  for (double q : q_rad) lo = std::min(lo, q), hi = std::max(hi, q);
  return hi - lo;
}

JointProfile step_profile(double q0, double delta) {
  JointProfile p;
  p.q0_rad = q0;
  p.delta_rad = delta;
  return p;
}

JointProfile minimum_jerk_profile(double q0, double delta, double T) {
  assert(T > 0.0);
  JointProfile p = step_profile(q0, delta);
  p.shape = ProfileShape::MinimumJerk;
  p.duration_s = T;
  return p;
}

JointProfile trapezoid_profile(double q0, double delta, double T, double f) {
  assert(T > 0.0 && f > 0.0 && f <= 0.5);
  JointProfile p = minimum_jerk_profile(q0, delta, T);
  p.shape = ProfileShape::Trapezoid;
  p.accel_fraction = f;
  return p;
}

JointProfile table_profile(std::vector<double> t, std::vector<double> q) {
  assert(t.size() >= 2 && t.size() == q.size());
  const size_t N = t.size();
  JointProfile p;
  p.shape = ProfileShape::Table;
  p.q0_rad = q.front();
  p.delta_rad = q.back() - q.front();
  p.duration_s = t.back();
  // Natural spline: m_0 = m_N-1 = 0; tridiagonal (Thomas) solve for the inner m_k.
  std::vector<double> m(N, 0.0), c(N, 0.0), d(N, 0.0);
  for (size_t k = 1; k + 1 < N; ++k) {
    const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
    const double diag = 2.0 * (h0 + h1), rhs = 6.0 * ((q[k + 1] - q[k]) / h1 - (q[k] - q[k - 1]) / h0);
    const double den = diag - h0 * c[k - 1];
    c[k] = h1 / den;
    d[k] = (rhs - h0 * d[k - 1]) / den;
  }
  for (size_t k = N - 2; k >= 1; --k) {
    m[k] = d[k] - c[k] * m[k + 1];
    if (k == 1) break;
  }
  p.t_s = std::move(t);
  p.q_rad = std::move(q);
  p.m_rad_s2 = std::move(m);
  return p;
}

void ArmReference::sample(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd) const {
  const int n = dof();
  q->resize(n);
  qd->resize(n);
  qdd->resize(n);
  for (int j = 0; j < n; ++j) {
    const ReferencePoint r = joints[static_cast<size_t>(j)].at(t);
    (*q)[j] = r.q_rad;
    (*qd)[j] = r.qd_rad_s;
    (*qdd)[j] = r.qdd_rad_s2;
  }
}

Eigen::VectorXd ArmReference::final_rad() const {
  Eigen::VectorXd f(dof());
  for (int j = 0; j < dof(); ++j) f[j] = joints[static_cast<size_t>(j)].final_rad();
  return f;
}

bool ArmReference::steps_only() const {
  return std::all_of(joints.begin(), joints.end(), [](const JointProfile& p) { return p.shape == ProfileShape::Step; });
}

ArmReference step_reference(const Eigen::VectorXd& q0, const Eigen::VectorXd& q_ref) {
  ArmReference r;
  for (Eigen::Index j = 0; j < q0.size(); ++j) r.joints.push_back(step_profile(q0[j], q_ref[j] - q0[j]));
  return r;
}

}  // namespace jointdyn::analysis
