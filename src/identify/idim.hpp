// jointdyn/identify/idim.hpp: the signal processing and least squares of IDIM-LS (inverse dynamic
// identification model, least squares; Gautier, Janot et al.): zero-phase Butterworth low-pass
// (bilinear transform, cascaded biquads, forward-backward with reflected padding), central
// differences, MATLAB-style decimation (Chebyshev I order 8, 0.05 dB, at 0.8 fs/(2r), zero phase)
// and ordinary least squares with standard deviations and the regressor's condition number.
// Pure math: no files, no stdout.
#pragma once
#include <Eigen/Dense>

#include <complex>
#include <limits>
#include <string>
#include <vector>

namespace jointdyn::identify {

//! One second-order section: H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};
//! A cascade of sections (first-order sections have b2 = a2 = 0).
using Sos = std::vector<Biquad>;

//! Digital Butterworth low-pass, order 1..16, -3 dB at cutoff_Hz (prewarped bilinear transform;
//! the same filter as MATLAB/SciPy butter(order, cutoff/(fs/2))). DC gain 1.
//! Requires 0 < cutoff_Hz < sample_rate_Hz / 2 (asserted).
Sos butterworth_lowpass(int order, double cutoff_Hz, double sample_rate_Hz);

//! Digital Chebyshev type I low-pass, order 1..16, passband ripple ripple_dB, gain -ripple_dB at
//! the passband edge edge_Hz (MATLAB cheby1(order, ripple, edge/(fs/2))). DC gain 1 for odd order,
//! 10^(-ripple/20) for even order.
Sos chebyshev1_lowpass(int order, double ripple_dB, double edge_Hz, double sample_rate_Hz);

//! H(e^{j 2 pi f / fs}).
std::complex<double> frequency_response(const Sos& sos, double f_Hz, double sample_rate_Hz);
//! Filter order (number of poles).
int sos_order(const Sos& sos);

//! Causal filtering (direct form II transposed per section) from zero state.
std::vector<double> sos_filter(const Sos& sos, const std::vector<double>& x);

//! Zero-phase filtering: forward then backward, the signal padded at both ends by its odd
//! reflection (2 x[0] - x[pad..1]) over `pad` samples (-1: 3 * order, as MATLAB's filtfilt), and
//! each pass started from the steady state of its first padded sample, so a constant passes
//! unchanged and a ramp's ends see almost no transient. Magnitude |H|^2, phase zero.
std::vector<double> filtfilt(const Sos& sos, const std::vector<double>& x, int pad = -1);

//! dx/dt by central differences (x[k+1] - x[k-1]) / (2 dt); one-sided at the two ends.
std::vector<double> central_difference(const std::vector<double>& x, double dt_s);

//! MATLAB's decimate(x, r) (IIR form): Chebyshev I, order 8, 0.05 dB ripple, edge 0.8 (fs/2)/r,
//! scaled to unit DC gain (MATLAB keeps 10^(-0.05/20)), applied by filtfilt, then every r-th sample keeping the last one (first index
//! r - (r ceil(n/r) - n) - 1, 0-based). factor 1 returns x.
std::vector<double> decimate(const std::vector<double>& x, int factor);
//! The indices decimate() keeps.
std::vector<size_t> decimation_indices(size_t n, int factor);

enum class LeastSquaresStatus {
  NotRun = -1,
  Solved = 0,
  RankDeficient = 1,  //!< some column combination is not determined (cond > max_condition)
  TooFewRows = 2,     //!< fewer rows than unknowns + 1
  NotFinite = 3,      //!< NaN or inf in X or y
};
const char* to_string(LeastSquaresStatus s);

struct LeastSquaresOptions {
  //! Above this condition number (largest / smallest singular value of X) the problem is called
  //! rank deficient and no standard deviations are reported.
  double max_condition = 1e10;
  bool IsValid(std::string* error) const;
};

struct LeastSquaresResult {
  LeastSquaresStatus status = LeastSquaresStatus::NotRun;
  std::string message = "ordinary_least_squares() was not called";
  Eigen::VectorXd theta;      //!< argmin ||y - X theta||
  Eigen::VectorXd stddev;     //!< sqrt(diag(cov)), cov = sigma^2 (X'X)^-1
  Eigen::MatrixXd covariance;
  Eigen::VectorXd residual;   //!< y - X theta
  double sigma = std::numeric_limits<double>::quiet_NaN();  //!< sqrt(||r||^2 / (N - p))
  double residual_norm = std::numeric_limits<double>::quiet_NaN();       //!< ||r||
  double relative_error_pct = std::numeric_limits<double>::quiet_NaN();  //!< 100 ||r|| / ||y||
  double condition_number = std::numeric_limits<double>::quiet_NaN();    //!< s_max / s_min of X
  Eigen::VectorXd singular_values;
  //! For a rank-deficient X: the columns that carry the weakest direction (|v_i| > 0.1).
  std::vector<int> weak_columns;
};

//! Ordinary least squares through the thin SVD of X (stable for the condition numbers IDIM
//! regressors have). sigma^2 = ||r||^2/(N - p), cov = sigma^2 V S^-2 V'.
LeastSquaresResult ordinary_least_squares(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                          const LeastSquaresOptions& options = {});

//! 100 (1 - ||y - yhat|| / ||y - mean(y)||), as MATLAB's compare (NaN for a constant y).
double fit_percent(const std::vector<double>& y, const std::vector<double>& yhat);
//! 100 ||y - yhat|| / ||y||.
double relative_error_pct(const std::vector<double>& y, const std::vector<double>& yhat);

}  // namespace jointdyn::identify
