// jointdyn/identify/noise_levels.cpp: quantization lattices, start and residual-based noise
// levels, and the outliers of the first solve (issue 11).
#include "identify/noise_levels.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/format.hpp"

namespace jointdyn::identify {

const char* to_string(NoiseSource s) {
  switch (s) {
    case NoiseSource::Given: return "given";
    case NoiseSource::Residual: return "residual";
    case NoiseSource::QuantizationFloor: return "quantization floor";
    case NoiseSource::SecondDifference: return "second difference";
  }
  return "?";
}

double lattice_step(const std::vector<double>& y) {
  if (y.size() < 20) return kNaN;
  double scale = 0.0;
  for (double v : y) scale = std::max(scale, std::abs(v));
  // Differences below this are a repeated value (CSV rounding of the same count is exact, but a
  // unit conversion may leave a few ulps).
  const double zero = 1e-9 * scale + 1e-300;
  std::vector<double> d;
  d.reserve(y.size());
  bool repeats = false;
  for (size_t k = 1; k < y.size(); ++k) {
    const double a = std::abs(y[k] - y[k - 1]);
    if (a > zero) d.push_back(a);
    else repeats = true;
  }
  if (d.size() < 20) return kNaN;
  const double dmin = *std::min_element(d.begin(), d.end());
  std::vector<double> quotient;  // d / n for the differences on the lattice
  quotient.reserve(d.size());
  bool several_multiples = false;
  for (double a : d) {
    const double q = a / dmin, n = std::round(q);
    if (std::abs(q - n) > 0.02) continue;
    quotient.push_back(a / n);
    several_multiples = several_multiples || n > 1.5;
  }
  // At least 99 % on the lattice (a glitch or two may be off it), and either repeated values or
  // several multiples: a noiseless ramp has equal differences but is no lattice.
  if (static_cast<double>(quotient.size()) < 0.99 * static_cast<double>(d.size())) return kNaN;
  if (!repeats && !several_multiples) return kNaN;
  const auto mid = quotient.begin() + static_cast<long>(quotient.size() / 2);
  std::nth_element(quotient.begin(), mid, quotient.end());
  return *mid;
}

namespace internal {

namespace {

const char* const kNames[] = {"position", "velocity", "current"};
const char* const kUnits[] = {"rad", "rad/s", "A"};

const std::vector<double>& channel(const Measurement& m, int state) {
  return state == 0 ? m.position_rad : state == 1 ? m.velocity_rad_s : m.current_A;
}
double given(const Measurement& m, int state) {
  return state == 0 ? m.position_noise_rad : state == 1 ? m.velocity_noise_rad_s : m.current_noise_A;
}

double median_of(std::vector<double> v) {
  const size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(h), v.end());
  const double hi = v[h];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<long>(h)));
}

std::string g4(double v) { return core::format_g(v, 4); }

//! A tiny positive level for a channel whose residuals vanish (noise-free data), as estimate_noise.
double least_level(const std::vector<double>& y) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  return std::max(1e-9 * (*hi - *lo), 1e-15);
}

}  // namespace

double ChannelLevel::floor() const { return std::isnan(step) ? 0.0 : step / std::sqrt(12.0); }

std::vector<RecordLevels> start_levels(const std::vector<Measurement>& records) {
  std::vector<RecordLevels> out(records.size());
  for (size_t r = 0; r < records.size(); ++r)
    for (int s = 0; s < 3; ++s) {
      const std::vector<double>& y = channel(records[r], s);
      ChannelLevel& c = out[r][static_cast<size_t>(s)];
      if (y.empty()) continue;
      c.present = true;
      c.step = lattice_step(y);
      const double g = given(records[r], s);
      if (!std::isnan(g)) {
        c.source = NoiseSource::Given;
        c.level = g;
      } else {
        const double d2 = estimate_noise(y);
        c.source = d2 >= c.floor() ? NoiseSource::SecondDifference : NoiseSource::QuantizationFloor;
        c.level = std::max(d2, c.floor());
      }
      c.start = c.level;
    }
  return out;
}

std::vector<std::array<double, 3>> level_values(const std::vector<RecordLevels>& levels) {
  std::vector<std::array<double, 3>> out(levels.size());
  for (size_t r = 0; r < levels.size(); ++r)
    for (size_t s = 0; s < 3; ++s) out[r][s] = levels[r][s].present ? levels[r][s].level : kNaN;
  return out;
}

ResidualScan scan_residuals(const FitProblem& problem, const std::vector<RecordLevels>& current,
                            double outlier_sigmas) {
  ResidualScan scan;
  scan.levels = current;
  const auto& costs = problem.record_costs();
  double rows = 0;
  for (const auto& c : costs) rows += static_cast<double>(c->rows());
  for (const auto& f : problem.frf_costs()) rows += f->num_residuals();
  // Each channel's share of the fitted unknowns: SSE / N underestimates sigma^2 by (N_all - p) / N_all.
  const double dof_factor = rows / std::max(1.0, rows - problem.num_free());
  for (size_t r = 0; r < costs.size(); ++r) {
    const RecordCost& rc = *costs[r];
    std::vector<std::vector<double>> sims =
        rc.simulate_channels(problem.theta(), problem.extra()[r].data(), problem.terms().data());
    const double dq0 = rc.profiled_q0(sims);
    for (size_t j = 0; j < rc.channels().size(); ++j) {
      const ChannelData& cd = rc.channels()[j];
      const std::vector<double>& y = *cd.y;
      ChannelLevel& lv = scan.levels[r][static_cast<size_t>(cd.state)];
      std::vector<double> res(y.size()), dev(y.size());
      for (size_t k = 0; k < y.size(); ++k) res[k] = y[k] - sims[j][k] - (cd.state == 0 ? dq0 : 0.0);
      const double med = median_of(res);
      for (size_t k = 0; k < y.size(); ++k) dev[k] = std::abs(res[k] - med);
      // Robust sigma (1.4826 MAD), not below the quantization level: at rest a quantized
      // channel's residuals are one constant each, and their MAD says nothing about the noise.
      const double sigma = std::max(1.4826 * median_of(dev), lv.floor());
      ChannelOutliers out;
      out.record = r;
      out.state = cd.state;
      out.samples = y.size();
      out.sigma = sigma;
      double sse = 0;
      size_t n = 0;
      for (size_t k = 0; k < y.size(); ++k) {
        const double z = sigma > 0 ? dev[k] / sigma : 0.0;
        if (outlier_sigmas > 0 && sigma > 0 && z > outlier_sigmas) {
          out.index.push_back(k);
          out.worst_sigmas = std::max(out.worst_sigmas, z);
        } else {
          sse += res[k] * res[k];
          ++n;
        }
      }
      if (!out.index.empty()) scan.outliers.push_back(out);
      if (lv.source == NoiseSource::Given || n == 0) continue;
      const double rms = std::sqrt(sse / static_cast<double>(n) * dof_factor);
      const double level = std::max({rms, lv.floor(), least_level(y)});
      scan.max_change = std::max(scan.max_change, std::abs(std::log(level / lv.level)));
      lv.source = rms >= lv.floor() ? NoiseSource::Residual : NoiseSource::QuantizationFloor;
      scan.floor_binds = scan.floor_binds || lv.source == NoiseSource::QuantizationFloor;
      lv.level = level;
    }
  }
  return scan;
}

namespace {
//! A lattice channel that holds one value for two samples in a row somewhere.
bool repeats(const std::vector<double>& y) {
  for (size_t k = 1; k < y.size(); ++k)
    if (y[k] == y[k - 1]) return true;
  return false;
}

//! One channel's runs of equal samples as its rows stream in (run_robust_covariance): each run's
//! score G (the sum of r_k J_k) and row sum U, a column each in a block of kBlock runs; a full
//! block is finished into S (the leverage correction, the Bartlett pairs), so the memory is
//! nf x kBlock whatever the samples (n columns each of G and U were 1 MB for 10 000 samples).
class RunScores {
 public:
  static constexpr long kBlock = 64;
  RunScores(const Eigen::MatrixXd& Hinv, bool lattice, Eigen::MatrixXd* S)
      : Hinv_(Hinv), lattice_(lattice), S_(S), G_(Hinv.rows(), kBlock), U_(Hinv.rows(), kBlock),
        prev_(Eigen::VectorXd::Zero(Hinv.rows())) {}
  bool lattice() const { return lattice_; }
  //! A row r, J (g) of the channel; new_run: it starts a run.
  void add(bool new_run, double r, const Eigen::VectorXd& g) {
    if (new_run) {
      if (used_ == kBlock) flush();
      G_.col(used_).setZero();
      U_.col(used_).setZero();
      count_[static_cast<size_t>(used_)] = 0.0;
      ++used_;
    }
    const long t = used_ - 1;
    G_.col(t).noalias() += r * g;
    U_.col(t) += g;
    count_[static_cast<size_t>(t)] += 1.0;
  }
  //! The channel's last rows are in: its share of S complete.
  void finish() {
    flush();
    // The pair after the last run (G_runs = 0).
    if (lattice_) S_->noalias() += 0.5 * prev_ * prev_.transpose();
  }

 private:
  //! The block's runs, all complete, into S.
  void flush() {
    const long m = used_;
    used_ = 0;
    if (m == 0) return;
    // h = u^T H^-1 u / count, the leverage of the run's mean row: a rest's final position has
    // most of its weight on itself and the fit nearly interpolates it, so its residual is shrunk
    // by 1 - h; the score is divided by 1 - h (the jackknife / CR3 correction). A white channel
    // is runs of one: HC3.
    HU_.noalias() = Hinv_ * U_.leftCols(m);
    for (long q = 0; q < m; ++q) {
      const double h = std::min(0.95, U_.col(q).dot(HU_.col(q)) / count_[static_cast<size_t>(q)]);
      G_.col(q) /= 1.0 - h;
    }
    if (!lattice_) {
      S_->noalias() += G_.leftCols(m) * G_.leftCols(m).transpose();
      return;
    }
    // Bartlett lag 1 over neighbouring runs (the rounding error of a creeping encoder drifts from
    // one count to the next): S += sum_t (G_t + G_t-1)(G_t + G_t-1)^T / 2, t = 0..runs, G_-1 = 0;
    // the previous block's last run pairs with this block's first.
    const Eigen::VectorXd last = G_.col(m - 1);
    for (long q = m - 1; q > 0; --q) G_.col(q) += G_.col(q - 1);
    G_.col(0) += prev_;
    prev_ = last;
    S_->noalias() += 0.5 * G_.leftCols(m) * G_.leftCols(m).transpose();
  }
  const Eigen::MatrixXd& Hinv_;
  bool lattice_;
  Eigen::MatrixXd* S_;
  Eigen::MatrixXd G_, U_, HU_;
  std::array<double, kBlock> count_{};
  long used_ = 0;           //!< columns of G_, U_ in use (the last one the open run)
  Eigen::VectorXd prev_;    //!< the last finished run's corrected score (0 before the first)
};
}  // namespace

Eigen::MatrixXd run_robust_covariance(const FitProblem& problem, const std::vector<RecordLevels>& levels,
                                      const std::vector<Column>& cols, const Eigen::MatrixXd& C, double scale,
                                      const FitOptions& o, std::string* estimator) {
  const long nf = static_cast<long>(cols.size());
  const auto& costs = problem.record_costs();
  bool any = false;
  for (size_t r = 0; r < costs.size() && r < levels.size(); ++r)
    for (const auto& cd : costs[r]->channels())
      any = any || (!std::isnan(levels[r][static_cast<size_t>(cd.state)].step) && repeats(*cd.y));
  if (!any || nf == 0 || C.rows() != nf || !(scale > 0)) return C;
  const Eigen::MatrixXd Hinv = C / scale;  // (J^T J)^-1 of the weighted rows
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(nf, nf);
  Eigen::VectorXd g(nf);
  for (size_t r = 0; r < costs.size(); ++r) {
    const RecordCost& rc = *costs[r];
    const Measurement& m = rc.measurement();
    // The per-sample rows (the compressed form hands Ceres none), streamed at the solution: one
    // evaluation, nothing stored per sample. Same model as the fit's (motor terms and input
    // delay included: rc.motor()).
    const RecordCost rows(m, rc.channels(), o.tie_ke_to_kt, o.gear_ratio, Robust{o.loss, o.loss_scale},
                          m.has_position() && !o.estimate_x0, Residuals::PerSample, rc.motor());
    RowWants want{false, false, false};
    for (const Column& col : cols) {
      want.theta = want.theta || col.first == -1;
      want.terms = want.terms || col.first == kMotorBlock;
      want.extra = want.extra || (col.first >= 0 && static_cast<size_t>(col.first) == r);
    }
    std::vector<RunScores> runs;
    runs.reserve(rc.channels().size());
    for (const ChannelData& cd : rc.channels())
      runs.emplace_back(Hinv, !std::isnan(levels[r][static_cast<size_t>(cd.state)].step), &S);
    const double* par[3] = {problem.theta(), problem.extra()[r].data(), problem.terms().data()};
    const bool ok = rows.for_each_weighted_row(par, want, [&](const WeightedRow& w) {
      RunScores& rs = runs[w.channel];
      const std::vector<double>& y = *rc.channels()[w.channel].y;
      for (long c = 0; c < nf; ++c) {
        const Column& col = cols[static_cast<size_t>(c)];
        g(c) = col.first == -1           ? w.d_theta[col.second]
               : col.first == kMotorBlock ? (w.d_terms ? w.d_terms[col.second] : 0.0)
               : col.first >= 0 && static_cast<size_t>(col.first) == r ? w.d_extra[col.second]
                                                                       : 0.0;
      }
      // A run of equal samples starts (every sample of a channel off the lattice).
      rs.add(w.k == 0 || !(rs.lattice() && y[w.k] == y[w.k - 1]), w.r, g);
    });
    if (!ok) return C;
    for (RunScores& rs : runs) rs.finish();
  }
  *estimator = "run-robust";
  return Hinv * S * Hinv;
}

void report_outliers(const std::vector<Measurement>& records, const std::vector<ChannelOutliers>& found,
                     double outlier_sigmas, bool refined_robustly, FitSummary* s) {
  for (const auto& f : found) {
    const Measurement& m = records[f.record];
    OutlierReport o;
    o.source = m.source;
    o.channel = kNames[f.state];
    o.count = f.index.size();
    o.samples = f.samples;
    o.sigma = f.sigma;
    o.worst_sigmas = f.worst_sigmas;
    std::string where;
    for (size_t i = 0; i < f.index.size() && i < 10; ++i) {
      const size_t k = f.index[i];
      o.times_s.push_back(m.t_s[k]);
      o.lines.push_back(k < m.line.size() ? m.line[k] : 0);
      where += (where.empty() ? "" : ", ") + g4(m.t_s[k]) + " s" +
               (o.lines.back() > 0 ? " (line " + std::to_string(o.lines.back()) + ")" : "");
    }
    const bool isolated = static_cast<double>(o.count) <= 0.01 * static_cast<double>(o.samples);
    std::string what;
    if (refined_robustly)
      what = "; the fit was refined with a Cauchy loss (scale 3 sigma) so they do not pull it";
    else if (!isolated)
      what = "; too many to be glitches: the model does not explain these samples (--loss cauchy would "
             "down-weight them)";
    s->warnings.push_back(m.source + ": " + o.channel + ": " + std::to_string(o.count) + " outlier(s) beyond " +
                          g4(outlier_sigmas) + " sigma of the residuals (worst " + g4(o.worst_sigmas) + " sigma, sigma " +
                          g4(o.sigma) + " " + kUnits[f.state] + ") at t = " + where + (o.count > 10 ? ", ..." : "") +
                          what);
    s->outliers.push_back(std::move(o));
  }
}

void report_levels(const std::vector<RecordLevels>& levels, FitSummary* s) {
  for (size_t r = 0; r < s->records.size() && r < levels.size(); ++r)
    for (auto& cf : s->records[r].channels)
      for (size_t st = 0; st < 3; ++st)
        if (cf.channel == kNames[st]) {
          cf.noise_source = levels[r][st].source;
          cf.noise_start = levels[r][st].start;
          cf.lattice_step = levels[r][st].step;
        }
  for (auto& t : s->totals) {
    bool found = false;
    for (const auto& rf : s->records)
      for (const auto& cf : rf.channels)
        if (cf.channel == t.channel && !found && cf.noise == t.noise) {
          t.noise_source = cf.noise_source;
          t.noise_start = cf.noise_start;
          t.lattice_step = cf.lattice_step;
          found = true;
        }
    if (!found) t.noise_source = std::isnan(t.noise) ? NoiseSource::Given : NoiseSource::Residual;
  }
  for (auto& f : s->frf_channels) f.noise_source = std::isnan(f.noise) ? NoiseSource::Given : NoiseSource::Residual;
}

}  // namespace internal
}  // namespace jointdyn::identify
