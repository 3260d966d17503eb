// jointdyn/identify/initial_guess.cpp: start values from the data by equation error on the
// integrated model equations (integrals average the noise), and the noise estimate.
#include "identify/initial_guess.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "analysis/simulate.hpp"

namespace jointdyn::identify {

double estimate_noise(const std::vector<double>& y) {
  if (y.size() < 3) return 1.0;
  std::vector<double> d2;
  d2.reserve(y.size() - 2);
  for (size_t k = 1; k + 1 < y.size(); ++k) d2.push_back(std::abs(y[k + 1] - 2.0 * y[k] + y[k - 1]));
  const auto mid = d2.begin() + static_cast<long>(d2.size() / 2);
  std::nth_element(d2.begin(), mid, d2.end());
  double s = *mid / (0.6745 * std::sqrt(6.0));
  if (s == 0.0) {  // quantised or noiseless: use the mean instead of the median
    double mean = 0;
    for (double v : d2) mean += v;
    mean /= static_cast<double>(d2.size());
    s = mean / std::sqrt(6.0);
  }
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  const double range = *hi - *lo;
  return std::max(s, std::max(1e-9 * range, 1e-15));
}

namespace {

std::vector<double> cumtrapz(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> out(y.size(), 0.0);
  for (size_t k = 1; k < y.size(); ++k) out[k] = out[k - 1] + 0.5 * (y[k] + y[k - 1]) * (t[k] - t[k - 1]);
  return out;
}
// ZOH integral of the input: the voltage is held over [t_k, t_k+1).
std::vector<double> cumzoh(const std::vector<double>& t, const std::vector<double>& u) {
  std::vector<double> out(u.size(), 0.0);
  for (size_t k = 1; k < u.size(); ++k) out[k] = out[k - 1] + u[k - 1] * (t[k] - t[k - 1]);
  return out;
}
// The same integrals appended to out (n = t.size() values of y): the guesses build their
// regression columns in place, with no per-record copies (each column of a 10 000-sample record is
// 80 kB of first-touched pages, ~13 us a page on a paravirtualized VM).
void append_cumtrapz(const std::vector<double>& t, const double* y, std::vector<double>* out) {
  if (t.empty()) return;
  out->push_back(0.0);
  for (size_t k = 1; k < t.size(); ++k) out->push_back(out->back() + 0.5 * (y[k] + y[k - 1]) * (t[k] - t[k - 1]));
}
void append_cumzoh(const std::vector<double>& t, const std::vector<double>& u, std::vector<double>* out) {
  if (t.empty()) return;
  out->push_back(0.0);
  for (size_t k = 1; k < t.size(); ++k) out->push_back(out->back() + u[k - 1] * (t[k] - t[k - 1]));
}
// Least squares y ~ X b (columns of X given as vectors, which may repeat), by the column-scaled normal equations
// from dot products of the columns (no tall copies: this is only a start value; the dot
// products are vectorized, where a rank-one update per row cost ~400 instructions a row).
Eigen::VectorXd lstsq(const std::vector<const std::vector<double>*>& cols, const std::vector<double>& y) {
  const long p = static_cast<long>(cols.size());
  const long n = static_cast<long>(y.size());
  using Col = Eigen::Map<const Eigen::VectorXd>;
  auto col = [&](long c) { return Col(cols[static_cast<size_t>(c)]->data(), n); };
  Eigen::VectorXd scale(p);
  for (long c = 0; c < p; ++c) {
    const double ss = col(c).squaredNorm();
    scale(c) = ss > 0 ? 1.0 / std::sqrt(ss) : 1.0;
  }
  Eigen::MatrixXd G(p, p);
  Eigen::VectorXd g(p);
  const Col yv(y.data(), n);
  for (long a = 0; a < p; ++a) {
    for (long b = 0; b <= a; ++b) G(a, b) = G(b, a) = col(a).dot(col(b)) * (scale(a) * scale(b));
    g(a) = col(a).dot(yv) * scale(a);
  }
  const Eigen::VectorXd b = G.colPivHouseholderQr().solve(g);
  return b.cwiseProduct(scale);
}

Eigen::VectorXd lstsq(const std::vector<std::vector<double>>& cols, const std::vector<double>& y) {
  std::vector<const std::vector<double>*> ptr;
  for (const auto& c : cols) ptr.push_back(&c);
  return lstsq(ptr, y);
}

// Appends the position of a record (measured, or the integral of the measured speed), from 0.
void append_position(const Measurement& m, std::vector<double>* out) {
  if (m.has_position()) {
    const double q0 = m.position_rad[0];
    for (double v : m.position_rad) out->push_back(v - q0);
  } else if (m.has_velocity()) {
    append_cumtrapz(m.t_s, m.velocity_rad_s.data(), out);
  }
}

// Position of a record (measured, or the integral of the measured speed), from 0.
std::vector<double> position_of(const Measurement& m) {
  std::vector<double> q;
  if (m.has_position()) {
    q = m.position_rad;
    const double q0 = q[0];
    for (double& v : q) v -= q0;
  } else if (m.has_velocity()) {
    q = cumtrapz(m.t_s, m.velocity_rad_s);
  }
  return q;
}

// Physical parameters from a velocity gain K [rad/s/V] and a mechanical time constant tau [s].
ParamArray from_first_order(double K, double tau, double n, const FitOptions& o) {
  ParamArray p;
  const double R = std::isnan(o.fixed[kR]) ? (std::isnan(o.initial[kR]) ? 1.0 : o.initial[kR]) : o.fixed[kR];
  double Kt = std::isnan(o.fixed[kKt]) ? 1.0 / (2.0 * n * K) : o.fixed[kKt];
  double Kb = n * Kt;
  double BR = std::max(Kt / K - Kb * Kt, 0.05 * Kb * Kt);
  p[kR] = R;
  p[kKt] = Kt;
  p[kKe] = Kt;
  p[kB] = BR / R;
  p[kJ] = tau * (BR + Kb * Kt) / R;
  p[kL] = R * tau / 30.0;
  return p;
}

bool good(double v) { return std::isfinite(v) && v > 0; }
bool all_good(const ParamArray& p) {
  for (double v : p)
    if (!good(v)) return false;
  return true;
}

// Noise-weighted squared error of the records simulated with p (from rest, q0 = first sample).
double guess_score(const std::vector<Measurement>& recs, const ParamArray& p, const FitOptions& o) {
  if (!all_good(p)) return std::numeric_limits<double>::infinity();
  model::Lumped<double> m{p[kJ], p[kB], p[kR], p[kL], p[kKt], o.gear_ratio * (o.tie_ke_to_kt ? p[kKt] : p[kKe])};
  double score = 0;
  for (const auto& r : recs) {
    analysis::SimulateOptions so;
    so.q0_rad = r.has_position() ? r.position_rad[0] : 0.0;
    const auto tr = analysis::simulate(m, r.t_s, r.voltage_V, so);
    auto add = [&](const std::vector<double>& y, const std::vector<double>& yh) {
      if (y.empty()) return;
      const double s2 = std::pow(estimate_noise(y), 2);
      for (size_t k = 0; k < y.size(); ++k) score += (y[k] - yh[k]) * (y[k] - yh[k]) / s2;
    };
    add(r.position_rad, tr.position_rad);
    add(r.velocity_rad_s, tr.velocity_rad_s);
    add(r.current_A, tr.current_A);
  }
  return std::isfinite(score) ? score : std::numeric_limits<double>::infinity();
}

// With current: equation error on the integrated equations, into p (left NaN without current)
//   int V = R int i + L (i - i0) + Kb (q - q0)                         (electrical)
//   Kt int int i = J (q - q0) + B int (q - q0) + c1 t + c0              (mechanical)
void guess_with_current(const std::vector<Measurement>& recs, const FitOptions& o, ParamArray* out) {
  ParamArray& p = *out;
  auto used = [](const Measurement& m) { return m.has_current() && (m.has_position() || m.has_velocity()); };
  size_t total = 0;
  for (const auto& m : recs) total += used(m) ? m.size() : 0;
  // The two regressions' columns over all records, each built in place once (q and the ones
  // serve both): iV = int V, ii = int i, di = i - i0, iii = int int i, iq = int q, tt = t - t0.
  std::vector<double> iV, ii, di, q, iii, iq, tt;
  for (auto* v : {&iV, &ii, &di, &q, &iii, &iq, &tt}) v->reserve(total);
  for (const auto& m : recs) {
    if (!used(m)) continue;
    const size_t at = q.size();
    append_position(m, &q);
    append_cumzoh(m.t_s, m.voltage_V, &iV);
    append_cumtrapz(m.t_s, m.current_A.data(), &ii);
    append_cumtrapz(m.t_s, ii.data() + at, &iii);
    append_cumtrapz(m.t_s, q.data() + at, &iq);
    for (size_t k = 0; k < m.size(); ++k) {
      di.push_back(m.current_A[k] - m.current_A[0]);
      tt.push_back(m.t_s[k] - m.t_s[0]);
    }
  }
  if (iV.size() <= 8) return;
  const std::vector<double> ones(total, 1.0);
  const Eigen::VectorXd e = lstsq({&ii, &di, &q, &ones}, iV);
  p[kR] = e(0);
  p[kL] = e(1);
  const double Kb = e(2);
  p[kKe] = Kb / o.gear_ratio;
  p[kKt] = std::isnan(o.fixed[kKt]) ? p[kKe] : o.fixed[kKt];
  if (!o.tie_ke_to_kt && !std::isnan(o.fixed[kKe])) p[kKt] = o.fixed[kKe];
  // J q + B int q + c1 t + c0 = Kt int int i  -> regress int int i on q, int q, t, 1; scale by Kt.
  const Eigen::VectorXd mm = lstsq({&q, &iq, &tt, &ones}, iii);  // int int i = (J/Kt) q + (B/Kt) int q + ...
  p[kJ] = mm(0) * p[kKt];
  p[kB] = mm(1) * p[kKt];
}

// Without current, second order in the speed: q^(3) + a1 q'' + a0 q' = b0 V, integrated three
// times: q + a1 int q + a0 int int q = b0 int int int V + c2 t^2 + c1 t + c0. NaN if it fails.
ParamArray guess_second_order(const std::vector<Measurement>& recs, const FitOptions& o) {
  const double n = o.gear_ratio;
  std::vector<std::vector<double>> cols(6);
  std::vector<double> y;
  for (const auto& m : recs) {
    const std::vector<double> q = position_of(m);
    if (q.empty()) continue;
    const std::vector<double> iq = cumtrapz(m.t_s, q);
    const std::vector<double> iiq = cumtrapz(m.t_s, iq);
    const std::vector<double> iV = cumzoh(m.t_s, m.voltage_V);
    const std::vector<double> iiV = cumtrapz(m.t_s, iV);
    const std::vector<double> iiiV = cumtrapz(m.t_s, iiV);
    for (size_t k = 0; k < m.size(); ++k) {
      const double tk = m.t_s[k] - m.t_s[0];
      y.push_back(q[k]);
      cols[0].push_back(-iq[k]);
      cols[1].push_back(-iiq[k]);
      cols[2].push_back(iiiV[k]);
      cols[3].push_back(tk * tk);
      cols[4].push_back(tk);
      cols[5].push_back(1.0);
    }
  }
  ParamArray f = nan_params();
  if (y.size() <= 12) return f;
  const Eigen::VectorXd b = lstsq(cols, y);
  const double a1 = b(0), a0 = b(1), b0 = b(2);
  const double disc = a1 * a1 - 4 * a0;
  if (!(good(a1) && good(a0) && good(b0))) return f;
  // Split a1 = R/L + B/J: with R and L known, directly; otherwise the fast pole is taken
  // as electrical (R/L) and the slow one as mechanical.
  const double R = !std::isnan(o.fixed[kR]) ? o.fixed[kR] : (!std::isnan(o.initial[kR]) ? o.initial[kR] : 1.0);
  double L = !std::isnan(o.fixed[kL]) ? o.fixed[kL] : kNaN;
  if (std::isnan(L)) {
    const double p_fast = disc > 0 ? 0.5 * (a1 + std::sqrt(disc)) : 0.9 * a1;
    L = R / p_fast;
  }
  double yBJ = a1 - R / L;
  if (!(yBJ > 0)) yBJ = 0.05 * a1;
  const double c = b0 * L;                   // Kt / J
  double Kt = (a0 * L - yBJ * R) / (n * c);  // a0 L = (B/J) R + n Kt (Kt/J)
  if (!(Kt > 0)) Kt = 0.5 * a0 * L / (n * c);
  f[kR] = R;
  f[kL] = L;
  f[kKt] = Kt;
  f[kKe] = Kt;
  f[kJ] = Kt / c;
  f[kB] = yBJ * f[kJ];
  return f;
}

// First order in the speed: int q = K int int V - tau q + c1 t + c0 (K = 1, tau = 0.1 s where
// the regression fails).
ParamArray guess_first_order(const std::vector<Measurement>& recs, const FitOptions& o) {
  std::vector<std::vector<double>> c1(4);
  std::vector<double> y1;
  for (const auto& m : recs) {
    const std::vector<double> q = position_of(m);
    if (q.empty()) continue;
    const std::vector<double> iq = cumtrapz(m.t_s, q);
    const std::vector<double> iiV = cumtrapz(m.t_s, cumzoh(m.t_s, m.voltage_V));
    for (size_t k = 0; k < m.size(); ++k) {
      y1.push_back(iq[k]);
      c1[0].push_back(iiV[k]);
      c1[1].push_back(-q[k]);
      c1[2].push_back(m.t_s[k] - m.t_s[0]);
      c1[3].push_back(1.0);
    }
  }
  double K = 1.0, tau = 0.1;
  if (y1.size() > 8) {
    const Eigen::VectorXd b = lstsq(c1, y1);
    if (good(b(0))) K = b(0);
    if (good(b(1))) tau = b(1);
  }
  return from_first_order(K, tau, o.gear_ratio, o);
}

// Given initial and fixed values replace the guess; bounds pull it 1 % inside.
void apply_given_values(const FitOptions& o, ParamArray* out) {
  ParamArray& p = *out;
  if (o.tie_ke_to_kt) p[kKe] = p[kKt];
  for (int i = 0; i < kNumParams; ++i) {
    if (!std::isnan(o.initial[i])) p[i] = o.initial[i];
    if (!std::isnan(o.fixed[i])) p[i] = o.fixed[i];
    if (!std::isnan(o.lower[i])) p[i] = std::max(p[i], o.lower[i] * 1.01);
    if (!std::isnan(o.upper[i])) p[i] = std::min(p[i], o.upper[i] / 1.01);
  }
  if (o.tie_ke_to_kt) p[kKe] = p[kKt];
}

}  // namespace

ParamArray initial_guess(const std::vector<Measurement>& recs, const FitOptions& o) {
  ParamArray p = nan_params();
  guess_with_current(recs, o, &p);
  if (!all_good(p)) {
    // Otherwise (or where that failed): the speed models; keep whichever start simulates the
    // records better.
    ParamArray f = guess_second_order(recs, o);
    const ParamArray f1 = guess_first_order(recs, o);
    if (!all_good(f) || guess_score(recs, f1, o) < guess_score(recs, f, o)) f = f1;
    for (int i = 0; i < kNumParams; ++i)
      if (!good(p[i])) p[i] = f[i];
    if (!good(p[kKe])) p[kKe] = p[kKt];
  }
  apply_given_values(o, &p);
  return p;
}

namespace internal {

ParamArray guess_from_frf(const std::vector<FrequencyMeasurement>& frf, const FitOptions& o) {
  double K = 1.0, tau = 0.1;
  for (const auto& f : frf) {
    if (f.output == FrfOutput::Current || f.size() < 2) continue;
    std::vector<size_t> idx(f.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return f.w_rad_s[a] < f.w_rad_s[b]; });
    auto gv = [&](size_t k) {
      return f.output == FrfOutput::Position ? f.magnitude[k] * f.w_rad_s[k] : f.magnitude[k];
    };
    K = gv(idx[0]);
    for (size_t k : idx)
      if (gv(k) < K / std::sqrt(2.0)) {
        tau = 1.0 / f.w_rad_s[k];
        break;
      }
    break;
  }
  ParamArray p = from_first_order(K, tau, o.gear_ratio, o);
  for (int i = 0; i < kNumParams; ++i) {
    if (!std::isnan(o.initial[i])) p[i] = o.initial[i];
    if (!std::isnan(o.fixed[i])) p[i] = o.fixed[i];
  }
  if (o.tie_ke_to_kt) p[kKe] = p[kKt];
  return p;
}

ParamArray data_guess(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                      const FitOptions& o) {
  return records.empty() ? guess_from_frf(frf, o) : initial_guess(records, o);
}

std::vector<std::array<double, 3>> noise_levels(const std::vector<Measurement>& records) {
  std::vector<std::array<double, 3>> out;
  auto level = [](double given, const std::vector<double>& y) {
    return !std::isnan(given) || y.empty() ? given : estimate_noise(y);
  };
  for (const auto& m : records)
    out.push_back({level(m.position_noise_rad, m.position_rad), level(m.velocity_noise_rad_s, m.velocity_rad_s),
                   level(m.current_noise_A, m.current_A)});
  return out;
}

}  // namespace internal
}  // namespace jointdyn::identify
