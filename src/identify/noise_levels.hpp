// jointdyn/identify/noise_levels.hpp: INTERNAL to identify (issue 11). The noise level that
// weighs each channel of each record, as real sensors need it:
//   start:  given (data.noise), else the second-difference estimate (estimate_noise), floored at
//           the quantization level D / sqrt(12) when the samples lie on a lattice of step D
//           (encoder counts, ADC steps: a channel rounded to D has variance at least D^2 / 12);
//   refit:  after the first solve, the rms of the channel's own residuals (outliers left out,
//           corrected for the fitted unknowns: SSE / N * N_all / (N_all - p)), with the same floor;
//           the fit is solved again with these levels, as the frequency-response path does.
// After the first solve, samples beyond outlier_sigmas robust sigmas of their channel's residual
// median are outliers: reported, and (squared loss) the fit is refined with a Cauchy loss.
#pragma once
#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "identify/fit_problem.hpp"

namespace jointdyn::identify::internal {

//! One channel's level in one record.
struct ChannelLevel {
  bool present = false;
  double level = kNaN;  //!< the weight used [SI]
  double start = kNaN;  //!< the first solve's level (given, or second difference with the floor)
  double step = kNaN;   //!< lattice step [SI] or NaN
  NoiseSource source = NoiseSource::SecondDifference;
  double floor() const;  //!< step / sqrt(12), or 0 without a lattice
};
//! [position, velocity, current] of one record.
using RecordLevels = std::array<ChannelLevel, 3>;

//! Start levels of each record (see the file comment).
std::vector<RecordLevels> start_levels(const std::vector<Measurement>& records);
//! The levels as FitProblem takes them (NaN where a channel is absent).
std::vector<std::array<double, 3>> level_values(const std::vector<RecordLevels>& levels);

//! The outlying samples of one channel of one record.
struct ChannelOutliers {
  size_t record = 0;
  int state = 0;                //!< 0 position, 1 velocity, 2 current
  size_t samples = 0;           //!< samples of the channel
  std::vector<size_t> index;    //!< sample indices beyond the threshold
  double sigma = 0.0;           //!< robust sigma of the residuals [SI]
  double worst_sigmas = 0.0;    //!< largest |r - median| / sigma
};

//! The residuals at the problem's current solution: the next levels and the outliers.
struct ResidualScan {
  std::vector<RecordLevels> levels;
  std::vector<ChannelOutliers> outliers;
  double max_change = 0.0;   //!< largest |log(new level / old level)| over estimated channels
  bool floor_binds = false;  //!< a residual-based level was raised to its quantization floor
};
ResidualScan scan_residuals(const FitProblem& problem, const std::vector<RecordLevels>& current,
                            double outlier_sigmas);

//! Outliers as FitSummary reports them (times, file lines) and their warning texts.
void report_outliers(const std::vector<Measurement>& records, const std::vector<ChannelOutliers>& found,
                     double outlier_sigmas, bool refined_robustly, FitSummary* s);

//! The parameters' covariance when a quantized channel holds one value for several samples in a
//! row (a rest, a slow crawl): those samples share one rounding error, so they are one
//! observation, not many, and the rounding error drifts from one count to the next while the
//! encoder creeps; the white-noise covariance C (a rest of 150 samples taken as 150 independent
//! ones) was 2-4x too small for J in the tests. Cluster-robust sandwich H^-1 S H^-1 over the
//! free columns cols, H^-1 = C / scale, S = sum over each channel's runs of equal samples (a
//! moving sample is a run of one) of G G^T, G the run's sum of J_k^T r_k (from one per-sample
//! evaluation at the solution) divided by 1 - h, h = u^T H^-1 u / n the leverage of the run's
//! mean row (u the sum of its n rows: the jackknife / CR3 correction; without it a rest, which
//! the fit nearly interpolates, shows a residual near 0), plus Bartlett lag-1 cross terms
//! (G_t G_t-1^T + G_t-1 G_t^T) / 2 between neighbouring runs of a lattice channel. For white
//! residuals S ~ chi^2 H, i.e. C again. Returns C unchanged when no lattice channel repeats a
//! value; else sets *estimator to "run-robust".
//! Measured on 500 seeded records per case (tests/identify_noise_levels_test.cpp): the plain
//! cluster sum (no leverage, no lag) gave J 68 % at 2000 counts/rev, with 1 / sqrt(1 - h) (CR2)
//! 83 %, 1 / (1 - h) 98 %, with the lag 97-98 %; Bartlett lags of 3-100 runs were no better and
//! long ones worse (residuals are orthogonal to J: long windows sum to ~0).
Eigen::MatrixXd run_robust_covariance(const FitProblem& problem, const std::vector<RecordLevels>& levels,
                                      const std::vector<Column>& cols, const Eigen::MatrixXd& C, double scale,
                                      const FitOptions& o, std::string* estimator);

//! The levels into s's per-record and total channel figures (source, start, lattice step).
void report_levels(const std::vector<RecordLevels>& levels, FitSummary* s);

}  // namespace jointdyn::identify::internal
