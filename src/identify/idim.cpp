// jointdyn/identify/idim.cpp: filters, differences, decimation and least squares for IDIM-LS.
// Filter design: analog prototype poles (Butterworth: e^{j pi (2k+N-1)/(2N)}; Chebyshev I:
// -sinh(mu) sin(t_k) + j cosh(mu) cos(t_k), mu = asinh(1/eps)/N, eps = sqrt(10^(Rp/10) - 1)),
// edge prewarped to c = tan(pi f/fs), bilinear map z = (1 + c p)/(1 - c p), zeros at z = -1.
#include "identify/idim.hpp"

#include "analysis/fit_metrics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace jointdyn::identify {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Low-pass sections from the prototype poles (unit edge) of the left half plane, upper half
// (and the real pole for odd order). Each section has unit DC gain.
Sos lowpass_from_prototype(const std::vector<std::complex<double>>& poles, double c) {
  Sos sos;
  for (const auto& p : poles) {
    const std::complex<double> z = (1.0 + c * p) / (1.0 - c * p);
    Biquad q;
    if (std::abs(p.imag()) < 1e-14) {
      // (1 + z^-1) g / (1 - zr z^-1), g = (1 - zr)/2
      const double zr = z.real();
      const double g = (1.0 - zr) / 2.0;
      q.b0 = g;
      q.b1 = g;
      q.b2 = 0.0;
      q.a1 = -zr;
      q.a2 = 0.0;
    } else {
      // (1 + z^-1)^2 g / ((1 - z z^-1)(1 - z* z^-1)), g = |1 - z|^2 / 4
      const double a1 = -2.0 * z.real();
      const double a2 = std::norm(z);
      const double g = (1.0 + a1 + a2) / 4.0;
      q.b0 = g;
      q.b1 = 2.0 * g;
      q.b2 = g;
      q.a1 = a1;
      q.a2 = a2;
    }
    sos.push_back(q);
  }
  return sos;
}

void check_design(int order, double f_Hz, double fs_Hz) {
  (void)order;
  (void)f_Hz;
  (void)fs_Hz;
  assert(order >= 1 && order <= 16);
  assert(fs_Hz > 0.0 && f_Hz > 0.0 && f_Hz < fs_Hz / 2.0);
}

// State of each section at the steady state of a constant input u.
std::vector<std::pair<double, double>> steady_state(const Sos& sos, double u) {
  std::vector<std::pair<double, double>> z(sos.size());
  double x = u;
  for (size_t k = 0; k < sos.size(); ++k) {
    const Biquad& q = sos[k];
    const double g = (q.b0 + q.b1 + q.b2) / (1.0 + q.a1 + q.a2);
    const double y = g * x;
    z[k].second = q.b2 * x - q.a2 * y;
    z[k].first = y - q.b0 * x;
    x = y;
  }
  return z;
}

void run(const Sos& sos, std::vector<double>* x, std::vector<std::pair<double, double>> z) {
  for (double& v : *x) {
    double s = v;
    for (size_t k = 0; k < sos.size(); ++k) {
      const Biquad& q = sos[k];
      const double y = q.b0 * s + z[k].first;
      z[k].first = q.b1 * s - q.a1 * y + z[k].second;
      z[k].second = q.b2 * s - q.a2 * y;
      s = y;
    }
    v = s;
  }
}

}  // namespace

Sos butterworth_lowpass(int order, double cutoff_Hz, double fs_Hz) {
  check_design(order, cutoff_Hz, fs_Hz);
  std::vector<std::complex<double>> poles;
  for (int k = 1; k <= order; ++k) {
    std::complex<double> p = std::polar(1.0, kPi * (2.0 * k + order - 1) / (2.0 * order));
    if (std::abs(p.imag()) < 1e-12) p = {p.real(), 0.0};
    if (p.imag() >= 0.0) poles.push_back(p);  // one of each conjugate pair, plus the real pole
  }
  return lowpass_from_prototype(poles, std::tan(kPi * cutoff_Hz / fs_Hz));
}

Sos chebyshev1_lowpass(int order, double ripple_dB, double edge_Hz, double fs_Hz) {
  check_design(order, edge_Hz, fs_Hz);
  assert(ripple_dB > 0.0);
  const double eps = std::sqrt(std::pow(10.0, ripple_dB / 10.0) - 1.0);
  const double mu = std::asinh(1.0 / eps) / order;
  std::vector<std::complex<double>> poles;
  for (int k = 1; k <= order; ++k) {
    const double t = kPi * (2.0 * k - 1) / (2.0 * order);
    std::complex<double> p(-std::sinh(mu) * std::sin(t), std::cosh(mu) * std::cos(t));
    if (std::abs(p.imag()) < 1e-12) p = {p.real(), 0.0};
    if (p.imag() >= 0.0) poles.push_back(p);
  }
  Sos sos = lowpass_from_prototype(poles, std::tan(kPi * edge_Hz / fs_Hz));
  if (order % 2 == 0) {
    const double g = std::pow(10.0, -ripple_dB / 20.0);
    sos[0].b0 *= g;
    sos[0].b1 *= g;
    sos[0].b2 *= g;
  }
  return sos;
}

int sos_order(const Sos& sos) {
  int n = 0;
  for (const auto& q : sos) n += (q.a2 != 0.0 || q.b2 != 0.0) ? 2 : 1;
  return n;
}

std::complex<double> frequency_response(const Sos& sos, double f_Hz, double fs_Hz) {
  const std::complex<double> zi = std::polar(1.0, -2.0 * kPi * f_Hz / fs_Hz);  // z^-1
  std::complex<double> h = 1.0;
  for (const auto& q : sos) h *= (q.b0 + q.b1 * zi + q.b2 * zi * zi) / (1.0 + q.a1 * zi + q.a2 * zi * zi);
  return h;
}

std::vector<double> sos_filter(const Sos& sos, const std::vector<double>& x) {
  std::vector<double> y = x;
  run(sos, &y, std::vector<std::pair<double, double>>(sos.size(), {0.0, 0.0}));
  return y;
}

std::vector<double> filtfilt(const Sos& sos, const std::vector<double>& x, int pad) {
  const size_t n = x.size();
  if (n == 0) return {};
  if (n == 1) return x;
  size_t np = pad < 0 ? static_cast<size_t>(3 * sos_order(sos)) : static_cast<size_t>(pad);
  np = std::min(np, n - 1);
  std::vector<double> e;
  e.reserve(n + 2 * np);
  for (size_t i = np; i >= 1; --i) e.push_back(2.0 * x[0] - x[i]);
  e.insert(e.end(), x.begin(), x.end());
  for (size_t i = 1; i <= np; ++i) e.push_back(2.0 * x[n - 1] - x[n - 1 - i]);
  run(sos, &e, steady_state(sos, e.front()));
  std::reverse(e.begin(), e.end());
  run(sos, &e, steady_state(sos, e.front()));
  std::reverse(e.begin(), e.end());
  return std::vector<double>(e.begin() + static_cast<std::ptrdiff_t>(np),
                             e.begin() + static_cast<std::ptrdiff_t>(np + n));
}

std::vector<double> central_difference(const std::vector<double>& x, double dt_s) {
  const size_t n = x.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  for (size_t k = 1; k + 1 < n; ++k) d[k] = (x[k + 1] - x[k - 1]) / (2.0 * dt_s);
  d[0] = (x[1] - x[0]) / dt_s;
  d[n - 1] = (x[n - 1] - x[n - 2]) / dt_s;
  return d;
}

std::vector<size_t> decimation_indices(size_t n, int factor) {
  std::vector<size_t> idx;
  if (n == 0 || factor < 1) return idx;
  const size_t r = static_cast<size_t>(factor);
  const size_t nout = (n + r - 1) / r;
  const size_t first = r - (r * nout - n) - 1;  // MATLAB: nbeg = r - (r*nout - nd), 1-based
  for (size_t k = first; k < n; k += r) idx.push_back(k);
  return idx;
}

std::vector<double> decimate(const std::vector<double>& x, int factor) {
  assert(factor >= 1);
  if (factor == 1) return x;
  // The edge is a fraction of the sample rate; use fs = 2 so that edge = 0.8 / factor.
  Sos cheb = chebyshev1_lowpass(8, 0.05, 0.8 / factor, 2.0);
  // Unit DC gain (MATLAB's keeps the even-order 10^(-0.05/20); the common factor cancels in
  // IDIM-LS, where both sides are decimated, but plotted signals should keep their level).
  const double g = 1.0 / std::abs(frequency_response(cheb, 0.0, 2.0));
  cheb[0].b0 *= g;
  cheb[0].b1 *= g;
  cheb[0].b2 *= g;
  const std::vector<double> f = filtfilt(cheb, x);
  std::vector<double> out;
  for (size_t k : decimation_indices(x.size(), factor)) out.push_back(f[k]);
  return out;
}

const char* to_string(LeastSquaresStatus s) {
  switch (s) {
    case LeastSquaresStatus::NotRun: return "not_run";
    case LeastSquaresStatus::Solved: return "solved";
    case LeastSquaresStatus::RankDeficient: return "rank_deficient";
    case LeastSquaresStatus::TooFewRows: return "too_few_rows";
    case LeastSquaresStatus::NotFinite: return "not_finite";
  }
  return "?";
}

bool LeastSquaresOptions::IsValid(std::string* error) const {
  if (!(max_condition > 1.0)) {
    if (error) *error = "max_condition should be > 1";
    return false;
  }
  return true;
}

LeastSquaresResult ordinary_least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                          const LeastSquaresOptions& options) {
  LeastSquaresResult r;
  const Eigen::Index n = X.rows(), p = X.cols();
  assert(y.size() == n);
  if (!X.allFinite() || !y.allFinite()) {
    r.status = LeastSquaresStatus::NotFinite;
    r.message = "the regressor or the measurement vector has NaN or inf entries";
    return r;
  }
  if (n < p + 1 || p == 0) {
    r.status = LeastSquaresStatus::TooFewRows;
    r.message = std::to_string(n) + " rows for " + std::to_string(p) + " unknowns; need at least " +
                std::to_string(p + 1);
    return r;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  r.singular_values = s;
  r.condition_number = s(p - 1) > 0.0 ? s(0) / s(p - 1) : std::numeric_limits<double>::infinity();
  if (!(r.condition_number <= options.max_condition)) {
    r.status = LeastSquaresStatus::RankDeficient;
    const Eigen::VectorXd v = svd.matrixV().col(p - 1);
    for (Eigen::Index i = 0; i < p; ++i)
      if (std::abs(v(i)) > 0.1) r.weak_columns.push_back(static_cast<int>(i));
    r.message = "the regressor is rank deficient (condition number " + std::to_string(r.condition_number) + ")";
    return r;
  }
  const Eigen::VectorXd sinv = s.cwiseInverse();
  r.theta = svd.matrixV() * (sinv.asDiagonal() * (svd.matrixU().transpose() * y));
  r.residual = y - X * r.theta;
  r.residual_norm = r.residual.norm();
  const double yn = y.norm();
  r.relative_error_pct = yn > 0.0 ? 100.0 * r.residual_norm / yn : std::numeric_limits<double>::quiet_NaN();
  r.sigma = std::sqrt(r.residual.squaredNorm() / static_cast<double>(n - p));
  r.covariance = r.sigma * r.sigma * svd.matrixV() * sinv.cwiseAbs2().asDiagonal() * svd.matrixV().transpose();
  r.stddev = r.covariance.diagonal().cwiseSqrt();
  r.status = LeastSquaresStatus::Solved;
  r.message = "solved";
  return r;
}

double fit_percent(const std::vector<double>& y, const std::vector<double>& yhat) {
  return analysis::fit_percent(y, yhat);  // the one definition (analysis/fit_metrics.hpp)
}

double relative_error_pct(const std::vector<double>& y, const std::vector<double>& yhat) {
  assert(y.size() == yhat.size());
  double num = 0.0, den = 0.0;
  for (size_t k = 0; k < y.size(); ++k) {
    num += (y[k] - yhat[k]) * (y[k] - yhat[k]);
    den += y[k] * y[k];
  }
  if (!(den > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * std::sqrt(num / den);
}

}  // namespace jointdyn::identify
