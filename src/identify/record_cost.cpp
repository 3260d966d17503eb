// jointdyn/identify/record_cost.cpp: whole-record residuals with forward-mode autodiff (Jets).
#include "identify/record_cost.hpp"

#include <cassert>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace jointdyn::identify::internal {

RecordCost::RecordCost(const Measurement& m, std::vector<ChannelData> channels, bool tie, double n, Robust robust,
                       bool profile_q0)
    : m_(m), ch_(std::move(channels)), tie_(tie), n_(n), robust_(robust) {
  for (size_t j = 0; j < ch_.size(); ++j)
    if (ch_[j].state == 0) pos_channel_ = static_cast<int>(j);
  profile_q0_ = profile_q0 && pos_channel_ >= 0;
  set_num_residuals(static_cast<int>(m.size() * ch_.size()));
  mutable_parameter_block_sizes()->push_back(kNumParams);
  mutable_parameter_block_sizes()->push_back(6);
}

namespace {
template <typename T>
struct JetInfo {
  static constexpr int N = 0;
  static double value(const T& v) { return v; }
  static double deriv(const T&, int) { return 0.0; }
};
template <int M>
struct JetInfo<ceres::Jet<double, M>> {
  static constexpr int N = M;
  static double value(const ceres::Jet<double, M>& v) { return v.a; }
  static double deriv(const ceres::Jet<double, M>& v, int i) { return i < M ? v.v[i] : 0.0; }
};
template <typename T>
model::DiscreteSS<T> zero_discrete() {
  return {model::Mat3<T>::Zero(), model::Vec3<T>::Zero(), model::Vec3<T>::Zero()};
}
}  // namespace

template <typename T>
bool RecordCost::eval(const T* th, const double* ex, double* residuals, double** jacobians) const {
  const model::Lumped<T> p = lumped_from_theta(th, tie_, n_);
  const model::ContinuousSS<T> c = model::state_space(p);
  const size_t n = m_.size(), nc = ch_.size();
  T x[3] = {T(ex[0]), T(ex[1]), T(ex[2])};
  // S = d x_k / d x0 (3x3, doubles): S_0 = I, S_k+1 = Ad S_k. Offsets enter with derivative 1.
  const bool want_x0 = jacobians && jacobians[1];
  double S[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double dt_cached = -1.0;
  model::DiscreteSS<T> d = zero_discrete<T>();
  std::vector<T>* buf = nullptr;
  if constexpr (std::is_same_v<T, double>) buf = &buf_d_;
  else buf = &buf_j_;
  if (profile_q0_) buf->resize(n);
  T sum_d(0.0);
  double sum_s1 = 0.0, sum_s2 = 0.0;
  if (profile_q0_ && want_x0) buf_s_.resize(2 * n);
  auto write_row = [&](size_t row, const T& r, const ChannelData& cd) {
    const double rv = JetInfo<T>::value(r);
    double scale = 1.0, out = rv;
    if (robust_.kind != LossKind::Squared) {
      double rho = 0.0, drho = 1.0;
      robust_.eval(rv * rv, &rho, &drho);
      out = std::copysign(std::sqrt(rho), rv);
      scale = out != 0.0 ? drho * rv / out : 1.0;
    }
    residuals[row] = out;
    if (jacobians && jacobians[0])
      for (int i = 0; i < kNumParams; ++i) jacobians[0][row * kNumParams + i] = scale * JetInfo<T>::deriv(r, i);
    (void)cd;
    return std::isfinite(out);
  };
  for (size_t k = 0; k < n; ++k) {
    for (size_t j = 0; j < nc; ++j) {
      const ChannelData& cd = ch_[j];
      const T yhat = x[cd.state] + T(ex[3 + cd.state]);
      if (profile_q0_ && static_cast<int>(j) == pos_channel_) {
        (*buf)[k] = yhat - T((*cd.y)[k]);
        sum_d += (*buf)[k];
        if (want_x0) {
          buf_s_[2 * k] = S[0][1];
          buf_s_[2 * k + 1] = S[0][2];
          sum_s1 += S[0][1];
          sum_s2 += S[0][2];
        }
        continue;
      }
      const T r = (yhat - T((*cd.y)[k])) * T(1.0 / cd.sigma);
      const size_t row = k * nc + j;
      const double rv = JetInfo<T>::value(r);
      double scale = 1.0, out = rv;
      if (robust_.kind != LossKind::Squared) {
        double rho = 0.0, drho = 1.0;
        robust_.eval(rv * rv, &rho, &drho);
        out = std::copysign(std::sqrt(rho), rv);
        scale = out != 0.0 ? drho * rv / out : 1.0;
      }
      if (!std::isfinite(out)) return false;
      residuals[row] = out;
      if (jacobians && jacobians[0])
        for (int i = 0; i < kNumParams; ++i) jacobians[0][row * kNumParams + i] = scale * JetInfo<T>::deriv(r, i);
      if (want_x0) {
        double* jr = jacobians[1] + row * 6;
        const double w = scale / cd.sigma;
        for (int i = 0; i < 3; ++i) jr[i] = w * S[cd.state][i];
        for (int i = 0; i < 3; ++i) jr[3 + i] = (i == cd.state) ? w : 0.0;
      }
    }
    if (k + 1 == n) break;
    const double dt = m_.t_s[k + 1] - m_.t_s[k];
    // 1e-9, not 1e-12: time stamps k*dt with a decimal dt (5e-4 s) jitter by ~|t| eps, so past
    // ~10 s a 1e-12 test re-ran expm (on Jets) nearly every sample (found by bench/bm_scaling).
    if (std::abs(dt - dt_cached) > 1e-9 * dt) {
      d = model::discretize_zoh(c, dt);
      dt_cached = dt;
    }
    const T u(m_.voltage_V[k]);
    T nx[3];
    for (int r = 0; r < 3; ++r) nx[r] = d.Ad(r, 0) * x[0] + d.Ad(r, 1) * x[1] + d.Ad(r, 2) * x[2] + d.bd(r) * u;
    x[0] = nx[0];
    x[1] = nx[1];
    x[2] = nx[2];
    if (want_x0) {
      double nS[3][3];
      for (int r = 0; r < 3; ++r)
        for (int cc = 0; cc < 3; ++cc) {
          double acc = 0;
          for (int q = 0; q < 3; ++q) acc += JetInfo<T>::value(d.Ad(r, q)) * S[q][cc];
          nS[r][cc] = acc;
        }
      std::memcpy(S, nS, sizeof S);
    }
  }
  if (profile_q0_) {
    const ChannelData& cd = ch_[static_cast<size_t>(pos_channel_)];
    const T mean = sum_d * T(1.0 / static_cast<double>(n));
    for (size_t k = 0; k < n; ++k) {
      const size_t row = k * nc + static_cast<size_t>(pos_channel_);
      if (!write_row(row, ((*buf)[k] - mean) * T(1.0 / cd.sigma), cd)) return false;
      if (want_x0) {
        // Centred too: d/dx0 of (q_k - mean q); q0 and the position offset drop out.
        double* jr = jacobians[1] + row * 6;
        double rho = 0.0, drho = 1.0, scale = 1.0;
        const double rv = residuals[row];
        if (robust_.kind != LossKind::Squared) {
          const double raw = JetInfo<T>::value(((*buf)[k] - mean) * T(1.0 / cd.sigma));
          robust_.eval(raw * raw, &rho, &drho);
          scale = rv != 0.0 ? drho * raw / rv : 1.0;
        }
        const double w = scale / cd.sigma, nn = static_cast<double>(n);
        for (int i = 0; i < 6; ++i) jr[i] = 0.0;
        jr[1] = w * (buf_s_[2 * k] - sum_s1 / nn);
        jr[2] = w * (buf_s_[2 * k + 1] - sum_s2 / nn);
      }
    }
  }
  return true;
}

double RecordCost::profiled_q0(const double* theta, const double* extra) const {
  if (!profile_q0_) return 0.0;
  const auto xs = simulate(theta, extra);
  const auto& y = *ch_[static_cast<size_t>(pos_channel_)].y;
  double s = 0;
  for (size_t k = 0; k < xs.size(); ++k) s += y[k] - (xs[k](0) + extra[3]);
  return s / static_cast<double>(xs.size());
}

bool RecordCost::Evaluate(double const* const* par, double* residuals, double** jacobians) const {
  if (!jacobians || (!jacobians[0] && !jacobians[1])) return eval<double>(par[0], par[1], residuals, nullptr);
  using J6 = ceres::Jet<double, kNumParams>;
  J6 th[kNumParams];
  for (int i = 0; i < kNumParams; ++i) th[i] = J6(par[0][i], i);
  return eval<J6>(th, par[1], residuals, jacobians);
}

std::vector<model::Vec3<double>> RecordCost::simulate(const double* theta, const double* extra) const {
  const model::Lumped<double> p = lumped_from_theta(theta, tie_, n_);
  const model::ContinuousSS<double> c = model::state_space(p);
  std::vector<model::Vec3<double>> out(m_.size());
  model::Vec3<double> x(extra[0], extra[1], extra[2]);
  double dt_cached = -1.0;
  model::DiscreteSS<double> d = zero_discrete<double>();
  for (size_t k = 0; k < m_.size(); ++k) {
    out[k] = x;
    if (k + 1 == m_.size()) break;
    const double dt = m_.t_s[k + 1] - m_.t_s[k];
    // 1e-9, not 1e-12: time stamps k*dt with a decimal dt (5e-4 s) jitter by ~|t| eps, so past
    // ~10 s a 1e-12 test re-ran expm (on Jets) nearly every sample (found by bench/bm_scaling).
    if (std::abs(dt - dt_cached) > 1e-9 * dt) {
      d = model::discretize_zoh(c, dt);
      dt_cached = dt;
    }
    x = d.Ad * x + d.bd * m_.voltage_V[k];
  }
  return out;
}

FrfCost::FrfCost(const FrequencyMeasurement& f, std::vector<double> phase_rad, bool tie, double n)
    : f_(f), phase_(std::move(phase_rad)), tie_(tie), n_(n) {
  set_num_residuals(static_cast<int>(2 * f.size()));
  mutable_parameter_block_sizes()->push_back(kNumParams);
}

bool FrfCost::Evaluate(double const* const* par, double* residuals, double** jacobians) const {
  using J6 = ceres::Jet<double, kNumParams>;
  J6 th[kNumParams];
  for (int i = 0; i < kNumParams; ++i) th[i] = J6(par[0][i], i);
  for (size_t k = 0; k < f_.size(); ++k) {
    J6 lm, ph;
    response(th, k, &lm, &ph);
    const double w = f_.weight.empty() ? 1.0 : f_.weight[k];
    const J6 r0 = (lm - J6(std::log(f_.magnitude[k]))) * J6(w);
    const J6 r1 = (ph - J6(phase_[k])) * J6(w);
    residuals[2 * k] = r0.a;
    residuals[2 * k + 1] = r1.a;
    if (!std::isfinite(r0.a) || !std::isfinite(r1.a)) return false;
    if (jacobians && jacobians[0])
      for (int i = 0; i < kNumParams; ++i) {
        jacobians[0][(2 * k) * kNumParams + i] = r0.v[i];
        jacobians[0][(2 * k + 1) * kNumParams + i] = r1.v[i];
      }
  }
  return true;
}

}  // namespace jointdyn::identify::internal
