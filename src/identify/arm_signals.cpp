// jointdyn/identify/arm_signals.cpp: cleaning, resampling, cut-off choice and filtering of an arm
// log (identify/arm_signals.hpp); the filters are identify/idim.hpp's.
#include "identify/arm_signals.hpp"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>

#include "identify/idim.hpp"

namespace jointdyn::identify {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool same_row(const ArmRecord& r, size_t a, size_t b) {
  const Eigen::Index i = static_cast<Eigen::Index>(a), j = static_cast<Eigen::Index>(b);
  if (r.q_rad.row(i) != r.q_rad.row(j) || r.tau_Nm.row(i) != r.tau_Nm.row(j)) return false;
  return r.qd_rad_s.size() == 0 || r.qd_rad_s.row(i) == r.qd_rad_s.row(j);
}

// Linear interpolation of column c of M (rows at t) at the grid points.
void interpolate(const std::vector<double>& t, const std::vector<size_t>& rows, const Eigen::MatrixXd& M,
                 const std::vector<double>& grid, Eigen::MatrixXd* out) {
  out->resize(static_cast<Eigen::Index>(grid.size()), M.cols());
  size_t k = 0;
  for (size_t g = 0; g < grid.size(); ++g) {
    while (k + 2 < rows.size() && t[rows[k + 1]] <= grid[g]) ++k;
    const size_t a = rows[k], b = rows[std::min(k + 1, rows.size() - 1)];
    const double ta = t[a], tb = t[b];
    const double w = tb > ta ? std::clamp((grid[g] - ta) / (tb - ta), 0.0, 1.0) : 0.0;
    out->row(static_cast<Eigen::Index>(g)) = (1.0 - w) * M.row(static_cast<Eigen::Index>(a)) +
                                             w * M.row(static_cast<Eigen::Index>(b));
  }
}

std::vector<double> column(const Eigen::MatrixXd& M, Eigen::Index c) {
  return std::vector<double>(M.col(c).data(), M.col(c).data() + M.rows());
}
void set_column(Eigen::MatrixXd* M, Eigen::Index c, const std::vector<double>& v) {
  M->col(c) = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

bool ArmSignalOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!std::isnan(cutoff_Hz) && !(cutoff_Hz > 0.0 && std::isfinite(cutoff_Hz)))
    return fail("cutoff_Hz should be > 0 (or NaN: from the data)");
  if (!(cutoff_factor > 0.0)) return fail("cutoff_factor should be > 0");
  if (!(energy_fraction > 0.0 && energy_fraction < 1.0)) return fail("energy_fraction should be in (0, 1)");
  if (filter_order < 1 || filter_order > 16) return fail("filter_order should be in 1..16");
  if (decimation < 0) return fail("decimation should be >= 0 (0: automatic)");
  if (edge_samples < -1) return fail("edge_samples should be >= 0 (-1: automatic)");
  return true;
}

double motion_bandwidth_Hz(const Eigen::MatrixXd& q, double fs, double fraction) {
  const Eigen::Index n = q.rows();
  if (n < 8) return std::numeric_limits<double>::quiet_NaN();
  Eigen::FFT<double> fft;
  // Zero-padded to a power of two: kissfft is O(N^2) on a length with a large prime factor.
  size_t nfft = 1;
  while (nfft < static_cast<size_t>(n)) nfft *= 2;
  std::vector<double> power(nfft / 2 + 1, 0.0);
  const Eigen::VectorXd tt = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  for (Eigen::Index c = 0; c < q.cols(); ++c) {
    // Detrend (least-squares line), window, transform.
    const double mean = q.col(c).mean();
    const double slope = tt.dot(q.col(c)) / tt.squaredNorm();
    std::vector<double> x(nfft, 0.0);
    for (Eigen::Index k = 0; k < n; ++k) {
      const double hann = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(k) / static_cast<double>(n - 1));
      x[static_cast<size_t>(k)] = (q(k, c) - mean - slope * tt[k]) * hann;
    }
    std::vector<std::complex<double>> X;
    fft.fwd(X, x);
    for (size_t k = 1; k < power.size(); ++k) power[k] += std::norm(X[k]);
  }
  double total = 0.0;
  for (double p : power) total += p;
  if (!(total > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  double cum = 0.0;
  for (size_t k = 1; k < power.size(); ++k) {
    cum += power[k];
    if (cum >= fraction * total) return static_cast<double>(k) * fs / static_cast<double>(nfft);
  }
  return fs / 2.0;
}

bool arm_signals(const ArmRecord& r, const ArmSignalOptions& o, ArmSignals* s, std::string* why) {
  *s = ArmSignals{};
  const size_t N = r.t_s.size();
  s->raw_rows = N;
  const int n = r.dof();
  auto bad = [&](const std::string& m) {
    *why = m;
    return false;
  };
  if (!r.q_rad.allFinite() || !r.tau_Nm.allFinite() || (r.qd_rad_s.size() && !r.qd_rad_s.allFinite()))
    return bad("the log has NaN or inf values");
  // 1. Rows kept: time increasing, not a repeat of the previous row.
  std::vector<size_t> rows;
  for (size_t k = 0; k < N; ++k) {
    if (!rows.empty() && !(r.t_s[k] > r.t_s[rows.back()])) {
      ++s->out_of_order_rows;
      continue;
    }
    if (o.drop_repeated_rows && k > 0 && same_row(r, k, k - 1)) {
      ++s->repeated_rows;
      continue;
    }
    rows.push_back(k);
  }
  if (rows.size() < 16) return bad("fewer than 16 usable rows in the log");
  // 2. Uniform grid at the median spacing.
  std::vector<double> dts;
  for (size_t k = 1; k < rows.size(); ++k) dts.push_back(r.t_s[rows[k]] - r.t_s[rows[k - 1]]);
  std::vector<double> sorted = dts;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double dt = sorted[sorted.size() / 2];
  for (double d : dts)
    if (d > 3.0 * dt) ++s->gaps, s->max_gap_s = std::max(s->max_gap_s, d);
  const double t0 = r.t_s[rows.front()], t1 = r.t_s[rows.back()];
  const size_t M = static_cast<size_t>(std::floor((t1 - t0) / dt + 1e-9)) + 1;
  s->t_s.resize(M);
  for (size_t k = 0; k < M; ++k) s->t_s[k] = t0 + static_cast<double>(k) * dt;
  s->sample_rate_Hz = 1.0 / dt;
  Eigen::MatrixXd q, qd;
  interpolate(r.t_s, rows, r.q_rad, s->t_s, &q);
  interpolate(r.t_s, rows, r.tau_Nm, s->t_s, &s->tau);
  if (r.qd_rad_s.size()) interpolate(r.t_s, rows, r.qd_rad_s, s->t_s, &qd);
  // 3. Cut-off.
  const double fs = s->sample_rate_Hz;
  s->motion_bandwidth_Hz = motion_bandwidth_Hz(q, fs, o.energy_fraction);
  s->cutoff_from_data = std::isnan(o.cutoff_Hz);
  s->cutoff_Hz = s->cutoff_from_data ? std::min(o.cutoff_factor * s->motion_bandwidth_Hz, 0.2 * fs) : o.cutoff_Hz;
  if (!(s->cutoff_Hz > 0.0)) return bad("the positions do not move: no motion bandwidth to choose a cut-off from");
  if (!(s->cutoff_Hz < 0.5 * fs))
    return bad("cut-off " + std::to_string(s->cutoff_Hz) + " Hz is not below the Nyquist frequency " +
               std::to_string(0.5 * fs) + " Hz");
  // 4. Decimation and edges.
  s->decimation = o.decimation > 0 ? o.decimation : std::max(1, static_cast<int>(std::floor(0.4 * fs / s->cutoff_Hz)));
  s->edge_samples = o.edge_samples >= 0 ? o.edge_samples : static_cast<int>(std::ceil(2.0 * fs / s->cutoff_Hz));
  const size_t need = static_cast<size_t>(2 * s->edge_samples + 4 * s->decimation);
  if (M < need)
    return bad("the log is too short for the filters: " + std::to_string(M) + " samples at " + std::to_string(fs) +
               " Hz, need " + std::to_string(need) + " (2 x " + std::to_string(s->edge_samples) + " edge samples and 4 x decimation " +
               std::to_string(s->decimation) + " at a cut-off of " + std::to_string(s->cutoff_Hz) + " Hz)");
  const Sos bw = butterworth_lowpass(o.filter_order, s->cutoff_Hz, fs);
  s->q.resize(static_cast<Eigen::Index>(M), n);
  s->qd.resize(static_cast<Eigen::Index>(M), n);
  s->qdd.resize(static_cast<Eigen::Index>(M), n);
  // filtfilt's reflection over the edge length (its default, 3 x order samples, leaves a transient
  // that the edges do not absorb when the log starts in motion: 1 % of q'' at the cut on the PUMA);
  // those samples are dropped anyway.
  const int pad = s->edge_samples;
  for (int j = 0; j < n; ++j) {
    const std::vector<double> qf = filtfilt(bw, column(q, j), pad);
    set_column(&s->q, j, qf);
    const std::vector<double> v = qd.size() ? filtfilt(bw, column(qd, j), pad) : central_difference(qf, dt);
    set_column(&s->qd, j, v);
    set_column(&s->qdd, j, central_difference(v, dt));
  }
  // The edges go before the decimation (as identify/mechanical.cpp does): decimate()'s filter,
  // far longer than the edges, would otherwise carry the differentiator's edge errors into the rows kept.
  const size_t E = static_cast<size_t>(s->edge_samples);
  for (size_t k : decimation_indices(M - 2 * E, s->decimation)) s->used.push_back(E + k);
  return true;
}

}  // namespace jointdyn::identify
