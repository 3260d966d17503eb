// jointdyn/analysis/arm_simulation_figures.cpp: the figures of a run (analysis/arm_simulation.hpp):
// step and tracking figures of a joint, what the run asked of its drive, the coupling torque ratio.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "analysis/arm_simulation.hpp"

namespace jointdyn::analysis {
namespace {
double sign(double v) { return (v > 0.0) - (v < 0.0); }
}  // namespace

StepFigures step_figures(const std::vector<double>& t_s, const Eigen::VectorXd& q, double q0, double q_ref) {
  StepFigures f;
  const Eigen::Index N = q.size();
  if (N == 0) return f;
  f.max_error_rad = (q.array() - q_ref).abs().maxCoeff();
  const double step = q_ref - q0;
  if (step == 0.0) return f;
  const double over = ((q.array() - q_ref) * sign(step)).maxCoeff();
  f.overshoot_pct = 100.0 * std::max(0.0, over) / std::abs(step);
  const double band = 0.02 * std::abs(step);
  Eigen::Index last_out = -1;
  for (Eigen::Index k = N - 1; k >= 0; --k)
    if (std::abs(q[k] - q_ref) > band) {
      last_out = k;
      break;
    }
  if (last_out == N - 1) f.settling_s = std::numeric_limits<double>::infinity();
  else f.settling_s = last_out < 0 ? t_s.front() : t_s[static_cast<size_t>(last_out + 1)];
  return f;
}

TrackingFigures tracking_figures(const ArmTrajectory& tr, int j, const JointProfile& profile) {
  TrackingFigures f;
  f.move_rad = profile.move_size_rad();
  if (tr.samples() == 0) return f;
  const Eigen::VectorXd e = (tr.q_ref_rad.col(j) - tr.q_rad.col(j)).cwiseAbs();
  f.max_error_rad = e.maxCoeff();
  f.end_error_rad = e[e.size() - 1];
  if (f.move_rad > 0.0) {
    f.max_error_pct = 100.0 * f.max_error_rad / f.move_rad;
    f.end_error_pct = 100.0 * f.end_error_rad / f.move_rad;
  }
  return f;
}

DriveFigures drive_figures(const ArmTrajectory& tr, int j, double gear, const model::DriveLimits& lim) {
  DriveFigures f;
  const size_t N = tr.samples();
  if (N == 0) return f;
  f.peak_voltage_V = tr.V_V.col(j).cwiseAbs().maxCoeff();
  f.peak_command_V = tr.V_command_V.col(j).cwiseAbs().maxCoeff();
  f.peak_current_A = tr.i_A.col(j).cwiseAbs().maxCoeff();
  f.peak_motor_speed_rad_s = std::abs(gear) * tr.qd_rad_s.col(j).cwiseAbs().maxCoeff();
  const double T = tr.t_s.back() - tr.t_s.front();
  std::vector<double> i2dt(N, 0.0);  // int_0^t_k i^2 dt, trapezoidal
  for (size_t k = 1; k < N; ++k) {
    const double a = tr.i_A(static_cast<Eigen::Index>(k - 1), j), b = tr.i_A(static_cast<Eigen::Index>(k), j);
    i2dt[k] = i2dt[k - 1] + 0.5 * (a * a + b * b) * (tr.t_s[k] - tr.t_s[k - 1]);
  }
  f.rms_current_A = T > 0.0 ? std::sqrt(i2dt.back() / T) : f.peak_current_A;
  long saturated = 0;
  for (size_t k = 0; k < N; ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    const double Vc = tr.V_command_V(r, j);
    if (std::abs(tr.V_V(r, j) - Vc) > 1e-9 * (1.0 + std::abs(Vc))) {
      if (saturated++ == 0) f.first_saturated_s = tr.t_s[k];
    }
    const double Ic = lim.continuous_current_A;
    if (std::isnan(f.rms_budget_spent_s) && model::DriveLimits::given(Ic) && i2dt[k] > Ic * Ic * T && T > 0.0)
      f.rms_budget_spent_s = tr.t_s[k];
    const double w = std::abs(gear * tr.qd_rad_s(r, j));
    if (std::isnan(f.speed_exceeded_s) && model::DriveLimits::given(lim.max_motor_speed_rad_s) && w > lim.max_motor_speed_rad_s)
      f.speed_exceeded_s = tr.t_s[k];
  }
  f.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(N);
  return f;
}

double coupling_torque_ratio_max(const ArmTrajectory& tr, int j) {
  if (tr.coupling_Nm.rows() == 0) return std::numeric_limits<double>::quiet_NaN();
  const double num = tr.coupling_Nm.col(j).cwiseAbs().maxCoeff();
  const double den = tr.own_inertia_Nm.col(j).cwiseAbs().maxCoeff();
  if (den > 0.0) return num / den;
  return num > 0.0 ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace jointdyn::analysis
