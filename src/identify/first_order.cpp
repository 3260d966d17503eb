// jointdyn/identify/first_order.cpp
#include "identify/first_order.hpp"

#include "analysis/fit_metrics.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace jointdyn::identify {
namespace {
struct Eval {
  double sse = 0.0;
  Eigen::MatrixXd J;  // residual Jacobian (rows: samples of all records)
  Eigen::VectorXd r;
};

// Parameters p = [alpha, tau, y0_1, ..., y0_R].
Eval evaluate(const std::vector<Measurement>& recs, const Eigen::VectorXd& p, bool jac, bool foh) {
  size_t n = 0;
  for (const auto& m : recs) n += m.size();
  Eval e;
  e.r.resize(static_cast<long>(n));
  if (jac) e.J = Eigen::MatrixXd::Zero(static_cast<long>(n), p.size());
  const double alpha = p(0), tau = p(1);
  long row = 0;
  for (size_t ri = 0; ri < recs.size(); ++ri) {
    const auto& m = recs[ri];
    double y = p(2 + static_cast<long>(ri)), sa = 0.0, st = 0.0, sy = 1.0;
    for (size_t k = 0; k < m.size(); ++k, ++row) {
      e.r(row) = m.velocity_rad_s[k] - y;
      if (jac) {
        e.J(row, 0) = -sa;
        e.J(row, 1) = -st;
        e.J(row, 2 + static_cast<long>(ri)) = -sy;
      }
      if (k + 1 == m.size()) break;
      const double dt = m.t_s[k + 1] - m.t_s[k];
      const double a = std::exp(-dt / tau), da = a * dt / (tau * tau);
      const double u = m.voltage_V[k];
      // Input over the step: held (ZOH), or linear to the next sample (FOH) whose ramp part
      // contributes (u1 - u0)(1 - tau (1 - a) / dt).
      const double du = foh ? m.voltage_V[k + 1] - u : 0.0;
      const double beta = 1.0 - tau * (1.0 - a) / dt;
      const double dbeta = -(1.0 - a) / dt + tau * da / dt;
      const double c = (1.0 - a) * u + du * beta, dc = -da * u + du * dbeta;
      const double yn = a * y + alpha * c;
      sa = a * sa + c;
      st = a * st + da * y + alpha * dc;
      sy = a * sy;
      y = yn;
    }
  }
  e.sse = e.r.squaredNorm();
  return e;
}
}  // namespace

FirstOrderFit fit_first_order(const std::vector<Measurement>& recs, InputHold hold) {
  const bool foh = hold == InputHold::Linear;
  FirstOrderFit f;
  size_t n = 0;
  for (const auto& m : recs) {
    if (!m.has_velocity() || m.size() < 4) {
      f.message = "first-order fit needs velocity records of at least 4 samples";
      return f;
    }
    n += m.size();
  }
  // Start: ARX y[k+1] = a y[k] + b u[k] by least squares over all records (uniform dt assumed
  // for the start only; the output-error fit uses each step's own dt).
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
  double dt_sum = 0.0;
  size_t dt_n = 0;
  for (const auto& m : recs)
    for (size_t k = 0; k + 1 < m.size(); ++k) {
      const Eigen::Vector2d x(m.velocity_rad_s[k], m.voltage_V[k]);
      A += x * x.transpose();
      rhs += x * m.velocity_rad_s[k + 1];
      dt_sum += m.t_s[k + 1] - m.t_s[k];
      ++dt_n;
    }
  const Eigen::Vector2d ab = A.ldlt().solve(rhs);
  const double dt = dt_sum / static_cast<double>(dt_n);
  double a0 = std::clamp(ab(0), 1e-6, 1.0 - 1e-9);
  Eigen::VectorXd p(2 + static_cast<long>(recs.size()));
  p(0) = ab(1) / (1.0 - a0);
  p(1) = -dt / std::log(a0);
  for (size_t ri = 0; ri < recs.size(); ++ri) p(2 + static_cast<long>(ri)) = recs[ri].velocity_rad_s[0];
  if (!std::isfinite(p(0)) || !std::isfinite(p(1)) || !(p(1) > 0)) {
    f.message = "no first-order start from the data (the input does not excite the speed)";
    return f;
  }
  // Levenberg-Marquardt.
  double lambda = 1e-3;
  Eval e = evaluate(recs, p, true, foh);
  for (f.iterations = 0; f.iterations < 100; ++f.iterations) {
    const Eigen::MatrixXd H = e.J.transpose() * e.J;
    const Eigen::VectorXd g = e.J.transpose() * e.r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::MatrixXd Hl = H;
      Hl.diagonal() += lambda * H.diagonal().cwiseMax(1e-300);
      const Eigen::VectorXd step = -Hl.ldlt().solve(g);
      Eigen::VectorXd q = p + step;
      if (!(q(1) > 0.0)) q(1) = 0.5 * p(1);
      const Eval en = evaluate(recs, q, true, foh);
      if (std::isfinite(en.sse) && en.sse < e.sse) {
        const bool small = std::abs(e.sse - en.sse) <= 1e-14 * e.sse;
        p = q;
        e = en;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        if (small) f.iterations = 1000;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || f.iterations >= 1000) break;
  }
  const long dof = static_cast<long>(n) - p.size();
  const double s2 = e.sse / static_cast<double>(std::max(1L, dof));
  const Eigen::MatrixXd C = (e.J.transpose() * e.J).inverse() * s2;
  f.dc_gain = p(0);
  f.tau_s = p(1);
  f.dc_gain_std = std::sqrt(std::max(0.0, C(0, 0)));
  f.tau_std_s = std::sqrt(std::max(0.0, C(1, 1)));
  double sst = 0.0, mean = 0.0;
  for (const auto& m : recs)
    for (double v : m.velocity_rad_s) mean += v;
  mean /= static_cast<double>(n);
  for (const auto& m : recs)
    for (double v : m.velocity_rad_s) sst += (v - mean) * (v - mean);
  f.fit_percent = analysis::fit_percent(e.sse, sst);
  f.ok = std::isfinite(f.dc_gain) && std::isfinite(f.tau_s);
  f.message = f.ok ? "converged" : "first-order fit failed";
  return f;
}

}  // namespace jointdyn::identify
