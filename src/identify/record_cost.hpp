// jointdyn/identify/record_cost.hpp: INTERNAL. The cost functions of the fit: one per
// time-domain record (its whole simulation, so the ZOH matrices are computed once per evaluation
// for each distinct step dt) and one per frequency-response record. They have the shape of a
// ceres::CostFunction (num_residuals(), Evaluate(parameters, residuals, jacobians)) without
// deriving from it, so no header includes Ceres: identify/fit_problem.cpp hands them to Ceres
// through a forwarding adapter, and the Jets live in record_cost.cpp.
// Parameter block 0: theta = log [J, B, R, L, Kt, Ke] (Ke replaced by Kt when tied).
// Parameter block 1 (time records only): [q0, q'0, i0, offset_q, offset_q', offset_i].
// Parameter block 2 (only with the motor terms on, MotorModel::on): [Fc, offset, deadzone],
// linear (not log) and shared by the records.
#pragma once
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "identify/fit.hpp"
#include "model/state_space.hpp"

namespace jointdyn::identify::internal {

//! Robust loss applied per normalized residual r: r' = sign(r) sqrt(rho(r^2)).
struct Robust {
  LossKind kind = LossKind::Squared;
  double c = 3.0;  //!< scale in noise sigmas
  //! rho(s) and rho'(s) for s = r^2.
  void eval(double s, double* rho, double* drho) const {
    const double c2 = c * c;
    switch (kind) {
      case LossKind::Squared: *rho = s; *drho = 1.0; return;
      case LossKind::Huber:
        if (s <= c2) { *rho = s; *drho = 1.0; }
        else { const double r = std::sqrt(s); *rho = 2.0 * c * r - c2; *drho = c / r; }
        return;
      case LossKind::Cauchy: *rho = c2 * std::log1p(s / c2); *drho = 1.0 / (1.0 + s / c2); return;
    }
  }
};

struct ChannelData {
  int state = 0;                    //!< 0 position, 1 velocity, 2 current
  const std::vector<double>* y = nullptr;
  double sigma = 1.0;               //!< noise std (SI)
};

template <typename T>
model::Lumped<T> lumped_from_theta(const T* th, bool tie, double n) {
  using std::exp;
  model::Lumped<T> p;
  p.J = exp(th[kJ]);
  p.B = exp(th[kB]);
  p.R = exp(th[kR]);
  p.L = exp(th[kL]);
  p.Kt = exp(th[kKt]);
  p.Kb = T(n) * (tie ? p.Kt : exp(th[kKe]));
  return p;
}

//! The motor terms of a record's simulation (FitOptions::estimate_motor_terms, input delay).
struct MotorModel {
  //! Parameter block 2 is present (some term estimated or given nonzero): the nonlinear model
  //! with derivatives for its three entries. Off: the linear model, unchanged to the last bit.
  bool on = false;
  bool coulomb = false;   //!< Fc may be nonzero (friction simulated)
  bool deadzone = false;  //!< the dead zone may be nonzero
  int delay_samples = 0;  //!< the joint sees V[k - d] (V[0] before the record)
};

//! How RecordCost hands its residuals to Ceres.
enum class Residuals {
  //! One residual per sample and channel (the weighted, robustified row).
  PerSample,
  //! kCompressedRows residuals r_c and their Jacobian J_c, built so that ||r_c||^2 = ||r||^2,
  //! J_c^T J_c = J^T J and J_c^T r_c = J^T r for the per-sample r and J of the same record.
  //! Ceres's Gauss-Newton / Levenberg-Marquardt model ||r + J d||^2 = ||r_c + J_c d||^2 + const,
  //! its gradient and its cost are therefore exact, and so is every step; but the Jacobian is
  //! never stored: the rows are folded into a 13 x 13 Gram matrix block by block while the record
  //! is simulated, so memory and time per evaluation are linear in the samples and stay in cache.
  //! Squared loss only (a robust loss reweights each row, which Ceres must see).
  Compressed,
};

//! One weighted row of a record's per-sample form (RecordCost::for_each_weighted_row): row
//! k * channels + channel of what Evaluate writes, and its derivatives by each parameter block
//! (nullptr where not asked for; d_terms also when the motor terms are off).
struct WeightedRow {
  size_t k = 0;        //!< the sample
  size_t channel = 0;  //!< index into RecordCost::channels()
  double r = 0.0;
  const double* d_theta = nullptr;  //!< kNumParams entries
  const double* d_extra = nullptr;  //!< 6 entries
  const double* d_terms = nullptr;  //!< kNumMotorTerms entries
};
//! Which derivatives a row stream carries.
struct RowWants {
  bool theta = true;
  bool extra = true;
  bool terms = true;
};
using RowSink = std::function<void(const WeightedRow&)>;

class RecordCost {
 public:
  //! Rows of the compressed form: one per column of [theta (6), extra (6)] and one for the rest
  //! (with the motor terms on, three more: kCompressedRowsMotor).
  static constexpr int kCompressedRows = kNumParams + 6 + 1;
  static constexpr int kCompressedRowsMotor = kNumParams + kNumMotorTerms + 6 + 1;
  //! Sizes of the parameter blocks: theta and extra, and the motor terms when on.
  std::vector<int> block_sizes() const {
    if (mm_.on) return {kNumParams, 6, kNumMotorTerms};
    return {kNumParams, 6};
  }
  //! profile_q0: the initial position is eliminated (variable projection): the position residual
  //! is centred, which is the residual at the optimal q0 for the current theta, and its Jacobian
  //! is the centred one (Golub-Pereyra), so theta's covariance is the marginal one.
  RecordCost(const Measurement& m, std::vector<ChannelData> channels, bool tie, double n, Robust robust,
             bool profile_q0 = false, Residuals form = Residuals::PerSample, MotorModel motor = {});
  ~RecordCost();
  RecordCost(const RecordCost&) = delete;
  RecordCost& operator=(const RecordCost&) = delete;
  //! Residuals handed to the solver: rows() per sample, or kCompressedRows.
  int num_residuals() const { return num_residuals_; }
  //! Weighted residual rows of the record (samples x channels), whatever the form handed to Ceres.
  size_t rows() const { return m_.size() * ch_.size(); }
  Residuals form() const { return form_; }
  //! The optimal q0 shift mean(y - yhat) of the position channel (0 without profiling), given
  //! simulate_channels() for the same parameters. q0 moves only the position, by itself.
  double profiled_q0(const std::vector<std::vector<double>>& outputs) const;
  //! As ceres::CostFunction::Evaluate: parameters {theta, extra} (and the motor terms when on);
  //! jacobians (row-major, per block) may be null, as may each block's.
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const;
  //! The rows Evaluate would write in the per-sample form (whatever form() is), to the last bit,
  //! handed to sink one at a time in row order instead of stored: memory independent of the
  //! samples. A profiled position channel costs a second simulation (the first sums its rows for
  //! the mean that centres them). False where Evaluate would fail (sink may have seen some rows).
  bool for_each_weighted_row(double const* const* parameters, const RowWants& want, const RowSink& sink) const;
  //! Simulated output of each channel (channels() order) at every sample, sensor offset included,
  //! for given theta, extra and motor terms (no derivatives; terms ignored when off). No default
  //! for terms: the residual noise levels were once taken without the fitted offset/friction.
  std::vector<std::vector<double>> simulate_channels(const double* theta, const double* extra,
                                                     const double* terms) const;
  const MotorModel& motor() const { return mm_; }
  const std::vector<ChannelData>& channels() const { return ch_; }
  const Measurement& measurement() const { return m_; }
  //! A new noise level for the channel of this state (0 position, 1 velocity, 2 current), as if
  //! the cost had been built with it. The compressed form's last evaluation is kept: asked
  //! again at the same parameters, it is reweighted instead of simulated again.
  void set_sigma(int state, double sigma);

 private:
  //! tm: the motor terms (nullptr when off). Jacobian block 0 takes derivatives 0..5 of the
  //! Jets, block 2 derivatives 6..8.
  template <typename T>
  bool eval(const T* th, const T* tm, const double* ex, double* residuals, double** jacobians) const;
  //! Where weigh_row puts a row: the residual and each block's derivatives (nullptr: not wanted).
  struct RowOut {
    double* r = nullptr;
    double* d_theta = nullptr;
    double* d_extra = nullptr;
    double* d_terms = nullptr;
  };
  //! The weighted, robustified row of the normalized residual r (x0_row: d r / d extra before the
  //! loss). False if not finite.
  template <typename T>
  bool weigh_row(const T& r, const double* x0_row, const RowOut& out) const;
  //! for_each_weighted_row with the parameters as T (Jets for the derivatives wanted).
  template <typename T>
  bool stream(const T* th, const T* tm, const double* ex, const RowWants& want, const RowSink& sink) const;
  bool eval_compressed_cost(const double* th, const double* tm, const double* ex, double* residuals) const;
  //! The compressed form's per-channel matrices [J r]^T [J r] at these parameters into cache_gram_.
  template <int N>
  bool accumulate_compressed(const double* th, const double* tm, const double* ex) const;
  //! The compressed residuals and Jacobians (into the cache) from cache_gram_.
  template <int N>
  bool factor_compressed(double* residuals, double** jacobians) const;
  //! Simulates the record and calls row(k, channel index, r, S) for every sample k and channel, with
  //! the normalized residual r = (yhat - y) / sigma (T: double or Jet) and S the row of
  //! d x_k / d x0 for that channel's state (nullptr unless want_S). False if r is not finite.
  template <typename T, typename Row>
  bool for_each_row(const T* th, const T* tm, const double* ex, bool want_S, Row&& row) const;
  //! The voltage the joint sees over sample k: V[k - d] (V[0] before the record), with the
  //! offset and dead zone when tm is given.
  template <typename T>
  T input(size_t k, const T* tm) const;
  struct JetBuffer;  //!< std::vector<ceres::Jet<double, kNumParams>> (and with the terms), in the .cpp
  const Measurement& m_;
  std::vector<ChannelData> ch_;
  int num_residuals_ = 0;
  bool tie_;
  double n_;
  Robust robust_;
  Residuals form_ = Residuals::PerSample;
  bool profile_q0_ = false;
  int pos_channel_ = -1;
  MotorModel mm_;
  mutable std::vector<double> buf_d_;
  mutable std::vector<double> buf_s_;  //!< d q_k / d [q'0, i0] for the centred position rows
  std::unique_ptr<JetBuffer> buf_j_;  //!< the profiled position rows with derivatives
  //! The compressed form's last evaluation with Jacobians, by parameter values: fit() asks again
  //! at the solution, where Ceres's last accepted step already evaluated it (a whole pass saved).
  mutable bool cache_valid_ = false;
  mutable std::array<double, kNumParams + 6 + kNumMotorTerms> cache_par_{};
  mutable std::array<double, kCompressedRowsMotor> cache_res_{};
  mutable std::array<double, kCompressedRowsMotor * kNumParams> cache_j0_{};
  mutable std::array<double, kCompressedRowsMotor * 6> cache_j1_{};
  mutable std::array<double, kCompressedRowsMotor * kNumMotorTerms> cache_j2_{};
  //! Per channel: [J r]^T [J r] of its rows (column-major, kCols x kCols of the form in use) at
  //! cache_par_, weighted by cache_sigma_.
  mutable std::array<std::array<double, kCompressedRowsMotor * kCompressedRowsMotor>, 3> cache_gram_{};
  mutable std::array<double, 3> cache_sigma_{};
};

class FrfCost {
 public:
  //! One parameter block, theta.
  std::vector<int> block_sizes() const { return {kNumParams}; }
  FrfCost(const FrequencyMeasurement& f, std::vector<double> phase_rad, bool tie, double n);
  //! Two residuals per point: log-magnitude and phase, each divided by its noise level.
  int num_residuals() const { return static_cast<int>(2 * f_.size()); }
  //! As ceres::CostFunction::Evaluate with parameters {theta}.
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const;
  //! Model log|G| and phase [rad] at each point.
  template <typename T>
  void response(const T* th, size_t k, T* logmag, T* phase) const;
  const std::vector<double>& phase_rad() const { return phase_; }
  bool has_weights() const { return !f_.weight.empty(); }
  //! Sets the noise levels that divide the residuals to their rms at theta (log-magnitude [ln
  //! units] and phase [rad] separately; floored at 1e-9): the file gave no weights, and the two
  //! are in different units with different noise. Returns false if not finite.
  bool set_noise_from_residuals(const double* theta);
  double noise_logmag() const { return s_mag_; }
  double noise_phase_rad() const { return s_ph_; }

 private:
  const FrequencyMeasurement& f_;
  std::vector<double> phase_;  //!< measured, aligned to the model's branch
  bool tie_;
  double n_;
  double s_mag_ = 1.0, s_ph_ = 1.0;  //!< residual divisors (1: unweighted)
};

template <typename T>
void FrfCost::response(const T* th, size_t k, T* logmag, T* phase) const {
  using std::atan2;
  using std::log;
  const model::Lumped<T> p = lumped_from_theta(th, tie_, n_);
  const double w = f_.w_rad_s[k];
  // D(jw) = (J jw + B)(L jw + R) + Kb Kt
  const T re = p.B * p.R + p.Kb * p.Kt - p.J * p.L * T(w * w);
  const T im = T(w) * (p.J * p.R + p.B * p.L);
  const T logD = T(0.5) * log(re * re + im * im);
  const T argD = atan2(im, re);  // in (0, pi): im > 0 for w > 0
  switch (f_.output) {
    case FrfOutput::Position:
      *logmag = log(p.Kt) - T(std::log(w)) - logD;
      *phase = T(-M_PI / 2) - argD;
      break;
    case FrfOutput::Velocity:
      *logmag = log(p.Kt) - logD;
      *phase = -argD;
      break;
    case FrfOutput::Current:
      *logmag = T(0.5) * log(p.B * p.B + p.J * p.J * T(w * w)) - logD;
      *phase = atan2(p.J * T(w), p.B) - argD;
      break;
  }
}

}  // namespace jointdyn::identify::internal
