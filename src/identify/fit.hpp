// jointdyn/identify/fit.hpp: identify J, B, R, L, Kt, Ke of a voltage-driven joint from recorded
// step, PRBS, chirp or frequency-response data (issue 3). Output error with the exact ZOH model
// (model/state_space.hpp), log-space parameters, derivatives by automatic differentiation
// (ceres::Jet), channel residuals divided by each channel's noise level, standard deviations
// from ceres::Covariance scaled by the residual variance, and an identifiability verdict from the
// singular values of the weighted Jacobian.
#pragma once
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "identify/measurement.hpp"
#include "model/joint.hpp"

namespace jointdyn::identify {

//! Parameter order used by every array below.
enum Param { kJ = 0, kB = 1, kR = 2, kL = 3, kKt = 4, kKe = 5, kNumParams = 6 };
//! "J", "B", "R", "L", "Kt", "Ke".
const char* param_name(int p);
//! SI unit of a parameter ("kg m^2", "N m s/rad", "ohm", "H", "N m/A", "V s/rad").
const char* param_unit(int p);
//! Index of a parameter by short name (J, B, R, L, Kt, Ke; case-insensitive) or -1.
int param_index(const std::string& name);

enum class LossKind { Squared, Huber, Cauchy };
const char* to_string(LossKind k);
//! The inverse of to_string ("squared", "huber", "cauchy"); false when the word is none of them.
bool parse_loss(const std::string& word, LossKind* out);
//! The words parse_loss takes, in enum order.
const std::vector<std::string>& loss_names();

//! How a channel's noise level was obtained (issue 11).
enum class NoiseSource {
  Given,              //!< data.noise / Measurement::*_noise
  Residual,           //!< the rms of the channel's residuals after the first solve
  QuantizationFloor,  //!< the lattice step D over sqrt(12): the residuals were smaller
  SecondDifference,   //!< estimate_noise() (only when residual levels are off)
};
//! "given", "residual", "quantization floor", "second difference".
const char* to_string(NoiseSource s);

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using ParamArray = std::array<double, kNumParams>;
inline ParamArray nan_params() { return {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN}; }

//! Motors as they are (issue 11), each off by default; names and units as the IDIM-LS path
//! (identify/mechanical.hpp) uses them. The joint sees the voltage u = dz(V[k - d] + offset)
//! with dz(x) = x - deadzone sign(x) for |x| > deadzone, else 0, and the load torque
//! Fc sign(q') held over each sample (see RecordCost for the sign and the stiction rule).
enum MotorTerm { kFc = 0, kOffset = 1, kDeadzone = 2, kNumMotorTerms = 3 };
//! "Fc", "offset", "deadzone".
const char* motor_term_name(int t);
//! "N m", "V", "V".
const char* motor_term_unit(int t);
//! "Coulomb friction", "voltage offset", "voltage dead zone (half width)".
const char* motor_term_meaning(int t);
//! Index by name (case-insensitive) or -1.
int motor_term_index(const std::string& name);
using MotorTermArray = std::array<double, kNumMotorTerms>;
//! The longest input delay a scan may try [samples] ("up to a few samples": PWM and bus latency).
constexpr int kMaxInputDelaySamples = 50;

struct FitOptions {
  ParamArray initial = nan_params();  //!< start values (NaN: derived from the data)
  ParamArray fixed = nan_params();    //!< a finite value holds that parameter at it
  ParamArray lower = nan_params();    //!< lower bounds (NaN: none; parameters stay > 0 by log space)
  ParamArray upper = nan_params();    //!< upper bounds (NaN: none)
  bool tie_ke_to_kt = true;           //!< Ke = Kt (SI units); false fits Ke separately
  double gear_ratio = 1.0;            //!< n: back-EMF on link speed is n Ke
  bool estimate_x0 = false;           //!< fit the initial state [q0, q'0, i0] of each record
  bool estimate_offsets = false;      //!< fit a constant sensor offset per measured channel and record
  LossKind loss = LossKind::Squared;  //!< robust loss on each normalized residual
  double loss_scale = 3.0;            //!< residuals beyond this many noise sigmas are down-weighted
  int max_starts = 8;                 //!< local solves at most (the first from the data-derived guess)
  unsigned seed = 1;                  //!< for the random restarts (factor up to restart_spread)
  double restart_spread = 3.0;        //!< restarts multiply each free start value by [1/s, s]
  //! A solve is "good" (no further starts) when its reduced chi^2 is below this and it ends on
  //! no bound. The residuals are divided by estimated noise, so a correct fit has chi^2 ~ 1.
  double good_reduced_chi2 = 4.0;
  int max_iterations = 200;             //!< per local solve
  double function_tolerance = 1e-10;    //!< converged when |d cost| < this * cost
  double parameter_tolerance = 1e-10;   //!< or when |d theta| < this * (|theta| + this)
  //! A direction of the (column-normalized) weighted Jacobian with singular value below this
  //! fraction of the largest is treated as undetermined.
  double rank_tolerance = 1e-6;
  //! A parameter whose relative standard deviation exceeds this is reported not identifiable.
  double max_relative_std = 0.5;
  //! Up to this many residuals the covariance comes from ceres::Covariance (SPARSE_QR); above,
  //! from the QR factor of the weighted Jacobian already computed for the rank test (the same
  //! (J^T J)^-1, one factorization fewer). Both are scaled by the residual variance.
  int covariance_max_residuals = 5000;
  //! glibc only: keep freed large blocks in the heap (mallopt M_MMAP_THRESHOLD 256 MB,
  //! M_TRIM_THRESHOLD 512 MB, set once per process), so repeated fits do not page-fault their
  //! buffers afresh (slow on this VM). With the compressed residuals the 10 000-sample step takes
  //! 5.7 ms with it and 8.6 ms without (it was 7 vs 20 ms when Ceres stored the whole Jacobian).
  //! Process-wide, hence an option.
  bool retain_freed_memory = true;
  //! With the squared loss, each record reaches Ceres as 13 compressed residuals carrying the same
  //! cost, J^T J and J^T r as its per-sample rows (identify/record_cost.hpp, Residuals::Compressed):
  //! the same steps, without storing a (samples x channels) x parameters Jacobian. False hands
  //! Ceres every row (a robust loss always does).
  bool compress_residuals = true;
  //! Coarse to fine: when the time records hold more than this many samples in all, the start
  //! comes from a fit of the first coarse_fraction of each record (itself staged the same way),
  //! so the full record needs only the few iterations that refine it; the data-derived guess is
  //! then computed on the smallest prefix. If that fit is not good (not converged, reduced chi^2
  //! above good_reduced_chi2, on a bound, or run away) the full record is fitted as without it.
  //! 0 disables.
  size_t coarse_min_samples = 30000;
  double coarse_fraction = 0.1;
  //! Levenberg-Marquardt's first trust-region radius (Ceres's default, 1e4) for a start from the
  //! data or the user; from a good coarse stage, warm_trust_region_radius (Gauss-Newton-like: the
  //! start is a few sigmas from the optimum; a rejected step still shrinks the radius).
  //! A cold radius of 1e8 lost one of the factor-3 starts in the tests; 1e4 loses none.
  double initial_trust_region_radius = 1e4;
  //! A frequency-response file without a weight column: after the solve, its log-magnitude and
  //! phase residuals are divided by their own rms (the two differ in unit and noise) and the fit is
  //! refined once; the levels are reported as the channels' noise. False keeps weight 1.
  bool estimate_frf_noise = true;
  double warm_trust_region_radius = 1e10;
  //! Time records: the channels' levels (those not given) from the residuals of the first solve,
  //! floored at the quantization level, and the fit solved again with them (identify/noise_levels.hpp).
  //! False keeps the second-difference estimate (with the floor) as the weight.
  bool residual_noise = true;
  //! After the first solve, samples beyond this many robust sigmas of their channel's residuals
  //! are outliers, reported in FitSummary::outliers and warnings. 0 disables.
  double outlier_sigmas = 6.0;
  //! With outliers (isolated: at most max_outlier_fraction of a channel) and the squared loss,
  //! the fit is refined with a Cauchy loss of scale loss_scale so they do not pull it.
  bool robust_on_outliers = true;
  double max_outlier_fraction = 0.01;
  bool verbose = false;  //!< progress per start on stderr
  //! Fit Fc [N m] (>= 0), offset [V] and deadzone [V] (>= 0) of the voltage-driven model. A term
  //! not estimated is held at motor_terms_given (0: absent; every term 0 and no delay leaves
  //! the linear model and its arithmetic exactly as without these options).
  std::array<bool, kNumMotorTerms> estimate_motor_terms{};
  MotorTermArray motor_terms_given = {0.0, 0.0, 0.0};
  //! Input delay in whole samples: the joint sees V[k - d] over sample k (V[0] before the
  //! record starts). Whole samples keep the ZOH exact (the PWM and bus update on the sample clock).
  int input_delay_samples = 0;
  //! >= 0: estimate the delay by a scan over 0..max_input_delay_samples, a full fit at each, the
  //! one with the largest Gaussian likelihood (sum over channels of N log rms^2, which does not
  //! depend on the noise weights) kept; its std from the curvature of that profile. -1: use
  //! input_delay_samples as given.
  int max_input_delay_samples = -1;
  //! Some motor term is estimated or given nonzero (the nonlinear model is simulated).
  bool motor_terms_on() const;

  bool IsValid(std::string* error) const;
};

enum class FitStatus {
  NotRun = -1,
  Converged = 0,         //!< local solve converged; parameters identifiable or not (see flags)
  NoConvergence = 1,     //!< iteration limit hit; the best point found is reported
  NumericalFailure = 2,  //!< every start failed (non-finite cost)
};
const char* to_string(FitStatus s);

//! A combination of parameters the data may determine even when the parameters are not.
struct Combination {
  std::string name;         //!< "b0", "a1", "a0", "dc_gain", "tau1", "tau2"
  std::string formula;      //!< "Kt/(J L)"
  std::string unit;         //!< SI unit
  double value = kNaN;
  double stddev = kNaN;
  bool determined = false;  //!< invariant along the undetermined directions
};

//! Per channel figures ("position", "velocity", "current", "frf_magnitude", "frf_phase").
struct ChannelFit {
  std::string channel;
  double fit_percent = kNaN;  //!< 100 (1 - ||y - yhat|| / ||y - mean(y)||), as MATLAB's compare
  double rms = kNaN;          //!< root mean square residual in the channel's SI unit
  double noise = kNaN;        //!< noise level used as weight (estimated or given)
  size_t samples = 0;
  NoiseSource noise_source = NoiseSource::SecondDifference;  //!< how `noise` was obtained
  double noise_start = kNaN;   //!< the first solve's level (given, or second difference with the floor)
  double lattice_step = kNaN;  //!< the samples' lattice step (encoder count, ADC step) or NaN
};

//! Outlying samples of one channel of one record, found after the first solve.
struct OutlierReport {
  std::string source, channel;
  size_t count = 0, samples = 0;
  double sigma = kNaN;         //!< robust sigma of the residuals [SI]
  double worst_sigmas = kNaN;  //!< the largest |residual - median| / sigma
  std::vector<double> times_s;  //!< of the first 10
  std::vector<int> lines;       //!< their file lines (0 when unknown)
};

struct RecordFit {
  std::string source;
  std::vector<ChannelFit> channels;
  std::array<double, 3> x0 = {0, 0, 0};       //!< [rad, rad/s, A] initial state used
  std::array<double, 3> offsets = {0, 0, 0};  //!< [rad, rad/s, A] sensor offsets used
  //! Simulated outputs at the solution (same length as the record; empty for absent channels).
  std::vector<double> position_rad, velocity_rad_s, current_A;
};

//! A motor term of the fit (FitOptions::estimate_motor_terms or a given nonzero value).
struct MotorTermFit {
  std::string name, unit, meaning;  //!< motor_term_name / _unit / _meaning
  double value = kNaN;
  double stddev = kNaN;   //!< NaN when given (held) or undetermined
  bool fixed = false;     //!< held at the given value
  //! Not along an undetermined direction of the weighted Jacobian, with a finite std (an additive
  //! term may well be 0, so no relative-std test as for the log-space parameters).
  bool identifiable = false;
  bool at_bound = false;  //!< Fc or deadzone at 0
};

//! The input delay of the fit (FitOptions::input_delay_samples / max_input_delay_samples).
struct DelayFit {
  int samples = 0;             //!< the whole-sample delay used
  double seconds = 0.0;        //!< samples times the median sampling interval
  bool estimated = false;      //!< from the scan (false: given)
  int max_samples = -1;        //!< scan range 0..max_samples (-1: given)
  //! From the profile's curvature: -2 log L(d) ~ min + (d - d_hat)^2 / std^2 (NaN: given, or the
  //! profile is flat); at the scan's edge, one-sided.
  double stddev_samples = kNaN;
  double fractional_samples = kNaN;  //!< the parabola's vertex d_hat (interior optimum only)
  bool identifiable = false;   //!< estimated and std < 0.5 samples (the whole number is determined)
  std::vector<double> profile;  //!< -2 log L(d) - min over the scan, d = 0..max_samples
};

struct FitSummary {
  FitStatus status = FitStatus::NotRun;
  std::string message = "fit() was not called";
  ParamArray params = nan_params();   //!< estimate (fixed ones at their value; Ke = Kt when tied)
  ParamArray stddev = nan_params();   //!< NaN for fixed, tied or undetermined parameters
  ParamArray initial = nan_params();  //!< the first start (data-derived or given)
  std::array<bool, kNumParams> fixed{};
  std::array<bool, kNumParams> identifiable{};  //!< determined by the data (false for fixed ones)
  std::array<bool, kNumParams> at_bound{};
  bool tied_ke = true;
  double gear_ratio = 1.0;
  //! Correlation matrix of the free parameters (rows/cols in Param order; NaN where undefined).
  std::array<std::array<double, kNumParams>, kNumParams> correlation{};
  bool all_identifiable = false;
  std::vector<std::string> undetermined;    //!< names of free parameters the data do not fix
  std::vector<Combination> combinations;    //!< b0, a1, a0, dc_gain, tau1, tau2
  //! Singular values of the column-normalized weighted Jacobian, largest first (free columns).
  std::vector<double> singular_values;
  std::string advice;                       //!< what would fix it ("add a current channel", "--fix R=...")
  std::vector<RecordFit> records;           //!< time-domain records, in input order
  std::vector<ChannelFit> frf_channels;     //!< per frequency record: magnitude and phase figures
  std::vector<ChannelFit> totals;           //!< per channel name over all records
  double initial_cost = kNaN, final_cost = kNaN;
  double reduced_chi2 = kNaN;               //!< 2 cost / (residuals - free parameters)
  int num_residuals = 0, num_free = 0;
  int iterations = -1;                      //!< over all starts and stages
  //! Coarse-to-fine stages that gave the start, smallest first (empty: fitted directly). Each:
  //! time samples fitted, local-solve iterations and starts there, whether its result was used.
  struct Stage {
    size_t samples = 0;
    int iterations = 0;
    int starts = 0;
    bool used = false;
  };
  std::vector<Stage> stages;
  int starts = 0;                           //!< local solves run
  int best_start = -1;
  double total_time_s = kNaN;
  std::string termination;                  //!< Ceres's termination of the best start
  std::string covariance_source;            //!< "ceres" (ceres::Covariance) or "qr"
  //! "classical" ((J^T J)^-1 chi^2, white residuals) or "run-robust" (a quantized channel repeats
  //! values: the cluster sandwich of identify/noise_levels.hpp); empty when not computed.
  std::string covariance_estimator;
  //! Solves with residual-based noise levels after the first (0: the levels did not move).
  int noise_refits = 0;
  std::vector<OutlierReport> outliers;
  bool robust_refit = false;                //!< refined with a Cauchy loss because of outliers
  //! Plain-language doubts (outliers, implausible parameters or units, short records); never an
  //! error. Empty when there is nothing to say.
  std::vector<std::string> warnings;
  std::vector<MotorTermFit> motor_terms;    //!< the terms switched on (empty: linear model)
  DelayFit delay;
  bool has_delay() const { return delay.estimated || delay.samples != 0; }

  std::string BriefReport() const;
  std::string FullReport() const;
};

//! Fit time-domain records (and optionally frequency-response records) jointly, with shared
//! parameters. Numerical outcomes are statuses; bad data (no output channel, mismatched
//! lengths, non-increasing time) are API misuse here: io validates files before this.
//! Why options cannot fit frequency-response records ("" when they can, or when there are none):
//! the motor terms and the input delay are time-record terms. Checked by fit() (a NumericalFailure
//! summary) and by FitRequest::IsValid (an input error before any fitting).
std::string frequency_record_error(const FitOptions& options, bool has_frequency_records);
FitSummary fit(const std::vector<Measurement>& records, const FitOptions& options);
FitSummary fit(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
               const FitOptions& options);

//! The fitted joint as a model: link-side totals J and B with R, L, Kt, Ke and the fit's gear ratio
//! (the one conversion FIT.yaml, the suite's design step and the report use).
model::JointParams fitted_joint(const FitSummary& s, const std::string& name);

//! Noise std of a sampled signal from its high-pass second difference: the median absolute
//! d2 = y[k+1] - 2 y[k] + y[k-1] over 0.6745 sqrt(6) (white noise of std s gives var(d2) = 6 s^2).
//! Floored at 1e-9 of the signal's range, so a noiseless record still gets a finite weight.
double estimate_noise(const std::vector<double>& y);

//! The step D of the lattice a sampled channel lies on (encoder counts, ADC steps, a fixed number
//! of printed decimals): at least 99 % of the non-zero sample-to-sample differences are integer
//! multiples of D (within 2 % of D), with D the smallest of them, refined as their median
//! quotient. NaN when the channel is not quantized (or has too few moves to tell).
double lattice_step(const std::vector<double>& y);

//! Initial values from the data: an equation-error least-squares fit of
//! V = R i + L di/dt + n Ke q', J q'' + B q' = Kt i when current is measured, otherwise a
//! first-order model q'[k+1] = a q'[k] + b V[k] mapped to the physical parameters.
ParamArray initial_guess(const std::vector<Measurement>& records, const FitOptions& options);

}  // namespace jointdyn::identify
