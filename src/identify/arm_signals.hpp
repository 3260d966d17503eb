// jointdyn/identify/arm_signals.hpp: a multi-joint log made ready for IDIM-LS of an arm. What a
// real logger writes (time stamps that jitter, rows repeated unchanged while the time goes on,
// skipped periods) is cleaned and brought onto a uniform grid; then, per joint, as IDIM-LS does
// for one joint (identify/idim.hpp, the same filters): q low-passed by a zero-phase Butterworth
// (filtfilt reflecting edge_samples at each end),
// q' and q'' by central differences (or given q' low-passed and differentiated once).
//   1. rows whose every channel equals the previous row's are dropped (a repeated sample: its
//      time stamp is not when its values were measured); rows whose time does not increase too;
//   2. linear interpolation onto t0 + k dt, dt the median spacing of what is left (gaps bridged);
//   3. cut-off: given, or cutoff_factor times the motion bandwidth: the frequency below which
//      energy_fraction of the positions' (detrended, Hann-windowed) power lies, all joints pooled;
//   4. the decimation factor r = floor(0.4 fs / fc) (decimate()'s edge 0.8 (fs/2) / r >= fc),
//      and edge_samples = ceil(2 fs / fc) dropped at each end after the filters and BEFORE the
//      decimation (identify/arm_fit.hpp decimates what is left). Decimating the whole grid and then
//      dropping the edges is wrong: decimate()'s Chebyshev filter rings for seconds and carries the
//      filtfilt's edge errors on q'' into the kept rows (0.12 N m rms on a noise-free PUMA log whose
//      model error inside the edges is 1e-3 N m).
// Pure math: no files, no stdout.
#pragma once
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace jointdyn::identify {

//! A log in SI units, row k at t_s[k]; column j is joint j.
struct ArmRecord {
  std::vector<double> t_s;
  Eigen::MatrixXd q_rad;     //!< N x dof
  Eigen::MatrixXd qd_rad_s;  //!< N x dof, or empty (then from q)
  Eigen::MatrixXd tau_Nm;    //!< N x dof, link-side torque (n Kt i for a current log)
  int dof() const { return static_cast<int>(q_rad.cols()); }
};

struct ArmSignalOptions {
  double cutoff_Hz = std::numeric_limits<double>::quiet_NaN();  //!< NaN: from the data
  double cutoff_factor = 5.0;       //!< fc = factor x motion bandwidth when from the data
  double energy_fraction = 0.999;   //!< of the position power inside the motion bandwidth
  int filter_order = 4;             //!< Butterworth order
  int decimation = 0;               //!< 0: floor(0.4 fs / fc); 1: none
  int edge_samples = -1;            //!< -1: ceil(2 fs / fc), dropped at each end
  bool drop_repeated_rows = true;
  bool IsValid(std::string* error) const;
};

//! The processed log on its uniform grid (full rate) and what was done to it.
struct ArmSignals {
  std::vector<double> t_s;        //!< uniform grid
  Eigen::MatrixXd q, qd, qdd;     //!< filtered position, q', q'' (N x dof)
  Eigen::MatrixXd tau;            //!< interpolated torque (not filtered: decimation filters it)
  double sample_rate_Hz = std::numeric_limits<double>::quiet_NaN();
  double cutoff_Hz = std::numeric_limits<double>::quiet_NaN();
  double motion_bandwidth_Hz = std::numeric_limits<double>::quiet_NaN();
  bool cutoff_from_data = false;
  int decimation = 1;
  int edge_samples = 0;
  size_t raw_rows = 0;            //!< rows in the log
  size_t repeated_rows = 0;       //!< dropped as repeats of the previous row
  size_t out_of_order_rows = 0;   //!< dropped: time not increasing
  size_t gaps = 0;                //!< spacings above 3 dt bridged by the interpolation
  double max_gap_s = 0.0;
  //! Indices (into the grid) of the rows the least squares uses: edge_samples + decimation_indices()
  //! of the M - 2 edge_samples samples inside the edges.
  std::vector<size_t> used;
};

//! Process a log. false with *why when it cannot be: too short (fewer than 2 edge + 4 r rows),
//! a given cut-off not below Nyquist, non-finite values.
bool arm_signals(const ArmRecord& record, const ArmSignalOptions& options, ArmSignals* out, std::string* why);

//! The frequency [Hz] below which `fraction` of the pooled power of the columns of q lies
//! (each column detrended and Hann-windowed; sampled at fs).
double motion_bandwidth_Hz(const Eigen::MatrixXd& q, double sample_rate_Hz, double fraction);

}  // namespace jointdyn::identify
