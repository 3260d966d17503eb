// jointdyn/identify/record_cost.cpp: whole-record residuals with forward-mode autodiff (Jets).
#include "identify/record_cost.hpp"

#include "identify/gram_blocks.hpp"
#include "model/motor_terms.hpp"

#include <ceres/jet.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <type_traits>

#include <Eigen/Dense>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace jointdyn::identify::internal {

using J9 = ceres::Jet<double, kNumParams + kNumMotorTerms>;

// Calls f(theta, terms) with the scalar type Evaluate and for_each_weighted_row take: the doubles
// when no derivative is wanted, else Jets seeded with theta's derivative directions 0..kNumParams-1
// and, with the motor terms on, the terms' kNumParams.. (where JetInfo<T>::deriv reads them).
template <class F>
bool with_scalars(const double* theta, const double* terms, bool derivatives, bool motor_on, F&& f) {
  if (!derivatives) return f(theta, terms);
  if (motor_on) {
    J9 th[kNumParams], t9[kNumMotorTerms];
    for (int i = 0; i < kNumParams; ++i) th[i] = J9(theta[i], i);
    for (int i = 0; i < kNumMotorTerms; ++i) t9[i] = J9(terms[i], kNumParams + i);
    return f(static_cast<const J9*>(th), static_cast<const J9*>(t9));
  }
  using J6 = ceres::Jet<double, kNumParams>;
  J6 th[kNumParams];
  for (int i = 0; i < kNumParams; ++i) th[i] = J6(theta[i], i);
  return f(static_cast<const J6*>(th), static_cast<const J6*>(nullptr));
}

struct RecordCost::JetBuffer {
  std::vector<ceres::Jet<double, kNumParams>> rows;
  std::vector<J9> rows_motor;  //!< the same with the motor terms' derivatives
};

RecordCost::RecordCost(const Measurement& m, std::vector<ChannelData> channels, bool tie, double n, Robust robust,
                       bool profile_q0, Residuals form, MotorModel motor)
    : m_(m), ch_(std::move(channels)), tie_(tie), n_(n), robust_(robust), form_(form), mm_(motor),
      buf_j_(std::make_unique<JetBuffer>()) {
  assert(mm_.delay_samples >= 0);
  assert(form != Residuals::Compressed || robust.kind == LossKind::Squared);
  for (size_t j = 0; j < ch_.size(); ++j)
    if (ch_[j].state == 0) pos_channel_ = static_cast<int>(j);
  profile_q0_ = profile_q0 && pos_channel_ >= 0;
  const int compressed = mm_.on ? kCompressedRowsMotor : kCompressedRows;
  num_residuals_ = form == Residuals::Compressed ? compressed : static_cast<int>(m.size() * ch_.size());
}

RecordCost::~RecordCost() = default;

namespace {
//! Flushes subnormal results to zero and reads subnormal operands as zero (x86 MXCSR FTZ | DAZ)
//! for the scope, restoring the caller's mode after. Decaying states and sensitivities (d x_k /
//! d x0 of the damped modes, the speed during a long rest) underflow into subnormals, which a
//! factor like 0.9975 per step never brings to zero (it rounds back to the same subnormal), and
//! every operation on them costs ~100 cycles: a 1e6-sample fit spent 27 % more per sample than a
//! 1e5 one until this guard (bench/bm_scaling). The change to any result is below 1e-308.
struct SubnormalsAreZero {
#if defined(__SSE2__)
  unsigned saved = _mm_getcsr();
  SubnormalsAreZero() { _mm_setcsr(saved | 0x8040u); }
  ~SubnormalsAreZero() { _mm_setcsr(saved); }
#else
  SubnormalsAreZero() = default;
#endif
  SubnormalsAreZero(const SubnormalsAreZero&) = delete;
  SubnormalsAreZero& operator=(const SubnormalsAreZero&) = delete;
};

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
T RecordCost::input(size_t k, const T* tm) const {
  const size_t d = static_cast<size_t>(mm_.delay_samples);
  const T V(m_.voltage_V[k >= d ? k - d : 0]);
  if (!tm) return V;
  return model::motor_voltage(V, tm[kOffset], tm[kDeadzone], mm_.deadzone);
}

template <typename T, typename Row>
bool RecordCost::for_each_row(const T* th, const T* tm, const double* ex, bool want_S, Row&& row) const {
  const SubnormalsAreZero ftz;
  const model::Lumped<T> p = lumped_from_theta(th, tie_, n_);
  const model::ContinuousSS<T> c = model::state_space(p);
  const size_t n = m_.size(), nc = ch_.size();
  // The position is tracked as its error against the measured position, e_k = q_k - y_k, not as
  // q_k: A's first column is zero (nothing depends on q), so q_k+1 = q_k + dq_k exactly and
  // e_k+1 = e_k + dq_k - (y_k+1 - y_k), where the data difference is exact (Sterbenz) and e stays
  // near the noise level. Accumulating q itself rounds at ulp(q) per sample: a 1e6-sample step
  // record reaching 9600 rad (ulp 2e-12) drifted 0.02 sigma coherently, the cost jittered by more
  // than its convergence tolerance between parameters 1e-12 apart, and Levenberg-Marquardt
  // wandered for dozens of rejected steps (bench/bm_fit, BM_FitStepScaling/1000000).
  const std::vector<double>* ypos = pos_channel_ >= 0 ? ch_[static_cast<size_t>(pos_channel_)].y : nullptr;
  T x[3] = {T(ex[0]) - T(ypos ? (*ypos)[0] : 0.0), T(ex[1]), T(ex[2])};
  // S = d x_k / d x0 (3x3, doubles): S_0 = I, S_k+1 = Ad S_k. Offsets enter with derivative 1.
  double S[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double dt_cached = -1.0;
  model::DiscreteSS<T> d = zero_discrete<T>();
  for (size_t k = 0; k < n; ++k) {
    for (size_t j = 0; j < nc; ++j) {
      const ChannelData& cd = ch_[j];
      // Measured values, offsets and weights are plain doubles: Jet-scalar operations, not Jets
      // with zero derivatives (the same values, without their multiplications by zero).
      const T err = cd.state == 0 ? x[0] : x[cd.state] - (*cd.y)[k];
      const T r = (err + ex[3 + cd.state]) * (1.0 / cd.sigma);
      if (!std::isfinite(JetInfo<T>::value(r))) return false;
      row(k, j, r, want_S ? S[cd.state] : nullptr);
    }
    if (k + 1 == n) break;
    const double dt = m_.t_s[k + 1] - m_.t_s[k];
    // 1e-9, not 1e-12: time stamps k*dt with a decimal dt (5e-4 s) jitter by ~|t| eps, so past
    // ~10 s a 1e-12 test re-ran expm (on Jets) nearly every sample (found by bench/bm_scaling).
    if (std::abs(dt - dt_cached) > 1e-9 * dt) {
      d = model::discretize_zoh(c, dt);
      dt_cached = dt;
    }
    // Ad's first column is e1 (exactly, in exact arithmetic; expm returns it to the last bit too).
    T dq = d.Ad(0, 1) * x[1] + d.Ad(0, 2) * x[2];
    T nx1 = d.Ad(1, 1) * x[1] + d.Ad(1, 2) * x[2];
    T nx2 = d.Ad(2, 1) * x[1] + d.Ad(2, 2) * x[2];
    auto drive = [&](const auto& u) { dq += d.bd(0) * u, nx1 += d.bd(1) * u, nx2 += d.bd(2) * u; };
    const size_t delay = static_cast<size_t>(mm_.delay_samples);
    if (tm) drive(input(k, tm));                             // the input depends on the motor terms
    else drive(m_.voltage_V[k >= delay ? k - delay : 0]);  // the measured voltage: a scalar
    // Coulomb friction as a load torque held over the sample (model/motor_terms.hpp): stuck,
    // the sample ends at rest exactly.
    bool stuck = false;
    if (tm && mm_.coulomb) {
      const T f = model::held_coulomb_torque(d, nx1, tm[kFc], &stuck);
      dq += d.ed(0) * f;
      nx2 += d.ed(2) * f;
      nx1 = stuck ? T(0.0) : nx1 + d.ed(1) * f;
    }
    x[0] = ypos ? x[0] + (dq - ((*ypos)[k + 1] - (*ypos)[k])) : x[0] + dq;
    x[1] = nx1;
    x[2] = nx2;
    if (want_S) {
      // Stuck, f = fstop depends on the state: d x+ / d x = Ad - ed Ad(1, :) / ed(1).
      double A[3][3];
      for (int r = 0; r < 3; ++r)
        for (int q = 0; q < 3; ++q) A[r][q] = JetInfo<T>::value(d.Ad(r, q));
      if (stuck) {
        const double e1 = JetInfo<T>::value(d.ed(1));
        for (int r = 0; r < 3; ++r)
          for (int q = 0; q < 3; ++q)
            A[r][q] = r == 1 ? 0.0 : A[r][q] - JetInfo<T>::value(d.ed(r)) * JetInfo<T>::value(d.Ad(1, q)) / e1;
      }
      double nS[3][3];
      for (int r = 0; r < 3; ++r)
        for (int cc = 0; cc < 3; ++cc) {
          double acc = 0;
          for (int q = 0; q < 3; ++q) acc += A[r][q] * S[q][cc];
          nS[r][cc] = acc;
        }
      std::memcpy(S, nS, sizeof S);
    }
  }
  return true;
}

template <typename T>
bool RecordCost::weigh_row(const T& r, const double* x0_row, const RowOut& o) const {
  // One weighted row: the robust loss maps r to sign(r) sqrt(rho(r^2)), whose derivative is
  // rho'(r^2) r / sqrt(rho(r^2)) times dr (checked against numeric differences in the tests).
  // x0_row: d r / d [q0, q'0, i0, offsets] before that factor (read only when o.d_extra is set).
  const double rv = JetInfo<T>::value(r);
  double scale = 1.0, out = rv;
  if (robust_.kind != LossKind::Squared) {
    double rho = 0.0, drho = 1.0;
    robust_.eval(rv * rv, &rho, &drho);
    out = std::copysign(std::sqrt(rho), rv);
    scale = out != 0.0 ? drho * rv / out : 1.0;
  }
  if (!std::isfinite(out)) return false;
  *o.r = out;
  if (o.d_theta)
    for (int i = 0; i < kNumParams; ++i) o.d_theta[i] = scale * JetInfo<T>::deriv(r, i);
  if (o.d_terms)
    for (int i = 0; i < kNumMotorTerms; ++i) o.d_terms[i] = scale * JetInfo<T>::deriv(r, kNumParams + i);
  if (o.d_extra)
    for (int i = 0; i < 6; ++i) o.d_extra[i] = scale * x0_row[i];
  return true;
}

namespace {
//! d r / d [q0, q'0, i0, offsets] of an unprofiled row, before the loss: S / sigma and the
//! channel's offset.
void x0_row_of(const double* S, const ChannelData& cd, double* x0_row) {
  for (int i = 0; i < 3; ++i) x0_row[i] = S[i] / cd.sigma;
  x0_row[3 + cd.state] = 1.0 / cd.sigma;
}
}  // namespace

template <typename T>
bool RecordCost::eval(const T* th, const T* tm, const double* ex, double* residuals, double** jacobians) const {
  const size_t n = m_.size(), nc = ch_.size();
  const bool want_x0 = jacobians && jacobians[1];
  const bool want_tm = mm_.on && jacobians && jacobians[2];
  // Where row `row` goes in the caller's arrays.
  auto dest = [&](size_t row) {
    RowOut o;
    o.r = residuals + row;
    if (jacobians && jacobians[0]) o.d_theta = jacobians[0] + row * kNumParams;
    if (want_tm) o.d_terms = jacobians[2] + row * kNumMotorTerms;
    if (want_x0) o.d_extra = jacobians[1] + row * 6;
    return o;
  };
  std::vector<T>* buf = nullptr;
  if constexpr (std::is_same_v<T, double>) buf = &buf_d_;
  else if constexpr (std::is_same_v<T, J9>) buf = &buf_j_->rows_motor;
  else buf = &buf_j_->rows;
  if (profile_q0_) buf->resize(n);
  if (profile_q0_ && want_x0) buf_s_.resize(2 * n);
  T sum_r(0.0);
  double sum_s1 = 0.0, sum_s2 = 0.0;
  bool finite = true;
  const bool ok = for_each_row(th, tm, ex, want_x0, [&](size_t k, size_t j, const T& r, const double* S) {
    const ChannelData& cd = ch_[j];
    if (profile_q0_ && static_cast<int>(j) == pos_channel_) {
      (*buf)[k] = r;  // centred below, once the mean is known
      sum_r += r;
      if (want_x0) {
        buf_s_[2 * k] = S[1];
        buf_s_[2 * k + 1] = S[2];
        sum_s1 += S[1];
        sum_s2 += S[2];
      }
      return;
    }
    double x0_row[6] = {0, 0, 0, 0, 0, 0};
    if (want_x0) x0_row_of(S, cd, x0_row);
    finite = weigh_row(r, x0_row, dest(k * nc + j)) && finite;
  });
  if (!ok || !finite) return false;
  if (profile_q0_) {
    const ChannelData& cd = ch_[static_cast<size_t>(pos_channel_)];
    const double nn = static_cast<double>(n);
    const T mean = sum_r * T(1.0 / nn);
    for (size_t k = 0; k < n; ++k) {
      // Centred too: d/dx0 of (q_k - mean q); q0 and the position offset drop out.
      double x0_row[6] = {0, 0, 0, 0, 0, 0};
      if (want_x0) {
        x0_row[1] = (buf_s_[2 * k] - sum_s1 / nn) / cd.sigma;
        x0_row[2] = (buf_s_[2 * k + 1] - sum_s2 / nn) / cd.sigma;
      }
      if (!weigh_row((*buf)[k] - mean, x0_row, dest(k * nc + static_cast<size_t>(pos_channel_)))) return false;
    }
  }
  return true;
}

template <typename T>
bool RecordCost::stream(const T* th, const T* tm, const double* ex, const RowWants& want, const RowSink& sink) const {
  const size_t n = m_.size();
  const bool want_x0 = want.extra;
  // The profiled position rows are centred by their mean: a first pass sums them (the same sums
  // in the same order as eval's, so the rows are eval's to the last bit), the second centres
  // each row as it comes instead of keeping n of them.
  T sum_r(0.0);
  double sum_s1 = 0.0, sum_s2 = 0.0;
  if (profile_q0_) {
    const bool ok = for_each_row(th, tm, ex, want_x0, [&](size_t, size_t j, const T& r, const double* S) {
      if (static_cast<int>(j) != pos_channel_) return;
      sum_r += r;
      if (want_x0) sum_s1 += S[1], sum_s2 += S[2];
    });
    if (!ok) return false;
  }
  const double nn = static_cast<double>(n);
  const T mean = sum_r * T(1.0 / nn);
  double d_theta[kNumParams], d_extra[6], d_terms[kNumMotorTerms];
  WeightedRow w;
  RowOut o;
  o.r = &w.r;
  o.d_theta = want.theta ? d_theta : nullptr;
  o.d_extra = want_x0 ? d_extra : nullptr;
  o.d_terms = mm_.on && want.terms ? d_terms : nullptr;
  w.d_theta = o.d_theta, w.d_extra = o.d_extra, w.d_terms = o.d_terms;
  bool finite = true;
  const bool ok = for_each_row(th, tm, ex, want_x0, [&](size_t k, size_t j, const T& r, const double* S) {
    if (!finite) return;
    const ChannelData& cd = ch_[j];
    double x0_row[6] = {0, 0, 0, 0, 0, 0};
    const bool profiled = profile_q0_ && static_cast<int>(j) == pos_channel_;
    if (profiled && want_x0) {
      x0_row[1] = (S[1] - sum_s1 / nn) / cd.sigma;
      x0_row[2] = (S[2] - sum_s2 / nn) / cd.sigma;
    } else if (want_x0) {
      x0_row_of(S, cd, x0_row);
    }
    finite = profiled ? weigh_row(r - mean, x0_row, o) : weigh_row(r, x0_row, o);
    if (!finite) return;
    w.k = k;
    w.channel = j;
    sink(w);
  });
  return ok && finite;
}

bool RecordCost::for_each_weighted_row(double const* const* par, const RowWants& want, const RowSink& sink) const {
  // The scalar type Evaluate takes for these blocks (Jets whenever a derivative is wanted: their
  // values are not always the doubles' to the last bit).
  const double* tm = mm_.on ? par[2] : nullptr;
  const bool derivatives = want.theta || want.extra || (mm_.on && want.terms);
  return with_scalars(par[0], tm, derivatives, mm_.on,
                      [&](const auto* th, const auto* t) { return stream(th, t, par[1], want, sink); });
}

using gram::CentredAccumulator;
using gram::kBlockRows;
using gram::PlainAccumulator;

bool RecordCost::eval_compressed_cost(const double* th, const double* tm, const double* ex, double* residuals) const {
  // ||r||^2 without derivatives: plain rows summed, the profiled position channel by Welford's
  // running variance (its centred sum of squares).
  double ss = 0.0, count = 0.0, mean = 0.0, m2 = 0.0;
  const bool ok = for_each_row(th, tm, ex, false, [&](size_t, size_t j, const double& r, const double*) {
    if (profile_q0_ && static_cast<int>(j) == pos_channel_) {
      count += 1.0;
      const double dlt = r - mean;
      mean += dlt / count;
      m2 += dlt * (r - mean);
    } else {
      ss += r * r;
    }
  });
  if (!ok) return false;
  const int rows = num_residuals_;
  for (int i = 0; i + 1 < rows; ++i) residuals[i] = 0.0;
  residuals[rows - 1] = std::sqrt(ss + m2);
  return std::isfinite(residuals[rows - 1]);
}

template <int ND>
bool RecordCost::accumulate_compressed(const double* th_d, const double* tm_d, const double* ex) const {
  // ND derivatives: theta (6) and the motor terms (3) when on. One accumulator per channel, so
  // a channel's share can be reweighted later (set_sigma) without simulating again.
  constexpr int kCols = ND + 6 + 1;
  using JN = ceres::Jet<double, ND>;
  JN th[kNumParams], tm[kNumMotorTerms];
  for (int i = 0; i < kNumParams; ++i) th[i] = JN(th_d[i], i);
  if constexpr (ND > kNumParams)
    for (int i = 0; i < kNumMotorTerms; ++i) tm[i] = JN(tm_d[i], kNumParams + i);
  std::vector<PlainAccumulator<kCols>> plain(ch_.size());
  CentredAccumulator<kCols> centred;
  const JN* tmp = ND > kNumParams ? tm : nullptr;
  const bool ok = for_each_row(th, tmp, ex, true, [&](size_t, size_t j, const JN& r, const double* S) {
    const ChannelData& cd = ch_[j];
    const bool profiled = profile_q0_ && static_cast<int>(j) == pos_channel_;
    typename PlainAccumulator<kCols>::RowBlock* blk = nullptr;
    Eigen::Index row = 0;
    if (profiled) {
      if (centred.used == kBlockRows) centred.flush();
      blk = &centred.blk;
      row = centred.used++;
    } else {
      PlainAccumulator<kCols>& pa = plain[j];
      if (pa.used == kBlockRows) pa.flush();
      blk = &pa.blk;
      row = pa.used++;
    }
    auto a = blk->row(row);
    for (int i = 0; i < ND; ++i) a(i) = r.v[i];
    // Profiled rows keep q0 and the position offset columns at 1/sigma: centring zeroes them.
    const double w = 1.0 / cd.sigma;
    for (int i = 0; i < 3; ++i) a(ND + i) = w * S[i];
    for (int i = 0; i < 3; ++i) a(ND + 3 + i) = i == cd.state ? w : 0.0;
    a(kCols - 1) = r.a;
  });
  if (!ok) return false;
  for (size_t j = 0; j < ch_.size(); ++j) {
    const bool profiled = profile_q0_ && static_cast<int>(j) == pos_channel_;
    Eigen::Map<Eigen::Matrix<double, kCols, kCols>> G(cache_gram_[j].data());
    if (profiled) {
      centred.flush();
      G = centred.M;
    } else {
      plain[j].flush();
      G = plain[j].G;
    }
    cache_sigma_[j] = ch_[j].sigma;
  }
  return true;
}

template <int ND>
bool RecordCost::factor_compressed(double* residuals, double** jacobians) const {
  constexpr int kCols = ND + 6 + 1;
  using Gram = Eigen::Matrix<double, kCols, kCols>;
  Gram G = Gram::Zero();
  for (size_t j = 0; j < ch_.size(); ++j) G += Eigen::Map<const Gram>(cache_gram_[j].data());
  constexpr int np = kCols - 1;
  const Eigen::Matrix<double, np, np> N = G.template topLeftCorner<np, np>();
  const Eigen::Matrix<double, np, 1> b = G.col(np).template head<np>();
  // N = R^T R with R = Lambda^1/2 V^T D^-1 from the eigen-decomposition of the column-normalized
  // D N D (D = 1/sqrt(diag N), 0 for a column that is identically zero, such as Ke when tied).
  // Then R^T z = b with z = Lambda^-1/2 V^T D b on the non-null directions, and the last residual
  // carries the rest of ||r||^2, so the cost is exact.
  Eigen::Matrix<double, np, 1> D;
  for (int i = 0; i < np; ++i) D(i) = N(i, i) > 0 ? 1.0 / std::sqrt(N(i, i)) : 0.0;
  const Eigen::Matrix<double, np, np> Ns = D.asDiagonal() * N * D.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, np, np>> eig(Ns);
  if (eig.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, np, 1> Db = D.cwiseProduct(b);
  const double lmax = std::max(eig.eigenvalues().maxCoeff(), 0.0);
  Eigen::Matrix<double, np, np> R = Eigen::Matrix<double, np, np>::Zero();
  double zz = 0.0;
  for (int k = 0; k < np; ++k) {
    const double lam = eig.eigenvalues()(k);
    residuals[k] = 0.0;
    if (!(lam > 1e-15 * lmax)) continue;
    const double sl = std::sqrt(lam);
    const auto v = eig.eigenvectors().col(k);
    for (int i = 0; i < np; ++i) R(k, i) = D(i) > 0 ? sl * v(i) / D(i) : 0.0;
    residuals[k] = v.dot(Db) / sl;
    zz += residuals[k] * residuals[k];
  }
  residuals[np] = std::sqrt(std::max(0.0, G(np, np) - zz));
  for (int k = 0; k < kCols; ++k) {
    if (jacobians[0])
      for (int i = 0; i < kNumParams; ++i) jacobians[0][k * kNumParams + i] = k < np ? R(k, i) : 0.0;
    if (jacobians[1])
      for (int i = 0; i < 6; ++i) jacobians[1][k * 6 + i] = k < np ? R(k, ND + i) : 0.0;
    if (ND > kNumParams && jacobians[2])
      for (int i = 0; i < kNumMotorTerms; ++i)
        jacobians[2][k * kNumMotorTerms + i] = k < np ? R(k, kNumParams + i) : 0.0;
  }
  for (int k = 0; k < kCols; ++k)
    if (!std::isfinite(residuals[k])) return false;
  return true;
}

void RecordCost::set_sigma(int state, double sigma) {
  for (auto& cd : ch_)
    if (cd.state == state) cd.sigma = sigma;
}

double RecordCost::profiled_q0(const std::vector<std::vector<double>>& outputs) const {
  if (!profile_q0_) return 0.0;
  const auto& y = *ch_[static_cast<size_t>(pos_channel_)].y;
  const auto& yhat = outputs[static_cast<size_t>(pos_channel_)];
  double s = 0;
  for (size_t k = 0; k < y.size(); ++k) s += y[k] - yhat[k];
  return s / static_cast<double>(y.size());
}

bool RecordCost::Evaluate(double const* const* par, double* residuals, double** jacobians) const {
  const double* tm = mm_.on ? par[2] : nullptr;
  const bool any_jac = jacobians && (jacobians[0] || jacobians[1] || (mm_.on && jacobians[2]));
  if (form_ == Residuals::Compressed) {
    if (!any_jac) return eval_compressed_cost(par[0], tm, par[1], residuals);
    const int nt = mm_.on ? kNumMotorTerms : 0;
    const bool hit = cache_valid_ && std::equal(par[0], par[0] + kNumParams, cache_par_.begin()) &&
                     std::equal(par[1], par[1] + 6, cache_par_.begin() + kNumParams) &&
                     (!mm_.on || std::equal(tm, tm + nt, cache_par_.begin() + kNumParams + 6));
    const size_t rows = static_cast<size_t>(num_residuals_);
    double* jac[3] = {cache_j0_.data(), cache_j1_.data(), cache_j2_.data()};
    auto factor = [&] {
      return mm_.on ? factor_compressed<kNumParams + kNumMotorTerms>(cache_res_.data(), jac)
                    : factor_compressed<kNumParams>(cache_res_.data(), jac);
    };
    if (!hit) {
      cache_valid_ = false;
      const bool ok = mm_.on ? accumulate_compressed<kNumParams + kNumMotorTerms>(par[0], tm, par[1])
                             : accumulate_compressed<kNumParams>(par[0], nullptr, par[1]);
      if (!ok || !factor()) return false;
      std::copy(par[0], par[0] + kNumParams, cache_par_.begin());
      std::copy(par[1], par[1] + 6, cache_par_.begin() + kNumParams);
      if (mm_.on) std::copy(tm, tm + nt, cache_par_.begin() + kNumParams + 6);
      cache_valid_ = true;
    } else {
      // The same parameters with new noise levels (set_sigma): every entry of a channel's rows
      // is proportional to 1/sigma, so its matrix scales by (old / new)^2; no simulation.
      bool rescaled = false;
      for (size_t j = 0; j < ch_.size(); ++j) {
        if (cache_sigma_[j] == ch_[j].sigma) continue;
        const double f = (cache_sigma_[j] / ch_[j].sigma) * (cache_sigma_[j] / ch_[j].sigma);
        for (double& g : cache_gram_[j]) g *= f;
        cache_sigma_[j] = ch_[j].sigma;
        rescaled = true;
      }
      if (rescaled && !factor()) {
        cache_valid_ = false;
        return false;
      }
    }
    std::copy(cache_res_.begin(), cache_res_.begin() + static_cast<std::ptrdiff_t>(rows), residuals);
    auto out = [&](const double* src, size_t width, double* dst) {
      if (dst) std::copy(src, src + rows * width, dst);
    };
    out(cache_j0_.data(), kNumParams, jacobians[0]);
    out(cache_j1_.data(), 6, jacobians[1]);
    if (mm_.on) out(cache_j2_.data(), kNumMotorTerms, jacobians[2]);
    return true;
  }
  return with_scalars(par[0], tm, any_jac, mm_.on, [&](const auto* th, const auto* t) {
    return eval(th, t, par[1], residuals, any_jac ? jacobians : nullptr);
  });
}

std::vector<std::vector<double>> RecordCost::simulate_channels(const double* theta, const double* extra,
                                                               const double* terms) const {
  // The residual pass itself (one propagation mechanism): yhat = y + sigma r. Samples past a
  // non-finite one stay NaN.
  std::vector<std::vector<double>> out(ch_.size(), std::vector<double>(m_.size(), kNaN));
  for_each_row(theta, mm_.on ? terms : nullptr, extra, false, [&](size_t k, size_t j, const double& r, const double*) {
    out[j][k] = (*ch_[j].y)[k] + ch_[j].sigma * r;
  });
  return out;
}

FrfCost::FrfCost(const FrequencyMeasurement& f, std::vector<double> phase_rad, bool tie, double n)
    : f_(f), phase_(std::move(phase_rad)), tie_(tie), n_(n) {
}

bool FrfCost::Evaluate(double const* const* par, double* residuals, double** jacobians) const {
  using J6 = ceres::Jet<double, kNumParams>;
  J6 th[kNumParams];
  for (int i = 0; i < kNumParams; ++i) th[i] = J6(par[0][i], i);
  for (size_t k = 0; k < f_.size(); ++k) {
    J6 lm, ph;
    response(th, k, &lm, &ph);
    const double w = f_.weight.empty() ? 1.0 : f_.weight[k];
    const J6 r0 = (lm - J6(std::log(f_.magnitude[k]))) * J6(w / s_mag_);
    const J6 r1 = (ph - J6(phase_[k])) * J6(w / s_ph_);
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

bool FrfCost::set_noise_from_residuals(const double* theta) {
  double sm = 0, sp = 0;
  for (size_t k = 0; k < f_.size(); ++k) {
    double lm = 0, ph = 0;
    response(theta, k, &lm, &ph);
    const double w = f_.weight.empty() ? 1.0 : f_.weight[k];
    sm += std::pow((lm - std::log(f_.magnitude[k])) * w, 2);
    sp += std::pow((ph - phase_[k]) * w, 2);
  }
  const double n = static_cast<double>(std::max<size_t>(f_.size(), 1));
  const double a = std::sqrt(sm / n), b = std::sqrt(sp / n);
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  s_mag_ = std::max(a, 1e-9);
  s_ph_ = std::max(b, 1e-9);
  return true;
}

}  // namespace jointdyn::identify::internal
