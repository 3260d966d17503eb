// jointdyn/identify/fit.cpp: the fit driver: data-derived start, local Ceres solves, restarts,
// identifiability (SVD of the weighted Jacobian), covariance (ceres::Covariance) and reports.
#include "identify/fit.hpp"
#include "identify/first_order.hpp"

#include <Eigen/Dense>
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include "analysis/simulate.hpp"
#include "identify/record_cost.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::identify {

const char* param_name(int p) {
  static const char* n[] = {"J", "B", "R", "L", "Kt", "Ke"};
  return (p >= 0 && p < kNumParams) ? n[p] : "?";
}
const char* param_unit(int p) {
  const model::JointField* f = (p >= 0 && p < kNumParams) ? model::find_joint_field_by_name(param_name(p)) : nullptr;
  return f ? f->unit : "?";
}
int param_index(const std::string& name) {
  std::string s;
  for (char c : name) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const char* n[] = {"j", "b", "r", "l", "kt", "ke"};
  for (int i = 0; i < kNumParams; ++i)
    if (s == n[i]) return i;
  return -1;
}
const char* to_string(LossKind k) {
  switch (k) {
    case LossKind::Squared: return "squared";
    case LossKind::Huber: return "huber";
    case LossKind::Cauchy: return "cauchy";
  }
  return "?";
}
const char* to_string(FitStatus s) {
  switch (s) {
    case FitStatus::NotRun: return "not_run";
    case FitStatus::Converged: return "converged";
    case FitStatus::NoConvergence: return "no_convergence";
    case FitStatus::NumericalFailure: return "numerical_failure";
  }
  return "?";
}
const char* to_string(FrfOutput o) {
  switch (o) {
    case FrfOutput::Position: return "position";
    case FrfOutput::Velocity: return "velocity";
    case FrfOutput::Current: return "current";
  }
  return "?";
}

bool FitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  for (int i = 0; i < kNumParams; ++i) {
    const std::string n = param_name(i);
    if (!std::isnan(initial[i]) && !(std::isfinite(initial[i]) && initial[i] > 0))
      return fail("initial " + n + " should be a finite value > 0");
    if (!std::isnan(fixed[i]) && !(std::isfinite(fixed[i]) && fixed[i] > 0))
      return fail("fixed " + n + " should be a finite value > 0");
    if (!std::isnan(lower[i]) && !(lower[i] > 0)) return fail("lower bound of " + n + " should be > 0");
    if (!std::isnan(upper[i]) && !(upper[i] > 0)) return fail("upper bound of " + n + " should be > 0");
    if (!std::isnan(lower[i]) && !std::isnan(upper[i]) && !(lower[i] < upper[i]))
      return fail("bounds of " + n + ": lower should be < upper");
  }
  if (tie_ke_to_kt && !std::isnan(fixed[kKe]) && std::isnan(fixed[kKt]))
    return fail("Ke is tied to Kt: fix Kt instead (or untie Ke)");
  if (!(gear_ratio > 0 && std::isfinite(gear_ratio))) return fail("gear_ratio should be > 0");
  if (!(loss_scale > 0)) return fail("loss_scale should be > 0");
  if (max_starts < 1) return fail("max_starts should be >= 1");
  if (!(restart_spread >= 1.0)) return fail("restart_spread should be >= 1");
  if (max_iterations < 1) return fail("max_iterations should be >= 1");
  if (!(rank_tolerance > 0 && rank_tolerance < 1)) return fail("rank_tolerance should be in (0, 1)");
  if (!(coarse_fraction > 0 && coarse_fraction < 1)) return fail("coarse_fraction should be in (0, 1)");
  if (!(initial_trust_region_radius > 0) || !(warm_trust_region_radius > 0))
    return fail("trust-region radii should be > 0");
  bool any_free = false;
  for (int i = 0; i < kNumParams; ++i)
    if (std::isnan(fixed[i]) && !(i == kKe && tie_ke_to_kt)) any_free = true;
  if (!any_free && !estimate_x0 && !estimate_offsets) return fail("every parameter is fixed: nothing to fit");
  return true;
}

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

// ---------------------------------------------------------------- initial guess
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
// Least squares y ~ X b (columns of X given as vectors), by the column-scaled normal equations
// accumulated in one pass (no tall copies: this is only a start value).
Eigen::VectorXd lstsq(const std::vector<std::vector<double>>& cols, const std::vector<double>& y) {
  const long p = static_cast<long>(cols.size());
  const size_t n = y.size();
  Eigen::VectorXd scale(p);
  for (long c = 0; c < p; ++c) {
    double ss = 0;
    for (double v : cols[static_cast<size_t>(c)]) ss += v * v;
    scale(c) = ss > 0 ? 1.0 / std::sqrt(ss) : 1.0;
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(p);
  Eigen::VectorXd row(p);
  for (size_t r = 0; r < n; ++r) {
    for (long c = 0; c < p; ++c) row(c) = cols[static_cast<size_t>(c)][r] * scale(c);
    G.selfadjointView<Eigen::Lower>().rankUpdate(row);
    g += row * y[r];
  }
  G = G.selfadjointView<Eigen::Lower>();
  const Eigen::VectorXd b = G.colPivHouseholderQr().solve(g);
  return b.cwiseProduct(scale);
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

// Noise-weighted squared error of the records simulated with p (from rest, q0 = first sample).
double guess_score(const std::vector<Measurement>& recs, const ParamArray& p, const FitOptions& o) {
  for (double v : p)
    if (!good(v)) return std::numeric_limits<double>::infinity();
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

}  // namespace

ParamArray initial_guess(const std::vector<Measurement>& recs, const FitOptions& o) {
  const double n = o.gear_ratio;
  ParamArray p = nan_params();
  // 1. With current: equation error on integrated equations (integrals average the noise).
  //    int V = R int i + L (i - i0) + Kb (q - q0)                         (electrical)
  //    Kt int int i = J (q - q0) + B int (q - q0) + c1 t + c0              (mechanical)
  std::vector<std::vector<double>> ecols(4), mcols(4);
  std::vector<double> ey, my;
  for (const auto& m : recs) {
    if (!m.has_current() || (!m.has_position() && !m.has_velocity())) continue;
    const std::vector<double> q = position_of(m);
    const std::vector<double> iV = cumzoh(m.t_s, m.voltage_V);
    const std::vector<double> ii = cumtrapz(m.t_s, m.current_A);
    const std::vector<double> iii = cumtrapz(m.t_s, ii);
    const std::vector<double> iq = cumtrapz(m.t_s, q);
    for (size_t k = 0; k < m.size(); ++k) {
      ey.push_back(iV[k]);
      ecols[0].push_back(ii[k]);
      ecols[1].push_back(m.current_A[k] - m.current_A[0]);
      ecols[2].push_back(q[k]);
      ecols[3].push_back(1.0);
      my.push_back(iii[k]);
      mcols[0].push_back(q[k]);
      mcols[1].push_back(iq[k]);
      mcols[2].push_back(m.t_s[k] - m.t_s[0]);
      mcols[3].push_back(1.0);
    }
  }
  if (ey.size() > 8) {
    const Eigen::VectorXd e = lstsq(ecols, ey);
    p[kR] = e(0);
    p[kL] = e(1);
    const double Kb = e(2);
    p[kKe] = Kb / n;
    p[kKt] = std::isnan(o.fixed[kKt]) ? p[kKe] : o.fixed[kKt];
    if (!o.tie_ke_to_kt && !std::isnan(o.fixed[kKe])) p[kKt] = o.fixed[kKe];
    // J q + B int q + c1 t + c0 = Kt int int i  -> regress int int i on q, int q, t, 1; scale by Kt.
    const Eigen::VectorXd mm = lstsq(mcols, my);  // int int i = (J/Kt) q + (B/Kt) int q + ...
    p[kJ] = mm(0) * p[kKt];
    p[kB] = mm(1) * p[kKt];
  }
  // 2. Otherwise (or where that failed): a first-order speed model from the integrated ODE
  //    tau q' + q' ... : int (q - q0) = K int int V - tau (q - q0) + c1 t + c0.
  bool need_first_order = false;
  for (int i = 0; i < kNumParams; ++i)
    if (!good(p[i])) need_first_order = true;
  if (need_first_order) {
    // Second order in the speed: q^(3) + a1 q'' + a0 q' = b0 V, integrated three times:
    //   q + a1 int q + a0 int int q = b0 int int int V + c2 t^2 + c1 t + c0.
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
    if (y.size() > 12) {
      const Eigen::VectorXd b = lstsq(cols, y);
      const double a1 = b(0), a0 = b(1), b0 = b(2);
      const double disc = a1 * a1 - 4 * a0;
      if (good(a1) && good(a0) && good(b0)) {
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
      }
    }
    {  // first order alternative: int q = K int int V - tau q + c1 t + c0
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
      const ParamArray f1 = from_first_order(K, tau, n, o);
      bool ok2 = true;
      for (int i = 0; i < kNumParams; ++i) ok2 = ok2 && good(f[i]);
      // Keep whichever start simulates the records better.
      if (!ok2 || guess_score(recs, f1, o) < guess_score(recs, f, o)) f = f1;
    }
    for (int i = 0; i < kNumParams; ++i)
      if (!good(p[i])) p[i] = f[i];
    if (!good(p[kKe])) p[kKe] = p[kKt];
  }
  if (o.tie_ke_to_kt) p[kKe] = p[kKt];
  for (int i = 0; i < kNumParams; ++i) {
    if (!std::isnan(o.initial[i])) p[i] = o.initial[i];
    if (!std::isnan(o.fixed[i])) p[i] = o.fixed[i];
    if (!std::isnan(o.lower[i])) p[i] = std::max(p[i], o.lower[i] * 1.01);
    if (!std::isnan(o.upper[i])) p[i] = std::min(p[i], o.upper[i] / 1.01);
  }
  if (o.tie_ke_to_kt) p[kKe] = p[kKt];
  return p;
}

namespace {

// First-order guess from frequency data: K from the low-frequency velocity gain, tau from -3 dB.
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

struct Combo {
  const char* name;
  const char* formula;
  const char* unit;
};
const Combo kCombos[] = {
    {"b0", "Kt/(J L)", "rad/(V s^3)"},
    {"a1", "R/L + B/J", "1/s"},
    {"a0", "(B R + n Ke Kt)/(J L)", "1/s^2"},
    {"dc_gain", "Kt/(B R + n Ke Kt)", "rad/s/V"},
    {"tau1", "slow time constant -1/p1 of s^2 + a1 s + a0", "s"},
    {"tau2", "fast time constant -1/p2 of s^2 + a1 s + a0", "s"},
};
constexpr int kNumCombos = 6;

template <typename T>
T combo_value(int c, const T* th, bool tie, double n) {
  const model::Lumped<T> p = internal::lumped_from_theta(th, tie, n);
  const T b0 = p.Kt / (p.J * p.L);
  const T a1 = p.R / p.L + p.B / p.J;
  const T a0 = (p.B * p.R + p.Kb * p.Kt) / (p.J * p.L);
  switch (c) {
    case 0: return b0;
    case 1: return a1;
    case 2: return a0;
    case 3: return p.Kt / (p.B * p.R + p.Kb * p.Kt);
    default: {
      using std::sqrt;
      const T disc = a1 * a1 - T(4) * a0;
      if (!(disc >= T(0))) return T(kNaN);
      const T sq = sqrt(disc);
      // roots -(a1 -+ sq)/2; slow pole is the smaller magnitude
      const T p_slow = (a1 - sq) * T(0.5);
      const T p_fast = (a1 + sq) * T(0.5);
      return c == 4 ? T(1) / p_slow : T(1) / p_fast;
    }
  }
}

struct Setup {
  std::vector<int> free;  // indices of free physical parameters in theta
  std::vector<int> constant_theta;
};

//! Fills cf; returns {sum of squared errors, sum of squares about the mean}.
std::pair<double, double> fill_channel(ChannelFit* cf, const std::string& name, const std::vector<double>& y,
                                       const std::vector<double>& yhat, double noise) {
  double sse = 0, sst = 0, mean = 0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  for (size_t k = 0; k < y.size(); ++k) {
    sse += (y[k] - yhat[k]) * (y[k] - yhat[k]);
    sst += (y[k] - mean) * (y[k] - mean);
  }
  cf->channel = name;
  cf->samples = y.size();
  cf->rms = std::sqrt(sse / static_cast<double>(y.size()));
  cf->fit_percent = sst > 0 ? 100.0 * (1.0 - std::sqrt(sse / sst)) : kNaN;
  cf->noise = noise;
  return {sse, sst};
}

}  // namespace

FitSummary fit(const std::vector<Measurement>& records, const FitOptions& options) {
  return fit(records, {}, options);
}

namespace {

//! What a coarse stage hands the next: fit_impl with a Coarse* stops after its local solves.
struct Coarse {
  bool good = false;
  ParamArray params = nan_params();
  ParamArray initial = nan_params();  //!< the data-derived start of the smallest stage
  std::vector<FitSummary::Stage> stages;
};

//! Each record's noise levels [position, velocity, current]: given, or estimated (NaN if absent).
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

//! The first `fraction` of each record (at least min(size, 1000) samples), with the noise levels
//! of the whole record so the stage weighs its residuals as the full fit will.
std::vector<Measurement> prefixes(const std::vector<Measurement>& records,
                                  const std::vector<std::array<double, 3>>& noise, double fraction) {
  std::vector<Measurement> out;
  for (size_t r = 0; r < records.size(); ++r) {
    const Measurement& m = records[r];
    const size_t n = std::min(m.size(), std::max<size_t>(static_cast<size_t>(std::ceil(fraction * static_cast<double>(m.size()))), 1000));
    auto head = [n](const std::vector<double>& v) {
      return v.empty() ? v : std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
    };
    Measurement p;
    p.source = m.source;
    p.t_s = head(m.t_s);
    p.voltage_V = head(m.voltage_V);
    p.position_rad = head(m.position_rad);
    p.velocity_rad_s = head(m.velocity_rad_s);
    p.current_A = head(m.current_A);
    p.position_noise_rad = noise[r][0];
    p.velocity_noise_rad_s = noise[r][1];
    p.current_noise_A = noise[r][2];
    out.push_back(std::move(p));
  }
  return out;
}

FitSummary fit_impl(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                    const FitOptions& o, Coarse* stage_out);

}  // namespace

FitSummary fit(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
               const FitOptions& o) {
  return fit_impl(records, frf, o, nullptr);
}

namespace {

FitSummary fit_impl(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                    const FitOptions& o, Coarse* stage_out) {
  const auto t_start = std::chrono::steady_clock::now();
#ifdef __GLIBC__
  if (o.retain_freed_memory) {
    static std::once_flag once;
    std::call_once(once, [] {
      mallopt(M_MMAP_THRESHOLD, 256 << 20);
      mallopt(M_TRIM_THRESHOLD, 512 << 20);
    });
  }
#endif
  FitSummary s;
  s.tied_ke = o.tie_ke_to_kt;
  s.gear_ratio = o.gear_ratio;
  std::string err;
  if (!o.IsValid(&err)) {
    s.status = FitStatus::NumericalFailure;
    s.message = "invalid options: " + err;
    return s;
  }
  if (records.empty() && frf.empty()) {
    s.status = FitStatus::NumericalFailure;
    s.message = "no data";
    return s;
  }
  for (const auto& m : records) {
    assert(m.t_s.size() == m.voltage_V.size());
    assert(m.has_position() || m.has_velocity() || m.has_current());
    (void)m;
  }
  // ---- parameters
  Setup su;
  for (int i = 0; i < kNumParams; ++i) {
    s.fixed[i] = !std::isnan(o.fixed[i]);
    const bool tied = (i == kKe && o.tie_ke_to_kt);
    if (s.fixed[i] || tied) su.constant_theta.push_back(i);
    else su.free.push_back(i);
  }
  if (o.verbose) std::fprintf(stderr, "fit: %-10s at %.1f ms\n", "setup", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  // ---- coarse to fine: start from a fit of the records' first tenth (FitOptions::coarse_min_samples)
  size_t total_samples = 0;
  for (const auto& m : records) total_samples += m.size();
  const std::vector<std::array<double, 3>> noise = noise_levels(records);
  Coarse coarse;
  if (o.coarse_min_samples > 0 && total_samples > o.coarse_min_samples) {
    const std::vector<Measurement> head = prefixes(records, noise, o.coarse_fraction);
    size_t head_samples = 0;
    for (const auto& m : head) head_samples += m.size();
    if (head_samples < total_samples) {
      fit_impl(head, frf, o, &coarse);
      if (!coarse.stages.empty()) coarse.stages.back().used = coarse.good;
      if (o.verbose)
        std::fprintf(stderr, "fit: coarse stage on %zu of %zu samples %s, at %.1f ms\n", head_samples, total_samples,
                     coarse.good ? "good: its result is the start" : "not good: fitting the full records directly",
                     1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
    }
  }
  const bool warm = coarse.good;
  const ParamArray guess =
      warm ? coarse.params : (records.empty() ? guess_from_frf(frf, o) : initial_guess(records, o));
  s.initial = warm ? coarse.initial : guess;
  // When the caller gave start values, the data-derived start is tried second (a warm start from
  // the coarse stage has already tried both).
  bool user_start = false;
  for (int i = 0; i < kNumParams; ++i) user_start = user_start || (!warm && !std::isnan(o.initial[i]));
  // The data-derived start on the full records: computed only when needed (a second start after a
  // user start, or a warm start that was not good).
  std::optional<ParamArray> data_guess_full;
  if (!user_start && !warm) data_guess_full = guess;
  auto data_guess = [&]() -> const ParamArray& {
    if (!data_guess_full) {
      FitOptions od = o;
      od.initial = nan_params();
      data_guess_full = records.empty() ? guess_from_frf(frf, od) : initial_guess(records, od);
    }
    return *data_guess_full;
  };
  // Where a run-away is measured from: the data-derived start (the coarse stage's, when warm).
  const ParamArray runaway_ref = (user_start) ? data_guess() : guess;

  // ---- problem
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  double theta[kNumParams];
  for (int i = 0; i < kNumParams; ++i) theta[i] = std::log(guess[i]);
  problem.AddParameterBlock(theta, kNumParams);
  if (su.free.empty()) problem.SetParameterBlockConstant(theta);
  else if (!su.constant_theta.empty())
    problem.SetManifold(theta, new ceres::SubsetManifold(kNumParams, su.constant_theta));
  for (int i : su.free) {
    if (!std::isnan(o.lower[i])) problem.SetParameterLowerBound(theta, i, std::log(o.lower[i]));
    if (!std::isnan(o.upper[i])) problem.SetParameterUpperBound(theta, i, std::log(o.upper[i]));
  }
  internal::Robust robust{o.loss, o.loss_scale};
  std::vector<std::array<double, 6>> extra(records.size());
  std::vector<std::array<double, 6>> extra0(records.size());
  std::vector<internal::RecordCost*> rcost;
  std::vector<std::vector<int>> extra_free(records.size());
  for (size_t r = 0; r < records.size(); ++r) {
    const Measurement& m = records[r];
    std::vector<internal::ChannelData> ch;
    auto add = [&](int state, const std::vector<double>& y) {
      if (!y.empty()) ch.push_back({state, &y, noise[r][static_cast<size_t>(state)]});
    };
    add(0, m.position_rad);
    add(1, m.velocity_rad_s);
    add(2, m.current_A);
    auto& e = extra[r];
    e = {m.has_position() ? m.position_rad[0] : 0.0, 0, 0, 0, 0, 0};
    if (o.estimate_x0) {
      if (m.has_velocity()) e[1] = m.velocity_rad_s[0];
      if (m.has_current()) e[2] = m.current_A[0];
    }
    extra0[r] = e;
    // Without --estimate-x0 the initial position is profiled out of the problem (variable
    // projection); with it, q0 is an ordinary parameter of the extra block.
    const bool profile = m.has_position() && !o.estimate_x0;
    const auto form = (o.compress_residuals && o.loss == LossKind::Squared) ? internal::Residuals::Compressed
                                                                            : internal::Residuals::PerSample;
    auto* cost = new internal::RecordCost(m, ch, o.tie_ke_to_kt, o.gear_ratio, robust, profile, form);
    rcost.push_back(cost);
    problem.AddResidualBlock(cost, nullptr, theta, e.data());
    std::vector<int> constant;
    // q0 is always estimated when position is measured (it enters as a constant, and taking the
    // first noisy sample instead biases the fit); q'0 and i0 on request.
    for (int i = 0; i < 3; ++i) {
      // q0 matters only when position is measured (speed and current do not see it).
      const bool observable = i != 0 || m.has_position();
      if (observable && o.estimate_x0) extra_free[r].push_back(i);
      else constant.push_back(i);
    }
    const bool measured[3] = {m.has_position(), m.has_velocity(), m.has_current()};
    for (int i = 0; i < 3; ++i) {
      // A position offset is the same as q0, so it is estimated only without x0.
      const bool est = o.estimate_offsets && measured[i] && i != 0;
      if (est) extra_free[r].push_back(3 + i);
      else constant.push_back(3 + i);
    }
    if (extra_free[r].empty()) problem.SetParameterBlockConstant(e.data());
    else if (!constant.empty()) problem.SetManifold(e.data(), new ceres::SubsetManifold(6, constant));
  }
  std::vector<internal::FrfCost*> fcost;
  for (const auto& f : frf) {
    // Align the measured phase to the model's branch at the first start (multiples of 360 deg).
    std::vector<double> ph(f.size());
    double shift_sum = 0;
    internal::FrfCost probe(f, std::vector<double>(f.size(), 0.0), o.tie_ke_to_kt, o.gear_ratio);
    for (size_t k = 0; k < f.size(); ++k) {
      double lm, mp;
      probe.response(theta, k, &lm, &mp);
      shift_sum += mp - f.phase_deg[k] * M_PI / 180.0;
    }
    const double turns = std::round(shift_sum / static_cast<double>(f.size()) / (2 * M_PI));
    for (size_t k = 0; k < f.size(); ++k) ph[k] = f.phase_deg[k] * M_PI / 180.0 + turns * 2 * M_PI;
    auto* c = new internal::FrfCost(f, ph, o.tie_ke_to_kt, o.gear_ratio);
    fcost.push_back(c);
    problem.AddResidualBlock(c, nullptr, theta);
  }

  ceres::Solver::Options so;
  // Normal equations: J^T J is tiny (free parameters x free parameters), so each LM step costs
  // one pass over the Jacobian instead of a dense QR of a (samples x channels)-row matrix.
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.max_num_consecutive_invalid_steps = 10;
  // From a coarse stage's result the problem is nearly quadratic: start as Gauss-Newton rather
  // than with Ceres's cautious 1e4 radius, whose damping held back the weakly determined
  // directions for 5-7 iterations (the radius grows 3x per step) on 1e5-1e6-sample records.
  so.initial_trust_region_radius = warm ? o.warm_trust_region_radius : o.initial_trust_region_radius;
  so.parameter_tolerance = o.parameter_tolerance;
  so.gradient_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;

  int num_res = 0;
  for (auto* c : rcost) num_res += static_cast<int>(c->rows());
  for (auto* c : fcost) num_res += c->num_residuals();
  int num_free = static_cast<int>(su.free.size());
  for (const auto& f : extra_free) num_free += static_cast<int>(f.size());
  for (const auto& m : records) num_free += (m.has_position() && !o.estimate_x0) ? 1 : 0;  // profiled q0
  s.num_residuals = num_res;
  s.num_free = num_free;
  const double dof = std::max(1, num_res - num_free);

  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> unif(-std::log(o.restart_spread), std::log(o.restart_spread));
  double best_cost = std::numeric_limits<double>::infinity();
  double best_theta[kNumParams];
  std::vector<std::array<double, 6>> best_extra = extra;
  ceres::Solver::Summary best_sum;
  s.iterations = 0;
  auto on_bound = [&](const double* th) {
    for (int i : su.free) {
      if (!std::isnan(o.lower[i]) && th[i] <= std::log(o.lower[i]) + 1e-6) return true;
      if (!std::isnan(o.upper[i]) && th[i] >= std::log(o.upper[i]) - 1e-6) return true;
    }
    return false;
  };
  // A free parameter that left the data-derived start by more than 1e6 has run off towards 0 or
  // infinity (the false minimum with B -> 0, for instance): not a "good" solve.
  auto runaway = [&](const double* th) {
    for (int i : su.free)
      if (std::abs(th[i] - std::log(runaway_ref[i])) > std::log(1e6)) return true;
    return false;
  };
  if (o.verbose) std::fprintf(stderr, "fit: %-10s at %.1f ms\n", "guess", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  for (int start = 0; start < o.max_starts; ++start) {
    // After a user's or a warm start, the second start is the plain data-derived one.
    const bool second_plain = (user_start || warm) && start == 1;
    const ParamArray& base = (start == 0) ? guess : data_guess();
    for (int i = 0; i < kNumParams; ++i) {
      theta[i] = std::log(base[i]);
      const bool is_free = std::find(su.free.begin(), su.free.end(), i) != su.free.end();
      if (start > 0 && !second_plain && is_free) theta[i] += unif(rng);
      if (!std::isnan(o.lower[i])) theta[i] = std::max(theta[i], std::log(o.lower[i]));
      if (!std::isnan(o.upper[i])) theta[i] = std::min(theta[i], std::log(o.upper[i]));
    }
    if (o.tie_ke_to_kt) theta[kKe] = theta[kKt];
    extra = extra0;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem, &sum);
    s.iterations += static_cast<int>(sum.iterations.size());
    ++s.starts;
    if (start == 0) s.initial_cost = sum.initial_cost;
    const bool ok = sum.termination_type != ceres::FAILURE && std::isfinite(sum.final_cost);
    if (o.verbose)
      std::fprintf(stderr, "fit: start %d/%d cost %.6g -> %.6g, %zu iterations, %s\n", start + 1, o.max_starts,
                   sum.initial_cost, sum.final_cost, sum.iterations.size(),
                   ceres::TerminationTypeToString(sum.termination_type));
    if (o.verbose)
      std::fprintf(stderr, "fit:   ceres times [ms]: preprocess %.2f, residuals %.2f (%d), jacobians %.2f (%d), linear solver %.2f, total %.2f\n",
                   1e3 * sum.preprocessor_time_in_seconds, 1e3 * sum.residual_evaluation_time_in_seconds,
                   sum.num_residual_evaluations, 1e3 * sum.jacobian_evaluation_time_in_seconds,
                   sum.num_jacobian_evaluations, 1e3 * sum.linear_solver_time_in_seconds,
                   1e3 * sum.total_time_in_seconds);
    if (ok && sum.final_cost < best_cost) {
      best_cost = sum.final_cost;
      std::copy(theta, theta + kNumParams, best_theta);
      best_extra = extra;
      best_sum = sum;
      s.best_start = start;
    }
    if (ok && sum.termination_type == ceres::CONVERGENCE && 2.0 * sum.final_cost / dof < o.good_reduced_chi2 &&
        !on_bound(theta) && !runaway(theta))
      break;
  }
  // ---- frequency records without weights: weigh log-magnitude and phase by their own noise
  if (o.estimate_frf_noise && std::isfinite(best_cost)) {
    bool reweighted = false;
    for (auto* fc : fcost)
      if (!fc->has_weights()) reweighted = fc->set_noise_from_residuals(best_theta) || reweighted;
    if (reweighted) {
      std::copy(best_theta, best_theta + kNumParams, theta);
      extra = best_extra;
      ceres::Solver::Options so2 = so;
      so2.initial_trust_region_radius = o.warm_trust_region_radius;
      ceres::Solver::Summary sum;
      ceres::Solve(so2, &problem, &sum);
      s.iterations += static_cast<int>(sum.iterations.size());
      if (o.verbose)
        std::fprintf(stderr, "fit: frequency records reweighted by their residual noise: cost %.6g -> %.6g, %zu iterations\n",
                     sum.initial_cost, sum.final_cost, sum.iterations.size());
      if (sum.termination_type != ceres::FAILURE && std::isfinite(sum.final_cost)) {
        best_cost = sum.final_cost;
        std::copy(theta, theta + kNumParams, best_theta);
        best_extra = extra;
        best_sum = sum;
      }
    }
  }
  const int own_iterations = s.iterations;
  s.stages = coarse.stages;
  for (const auto& st : s.stages) s.iterations += st.iterations;
  if (!std::isfinite(best_cost)) {
    s.status = FitStatus::NumericalFailure;
    s.message = "every start failed (the simulated record is not finite); try --fix for known values";
    s.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return s;
  }
  std::copy(best_theta, best_theta + kNumParams, theta);
  extra = best_extra;
  s.final_cost = best_cost;
  s.reduced_chi2 = 2.0 * best_cost / dof;
  s.termination = ceres::TerminationTypeToString(best_sum.termination_type);
  s.status = best_sum.termination_type == ceres::CONVERGENCE ? FitStatus::Converged : FitStatus::NoConvergence;
  for (int i = 0; i < kNumParams; ++i) s.params[i] = std::exp(theta[i]);
  if (o.tie_ke_to_kt) s.params[kKe] = s.params[kKt];
  for (int i : su.free) {
    s.at_bound[i] = (!std::isnan(o.lower[i]) && theta[i] <= std::log(o.lower[i]) + 1e-6) ||
                    (!std::isnan(o.upper[i]) && theta[i] >= std::log(o.upper[i]) - 1e-6);
  }

  if (o.verbose) std::fprintf(stderr, "fit: %-10s at %.1f ms\n", "solved", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  // ---- Jacobian at the solution (free columns: theta's, then each record's free extras)
  std::vector<std::pair<int, int>> cols;  // (block: -1 theta, r record), index
  for (int i : su.free) cols.push_back({-1, i});
  for (size_t r = 0; r < records.size(); ++r)
    for (int i : extra_free[r]) cols.push_back({static_cast<int>(r), i});
  const long nf = static_cast<long>(cols.size());
  // Gram matrix G = J^T J of the free columns, accumulated block by block (no tall copies).
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nf, nf);
  {
    Eigen::VectorXd row(nf);
    for (size_t r = 0; r < rcost.size(); ++r) {
      const int nr = rcost[r]->num_residuals();
      std::vector<double> res(static_cast<size_t>(nr)), j0(static_cast<size_t>(nr) * kNumParams),
          j1(static_cast<size_t>(nr) * 6);
      const double* pars[2] = {theta, extra[r].data()};
      double* jacs[2] = {j0.data(), j1.data()};
      rcost[r]->Evaluate(pars, res.data(), jacs);
      for (int k = 0; k < nr; ++k) {
        for (long c = 0; c < nf; ++c) {
          const auto [blk, idx] = cols[static_cast<size_t>(c)];
          row(c) = blk == -1 ? j0[static_cast<size_t>(k) * kNumParams + idx]
                   : blk == static_cast<int>(r) ? j1[static_cast<size_t>(k) * 6 + idx] : 0.0;
        }
        G.selfadjointView<Eigen::Lower>().rankUpdate(row);
      }
    }
    for (auto* fc : fcost) {
      const int nr = fc->num_residuals();
      std::vector<double> res(static_cast<size_t>(nr)), j0(static_cast<size_t>(nr) * kNumParams);
      const double* pars[1] = {theta};
      double* jacs[1] = {j0.data()};
      fc->Evaluate(pars, res.data(), jacs);
      for (int k = 0; k < nr; ++k) {
        for (long c = 0; c < nf; ++c) {
          const auto [blk, idx] = cols[static_cast<size_t>(c)];
          row(c) = blk == -1 ? j0[static_cast<size_t>(k) * kNumParams + idx] : 0.0;
        }
        G.selfadjointView<Eigen::Lower>().rankUpdate(row);
      }
    }
    G = G.selfadjointView<Eigen::Lower>();
  }
  // Column-normalize: Gn = D G D with D = 1/||column||. Its eigenvalues are the squared singular
  // values of the normalized Jacobian (resolvable down to ~1e-8 of the largest singular value,
  // below rank_tolerance's default 1e-6).
  Eigen::VectorXd D(nf);
  for (long c = 0; c < nf; ++c) D(c) = G(c, c) > 0 ? 1.0 / std::sqrt(G(c, c)) : 0.0;
  const Eigen::MatrixXd Gn = D.asDiagonal() * G * D.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Gn);
  // Rn: any square factor with Rn^T Rn = Gn (here S V^T, singular values in descending order).
  Eigen::MatrixXd Rn = Eigen::MatrixXd::Zero(nf, nf);
  for (long k = 0; k < nf; ++k) {
    const long src = nf - 1 - k;
    Rn.row(k) = std::sqrt(std::max(0.0, eig.eigenvalues()(src))) * eig.eigenvectors().col(src).transpose();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Rn, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const Eigen::MatrixXd V = svd.matrixV();
  const double smax = sv.size() ? sv(0) : 0.0;
  for (long k = 0; k < sv.size(); ++k) s.singular_values.push_back(sv(k));
  std::vector<long> null_dirs;
  Eigen::MatrixXd Cn = Eigen::MatrixXd::Zero(nf, nf);  // pseudo-inverse of Jn^T Jn
  for (long k = 0; k < sv.size(); ++k) {
    if (!(sv(k) > o.rank_tolerance * smax)) null_dirs.push_back(k);
    else Cn += V.col(k) * V.col(k).transpose() / (sv(k) * sv(k));
  }
  if (stage_out) {  // a coarse stage: hand the result up, no statistics
    // Good: converged, chi^2 as for a correct model, on no bound, not run away, and every free
    // direction determined (a prefix without excitation determines nothing: no warm start then).
    stage_out->good = best_sum.termination_type == ceres::CONVERGENCE && s.reduced_chi2 < o.good_reduced_chi2 &&
                      !on_bound(theta) && !runaway(theta) && null_dirs.empty();
    stage_out->params = s.params;
    stage_out->initial = s.initial;
    stage_out->stages = coarse.stages;
    stage_out->stages.push_back({total_samples, own_iterations, s.starts, false});
    return s;
  }
  // The profiled q0 (its optimum for this theta) into the extra block, after the Jacobian above:
  // the centred residual does not depend on it, and the compressed cost's last evaluation (at
  // exactly these parameters) is reused there.
  // (One simulation per record serves this and the per-record figures below.)
  std::vector<std::vector<std::vector<double>>> sims(records.size());  // [record][channel][sample]
  for (size_t r = 0; r < records.size(); ++r) {
    sims[r] = rcost[r]->simulate_channels(theta, extra[r].data());
    const double dq0 = rcost[r]->profiled_q0(sims[r]);
    extra[r][0] += dq0;
    const auto& chs = rcost[r]->channels();
    for (size_t j = 0; j < chs.size(); ++j)
      if (chs[j].state == 0)
        for (double& v : sims[r][j]) v += dq0;
  }
  Eigen::MatrixXd C = D.asDiagonal() * Cn * D.asDiagonal() * s.reduced_chi2;  // tangent covariance
  // The undetermined directions in the log-parameter coordinates themselves (theta = D z),
  // orthonormalized: a unit step there is a factor e on a parameter, so shares are scale-free.
  Eigen::MatrixXd Nq;
  if (!null_dirs.empty()) {
    Eigen::MatrixXd N(nf, static_cast<long>(null_dirs.size()));
    for (size_t k = 0; k < null_dirs.size(); ++k) {
      Eigen::VectorXd v = D.cwiseProduct(V.col(null_dirs[k]));
      // A column that is identically zero has D = 0; its direction is the column itself.
      for (long c = 0; c < nf; ++c)
        if (D(c) == 0.0) v(c) = V(c, null_dirs[k]);
      N.col(static_cast<long>(k)) = v;
    }
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(N);
    Nq = qr.householderQ() * Eigen::MatrixXd::Identity(nf, N.cols());
  }
  auto null_share = [&](const Eigen::VectorXd& g_tangent) {  // fraction of a gradient along them
    const double tot = g_tangent.squaredNorm();
    if (Nq.cols() == 0) return 0.0;
    return tot > 0 ? (Nq.transpose() * g_tangent).squaredNorm() / tot : 1.0;
  };
  // Where the problem has full rank, take the covariance from ceres::Covariance.
  // (For large records the same matrix comes from the QR factor above, Cn = (Rn^T Rn)^-1, which
  // avoids ceres::Covariance's second factorization of the tall Jacobian; see covariance_max_residuals.)
  s.covariance_source = "qr";
  if (null_dirs.empty() && !su.free.empty() && num_res <= o.covariance_max_residuals) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    co.min_reciprocal_condition_number = 1e-14;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks{{theta, theta}};
    if (cov.Compute(blocks, &problem)) {
      std::vector<double> ct(su.free.size() * su.free.size());
      if (cov.GetCovarianceBlockInTangentSpace(theta, theta, ct.data())) {
        const size_t nt = su.free.size();
        for (size_t a = 0; a < nt; ++a)
          for (size_t b = 0; b < nt; ++b) C(static_cast<long>(a), static_cast<long>(b)) = ct[a * nt + b] * s.reduced_chi2;
        s.covariance_source = "ceres";
      }
    }
  }
  if (o.verbose) std::fprintf(stderr, "fit: %-10s at %.1f ms\n", "svd+cov", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  // ---- parameters: std, identifiability, correlation
  for (auto& row : s.correlation) row.fill(kNaN);
  std::vector<std::string> undetermined;
  for (size_t a = 0; a < su.free.size(); ++a) {
    const int i = su.free[a];
    Eigen::VectorXd g = Eigen::VectorXd::Zero(nf);
    g(static_cast<long>(a)) = 1.0;
    const bool in_null = null_share(g) > 1e-4;
    const double sd_log = std::sqrt(std::max(0.0, C(static_cast<long>(a), static_cast<long>(a))));
    if (!in_null) s.stddev[i] = s.params[i] * sd_log;
    s.identifiable[i] = !in_null && std::isfinite(s.stddev[i]) && s.stddev[i] / s.params[i] <= o.max_relative_std;
    if (!s.identifiable[i]) {
      s.undetermined.push_back(param_name(i));
      if (in_null) s.stddev[i] = kNaN;
    }
  }
  if (o.tie_ke_to_kt && !s.fixed[kKt]) {
    s.stddev[kKe] = s.stddev[kKt];
    s.identifiable[kKe] = s.identifiable[kKt];
  }
  for (size_t a = 0; a < su.free.size(); ++a)
    for (size_t b = 0; b < su.free.size(); ++b) {
      const long la = static_cast<long>(a), lb = static_cast<long>(b);
      const double den = std::sqrt(C(la, la) * C(lb, lb));
      if (s.identifiable[su.free[a]] && s.identifiable[su.free[b]] && den > 0)
        s.correlation[su.free[a]][su.free[b]] = C(la, lb) / den;
    }
  s.all_identifiable = s.undetermined.empty();
  // ---- combinations
  for (int c = 0; c < kNumCombos; ++c) {
    using J6 = ceres::Jet<double, kNumParams>;
    J6 th[kNumParams];
    for (int i = 0; i < kNumParams; ++i) th[i] = J6(theta[i], i);
    const J6 v = combo_value<J6>(c, th, o.tie_ke_to_kt, o.gear_ratio);
    Combination cb;
    cb.name = kCombos[c].name;
    cb.formula = kCombos[c].formula;
    cb.unit = kCombos[c].unit;
    cb.value = v.a;
    if (std::isfinite(v.a)) {
      Eigen::VectorXd g = Eigen::VectorXd::Zero(nf);
      for (size_t a = 0; a < su.free.size(); ++a) g(static_cast<long>(a)) = v.v[su.free[a]];
      const bool det = null_share(g) < 1e-6;
      const double var = g.dot(C * g);
      if (det) cb.stddev = std::sqrt(std::max(0.0, var));
      cb.determined = det && std::abs(cb.stddev) <= o.max_relative_std * std::abs(cb.value);
    }
    s.combinations.push_back(cb);
  }
  // ---- speed-only records: the first-order model alpha/(tau s + 1) as well (identify/first_order.hpp)
  {
    bool speed_only = !records.empty();
    for (const auto& m : records) speed_only = speed_only && m.has_velocity() && !m.has_position() && !m.has_current();
    if (speed_only) {
      for (const InputHold hold : {InputHold::Zoh, InputHold::Linear}) {
        const FirstOrderFit fo = fit_first_order(records, hold);
        if (!fo.ok) continue;
        const bool zoh = hold == InputHold::Zoh;
        char fit[96];
        std::snprintf(fit, sizeof fit, " (output-error fit, input %s, %.1f %% on velocity)",
                      zoh ? "held between samples (ZOH)" : "linear between samples (FOH, as lsim)", fo.fit_percent);
        const std::string sfx = zoh ? "" : "_foh";
        s.combinations.push_back({"dc_gain_first_order" + sfx, std::string("alpha of alpha/(tau s + 1)") + fit,
                                  "rad/s/V", fo.dc_gain, fo.dc_gain_std, true});
        s.combinations.push_back({"tau_first_order" + sfx, std::string("tau of alpha/(tau s + 1)") + fit, "s",
                                  fo.tau_s, fo.tau_std_s, true});
      }
    }
  }
  // ---- advice: which parameters to fix (greedy: drop the largest null-space component)
  if (!null_dirs.empty()) {
    bool has_current = false;
    for (const auto& m : records) has_current = has_current || m.has_current();
    std::vector<std::string> fixes;
    std::vector<long> keep;
    for (long c = 0; c < nf; ++c) keep.push_back(c);
    for (size_t it = 0; it < null_dirs.size() + 2 && !keep.empty(); ++it) {
      Eigen::MatrixXd Js(Rn.rows(), static_cast<long>(keep.size()));
      for (size_t k = 0; k < keep.size(); ++k) Js.col(static_cast<long>(k)) = Rn.col(keep[k]);
      Eigen::JacobiSVD<Eigen::MatrixXd> sv2(Js, Eigen::ComputeThinV);
      const auto& ss = sv2.singularValues();
      const long last = ss.size() - 1;
      if (ss(last) > o.rank_tolerance * ss(0)) break;
      // Column with the largest share in the smallest singular direction; prefer R and L
      // (a datasheet or an ohmmeter gives them).
      long pick = -1;
      double best = -1;
      for (size_t k = 0; k < keep.size(); ++k) {
        const auto [blk, idx] = cols[static_cast<size_t>(keep[k])];
        double w = std::abs(sv2.matrixV()(static_cast<long>(k), last));
        if (blk != -1) w *= 1e-3;  // suggest physical parameters before initial states
        if (blk == -1 && (idx == kR || idx == kL)) w *= 1.5;
        if (w > best) best = w, pick = static_cast<long>(k);
      }
      const auto [blk, idx] = cols[static_cast<size_t>(keep[static_cast<size_t>(pick)])];
      fixes.push_back(blk == -1 ? std::string(param_name(idx)) : "initial state of record " + std::to_string(blk + 1));
      keep.erase(keep.begin() + pick);
    }
    std::string a = "the data determine only combinations of ";
    for (size_t k = 0; k < s.undetermined.size(); ++k) a += (k ? ", " : "") + s.undetermined[k];
    a += ". To identify them: ";
    std::vector<std::string> ways;
    if (!has_current) ways.push_back("add a measured current channel (current_A)");
    if (!o.tie_ke_to_kt) ways.push_back("tie Ke to Kt (SI units; drop --untie-ke)");
    if (!fixes.empty()) {
      std::string f = "fix ";
      for (size_t k = 0; k < fixes.size(); ++k) f += (k ? " and " : "") + fixes[k];
      f += " from a datasheet or measurement (e.g.";
      for (const auto& x : fixes) f += " --fix " + x + "=VALUE";
      ways.push_back(f + ")");
    }
    for (size_t k = 0; k < ways.size(); ++k) a += (k ? "; or " : "") + ways[k];
    s.advice = a + ".";
  } else if (!s.undetermined.empty()) {
    s.advice = "poorly determined (relative std > " + std::to_string(static_cast<int>(o.max_relative_std * 100)) +
               " %): ";
    for (size_t k = 0; k < s.undetermined.size(); ++k) s.advice += (k ? ", " : "") + s.undetermined[k];
    s.advice += ". A richer excitation (PRBS or chirp), a longer record or a current channel would help.";
  }
  if (o.verbose) std::fprintf(stderr, "fit: %-10s at %.1f ms\n", "combos", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  // ---- per record figures
  std::map<std::string, std::pair<double, double>> tot_sse_sst;
  for (size_t r = 0; r < records.size(); ++r) {
    const Measurement& m = records[r];
    RecordFit rf;
    rf.source = m.source;
    for (int i = 0; i < 3; ++i) {
      rf.x0[static_cast<size_t>(i)] = extra[r][static_cast<size_t>(i)];
      rf.offsets[static_cast<size_t>(i)] = extra[r][static_cast<size_t>(3 + i)];
    }
    const auto& chs = rcost[r]->channels();
    for (size_t j = 0; j < chs.size(); ++j) {
      const auto& cd = chs[j];
      std::vector<double> yhat = std::move(sims[r][j]);
      static const char* names[] = {"position", "velocity", "current"};
      ChannelFit cf;
      const auto [sse, sst] = fill_channel(&cf, names[cd.state], *cd.y, yhat, cd.sigma);
      rf.channels.push_back(cf);
      (cd.state == 0 ? rf.position_rad : cd.state == 1 ? rf.velocity_rad_s : rf.current_A) = std::move(yhat);
      // pooled over records (each about its own mean)
      auto& acc = tot_sse_sst[names[cd.state]];
      acc.first += sse;
      acc.second += sst;
    }
    s.records.push_back(std::move(rf));
  }
  for (size_t fi = 0; fi < fcost.size(); ++fi) {
    const auto& f = frf[fi];
    std::vector<double> lm(f.size()), lmh(f.size()), ph(f.size()), phh(f.size());
    for (size_t k = 0; k < f.size(); ++k) {
      fcost[fi]->response(theta, k, &lmh[k], &phh[k]);
      lm[k] = std::log(f.magnitude[k]);
      ph[k] = fcost[fi]->phase_rad()[k];
      lmh[k] *= 20.0 / std::log(10.0);
      lm[k] *= 20.0 / std::log(10.0);
      ph[k] *= 180.0 / M_PI;
      phh[k] *= 180.0 / M_PI;
    }
    ChannelFit a, b;
    const bool est = !fcost[fi]->has_weights() && o.estimate_frf_noise;
    fill_channel(&a, "frf_magnitude_dB", lm, lmh, est ? fcost[fi]->noise_logmag() * 20.0 / std::log(10.0) : kNaN);
    fill_channel(&b, "frf_phase_deg", ph, phh, est ? fcost[fi]->noise_phase_rad() * 180.0 / M_PI : kNaN);
    s.frf_channels.push_back(a);
    s.frf_channels.push_back(b);
  }
  for (const char* name : {"position", "velocity", "current"}) {
    auto it = tot_sse_sst.find(name);
    if (it == tot_sse_sst.end()) continue;
    ChannelFit cf;
    cf.channel = name;
    size_t n = 0;
    double noise = 0;
    for (const auto& rf : s.records)
      for (const auto& c : rf.channels)
        if (c.channel == name) n += c.samples, noise = std::max(noise, c.noise);
    cf.samples = n;
    cf.rms = std::sqrt(it->second.first / static_cast<double>(n));
    cf.fit_percent = it->second.second > 0 ? 100.0 * (1.0 - std::sqrt(it->second.first / it->second.second)) : kNaN;
    cf.noise = noise;
    s.totals.push_back(cf);
  }
  for (const auto& c : s.frf_channels) s.totals.push_back(c);
  // ---- message
  std::ostringstream msg;
  if (s.status == FitStatus::NoConvergence) msg << "iteration limit reached (" << o.max_iterations << "); ";
  if (s.all_identifiable) msg << "all free parameters identified";
  else msg << "not identifiable: " << s.advice;
  bool any_bound = false;
  for (int i = 0; i < kNumParams; ++i) any_bound = any_bound || s.at_bound[i];
  if (any_bound) {
    msg << "; on a bound:";
    for (int i = 0; i < kNumParams; ++i)
      if (s.at_bound[i]) msg << " " << param_name(i);
  }
  if (o.verbose) std::fprintf(stderr, "fit: %-10s at %.1f ms\n", "records", 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count());
  s.message = msg.str();
  s.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return s;
}

std::string num(double v, int sig = 6) {
  if (std::isnan(v)) return "-";
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", sig, v);
  return b;
}
}  // namespace

std::string FitSummary::BriefReport() const {
  std::ostringstream o;
  o << "fit: " << to_string(status) << ", " << starts << " start(s), " << iterations << " iterations, "
    << num(total_time_s * 1e3, 3) << " ms, reduced chi2 " << num(reduced_chi2, 4) << "; " << message;
  if (!stages.empty()) {
    o << "; started from a fit of the records' first";
    for (size_t k = stages.size(); k-- > 0;)
      o << " " << stages[k].samples << " samples (" << stages[k].iterations << " iterations"
        << (stages[k].used ? "" : ", not good: not used") << ")" << (k ? ", itself from" : "");
  }
  return o.str();
}

std::string FitSummary::FullReport() const {
  std::ostringstream o;
  o << BriefReport() << "\n";
  o << "parameter        value          std            identifiable\n";
  for (int i = 0; i < kNumParams; ++i) {
    char b[160];
    const std::string state = fixed[i] ? "fixed" : (i == kKe && tied_ke) ? (identifiable[i] ? "tied to Kt" : "no (tied to Kt)")
                                       : identifiable[i] ? "yes" : "NO";
    const std::string v = (fixed[i] || identifiable[i]) ? num(params[i]) : "(" + num(params[i], 3) + ")";
    std::snprintf(b, sizeof b, "%-4s %-10s  %-14s %-14s %s\n", param_name(i), param_unit(i), v.c_str(),
                  num(stddev[i], 3).c_str(), state.c_str());
    o << b;
  }
  o << "combinations:\n";
  for (const auto& c : combinations) {
    char b[200];
    std::snprintf(b, sizeof b, "  %-8s = %-14s std %-12s %-12s %s%s\n", c.name.c_str(), num(c.value).c_str(),
                  num(c.stddev, 3).c_str(), c.unit.c_str(), c.formula.c_str(), c.determined ? "" : "  (undetermined)");
    o << b;
  }
  for (const auto& c : totals) {
    char b[160];
    std::snprintf(b, sizeof b, "  %-18s fit %6.2f %%  rms %-12s noise %s\n", c.channel.c_str(), c.fit_percent,
                  num(c.rms, 4).c_str(), num(c.noise, 3).c_str());
    o << b;
  }
  o << "singular values (normalized Jacobian):";
  for (double v : singular_values) o << " " << num(v, 3);
  o << "\n";
  if (!advice.empty()) o << "advice: " << advice << "\n";
  o << "solver: " << termination << ", initial cost " << num(initial_cost, 4) << ", final cost " << num(final_cost, 6)
    << ", best start " << best_start + 1 << "\n";
  return o.str();
}

}  // namespace jointdyn::identify
