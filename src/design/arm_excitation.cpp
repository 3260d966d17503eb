// jointdyn/design/arm_excitation.cpp: Fourier-series exciting trajectories (design/arm_excitation.hpp).
#include "design/arm_excitation.hpp"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <random>

#include "design/nlopt_backend.hpp"

namespace jointdyn::design {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kDense = 400;  // samples per period for the limits

// Coefficients of the free vector (a_j2..a_jK, b_j2..b_jK per joint), rest at t = 0, made feasible.
ExcitationResult trajectory(const std::vector<double>& x, int n, int K, double f,
                            const std::vector<std::pair<double, double>>& lim, const ExcitationOptions& o) {
  ExcitationResult r;
  r.base_frequency_Hz = f;
  r.a.setZero(n, K), r.b.setZero(n, K), r.c.setZero(n);
  const double w = 2.0 * kPi * f;
  for (int j = 0; j < n; ++j) {
    for (int l = 2; l <= K; ++l) {
      r.a(j, l - 1) = x[static_cast<size_t>(j * 2 * (K - 1) + (l - 2))];
      r.b(j, l - 1) = x[static_cast<size_t>(j * 2 * (K - 1) + (K - 1) + (l - 2))];
      r.a(j, 0) -= r.a(j, l - 1);
      r.b(j, 0) -= l * r.b(j, l - 1);
    }
    double lo = INFINITY, hi = -INFINITY, vmax = 0.0, amax = 0.0;
    for (int k = 0; k < kDense; ++k) {
      const double t = k / (kDense * f);
      double q = 0.0, v = 0.0, acc = 0.0;
      for (int l = 1; l <= K; ++l) {
        const double s = std::sin(l * w * t), c = std::cos(l * w * t);
        q += (r.a(j, l - 1) * s - r.b(j, l - 1) * c) / (l * w);
        v += r.a(j, l - 1) * c + r.b(j, l - 1) * s;
        acc += l * w * (-r.a(j, l - 1) * s + r.b(j, l - 1) * c);
      }
      lo = std::min(lo, q), hi = std::max(hi, q), vmax = std::max(vmax, std::abs(v)), amax = std::max(amax, std::abs(acc));
    }
    const double half_range = 0.95 * 0.5 * (lim[static_cast<size_t>(j)].second - lim[static_cast<size_t>(j)].first);
    // (the peaks between the dense samples: 1 % margin on the speed and acceleration limits)
    double s = std::min({half_range / std::max(0.5 * (hi - lo), 1e-300), 0.99 * o.max_velocity_rad_s / std::max(vmax, 1e-300),
                         0.99 * o.max_acceleration_rad_s2 / std::max(amax, 1e-300)});
    if (!std::isfinite(s)) s = 0.0;
    r.a.row(j) *= s, r.b.row(j) *= s;
    r.c[j] = 0.5 * (lim[static_cast<size_t>(j)].first + lim[static_cast<size_t>(j)].second) - s * 0.5 * (hi + lo);
  }
  return r;
}

double condition(const model::ArmRegressor& reg, const model::BaseParameters& base, const ExcitationResult& tr, int points) {
  const int n = reg.dof();
  Eigen::MatrixXd W(static_cast<Eigen::Index>(points) * n, base.count());
  Eigen::MatrixXd Y(n, reg.num_parameters());
  Eigen::VectorXd q, qd, qdd;
  for (int k = 0; k < points; ++k) {
    tr.state((k + 0.5) / (points * tr.base_frequency_Hz), &q, &qd, &qdd);
    reg.compute(q, qd, qdd, Y);
    W.middleRows(static_cast<Eigen::Index>(k) * n, n) = base.base_columns(Y);
  }
  const Eigen::VectorXd sv = Eigen::BDCSVD<Eigen::MatrixXd>(W).singularValues();
  return sv[sv.size() - 1] > 0.0 ? sv[0] / sv[sv.size() - 1] : INFINITY;
}

}  // namespace

void ExcitationResult::state(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd) const {
  const Eigen::Index n = a.rows(), K = a.cols();
  const double w = 2.0 * kPi * base_frequency_Hz;
  *q = c, qd->setZero(n), qdd->setZero(n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index l = 1; l <= K; ++l) {
      const double s = std::sin(l * w * t), co = std::cos(l * w * t);
      (*q)[j] += (a(j, l - 1) * s - b(j, l - 1) * co) / (l * w);
      (*qd)[j] += a(j, l - 1) * co + b(j, l - 1) * s;
      (*qdd)[j] += l * w * (-a(j, l - 1) * s + b(j, l - 1) * co);
    }
}

bool ExcitationOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (harmonics < 2 || harmonics > 50) return fail("harmonics should be in 2..50");
  if (!(base_frequency_Hz > 0.0 && std::isfinite(base_frequency_Hz))) return fail("base frequency should be > 0");
  if (!(max_velocity_rad_s > 0.0) || !(max_acceleration_rad_s2 > 0.0)) return fail("velocity and acceleration limits should be > 0");
  if (points < 2 || max_evals < 1) return fail("points should be >= 2 and max_evals >= 1");
  return true;
}

ExcitationResult optimize_excitation(const model::ArmRegressor& reg, const model::BaseParameters& base,
                                     const std::vector<std::pair<double, double>>& limits, const ExcitationOptions& o) {
  const int n = reg.dof(), K = o.harmonics;
  const size_t nx = static_cast<size_t>(n * 2 * (K - 1));
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x0(nx);
  for (double& v : x0) v = u(rng);
  ExcitationResult start = trajectory(x0, n, K, o.base_frequency_Hz, limits, o);
  const double cond0 = condition(reg, base, start, o.points);
  int evals = 0;
  // The best point seen is kept: on this non-smooth objective COBYLA's last point can be worse.
  std::vector<double> best = x0;
  double best_f = std::isfinite(cond0) ? std::log10(cond0) : 300.0;
  const detail::Fn objective = [&](const std::vector<double>& x) {
    ++evals;
    const double c = condition(reg, base, trajectory(x, n, K, o.base_frequency_Hz, limits, o), o.points);
    const double v = std::isfinite(c) ? std::log10(c) : 300.0;
    if (v < best_f) best_f = v, best = x;
    return v;
  };
  detail::NloptSettings s;
  s.algorithm = "LN_COBYLA";
  s.max_evals = o.max_evals;
  s.xtol_abs = 1e-6;
  s.initial_step = 0.3;
  const detail::NloptOutcome out =
      detail::run_nlopt(s, std::vector<double>(nx, -1.0), std::vector<double>(nx, 1.0), x0, objective, {});
  ExcitationResult r;
  if (!out.failure.empty() || !out.error.empty() || out.x.size() != nx) {
    r = start;
    r.message = "the search failed: " + (out.failure.empty() ? out.error : out.failure);
  } else {
    r = trajectory(best, n, K, o.base_frequency_Hz, limits, o);
    r.ok = true;
    r.evaluation_limit = out.result == 5;  // NLOPT_MAXEVAL_REACHED
    r.message = r.evaluation_limit ? "stopped at the evaluation limit (NLOPT_MAXEVAL_REACHED); the best trajectory found"
                                   : out.result_name;
  }
  r.condition_number = condition(reg, base, r, o.points);
  r.initial_condition_number = cond0;
  r.evaluations = evals;
  return r;
}

}  // namespace jointdyn::design
