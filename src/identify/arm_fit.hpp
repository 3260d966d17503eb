// jointdyn/identify/arm_fit.hpp: IDIM-WLS of an arm's base parameters from one log (Gautier
// 1997; Janot, Vandanjon & Gautier 2014): tau = Y_b(q, q', q'') theta + e, with
//   - the signals of identify/arm_signals.hpp (filtered q, q', q'' on a uniform grid);
//   - parallel decimation: the samples inside the edges (arm_signals.hpp step 4), then every
//     base-regressor column of every joint and the torque through the same decimate() (identify/idim.hpp);
//   - ordinary least squares first, then each joint's rows weighed by 1 / sigma_j with
//     sigma_j^2 = ||r_j||^2 / (N_j - p_j) (N_j rows, p_j base columns not zero on joint j), and
//     weighted least squares: cov(theta) = s^2 (X'X)^-1 / band_fill of the weighted X (s^2 its
//     residual variance; band_fill = 0.85, the share of the decimated band the decimated noise
//     fills: 0.8 to decimate()'s passband edge plus its transition): least squares takes that noise
//     as white over the whole band, and so its level at the motion's frequencies 1 / 0.85 too low;
//     without it 2 sigma held 90.2 % of 50 PUMA seeds' base parameters, with it 93.4 % (the
//     Panda's: 89.8 % and 91.9 %);
//   - identifiability from the data: the weighted columns scaled to unit norm and put through
//     model::column_basis() with identifiability_tolerance: a base parameter whose column's part
//     orthogonal to the columns before it is below that fraction of its norm (the data cannot tell
//     it from them: its sigma would be inflated beyond 1 / tolerance) is not identifiable, and the
//     combinations the data do determine are reported; the fit then keeps the identifiable columns.
//     That test is on collinearity only: without a scale for each parameter, a column the log barely
//     moves and a parameter that is truly 0 look alike, so such a parameter passes with a large
//     stddev / |theta|. Hence the second verdict: an identifiable parameter whose relative standard
//     deviation 100 stddev / |theta| is above poorly_determined_pct (10 %, the usual threshold of
//     IDIM papers, e.g. Gautier's and Khalil & Dombre's: 10-20 %) is "poorly determined": its value
//     is not told from 0 and not to be read as a property of the arm (a parameter that is truly 0
//     is poorly determined by any log).
// Pure math: no files, no stdout.
#pragma once
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

#include "identify/arm_signals.hpp"
#include "model/arm_base_parameters.hpp"
#include "model/arm_regressor.hpp"

namespace jointdyn::identify {

struct ArmFitOptions {
  ArmSignalOptions signals;
  bool weighted = true;                     //!< false: ordinary least squares only
  double identifiability_tolerance = 1e-3;  //!< see above
  double poorly_determined_pct = 10.0;      //!< relative std [%] above which an identifiable parameter is poorly determined
  bool IsValid(std::string* error) const;
};

enum class ArmFitStatus {
  NotRun = -1,
  Solved = 0,           //!< every base parameter identifiable
  NotIdentifiable = 1,  //!< the log excites too little: some base parameters only in combinations
  BadRecord = 2,        //!< cannot be processed (arm_signals), or fewer rows than parameters
};
const char* to_string(ArmFitStatus s);

//! A combination of base parameters the data determine when they do not determine each one.
struct ArmDataCombination {
  std::string base_text;  //!< in base-parameter names (their leads): "link2.Ixx + 0.5 link3.Izz"
  std::string full_text;  //!< in the full parameters
  Eigen::VectorXd base_coefficients;  //!< the combination's coefficients over the base parameters
  double value = std::numeric_limits<double>::quiet_NaN();
  double stddev = std::numeric_limits<double>::quiet_NaN();
};

struct ArmJointResidual {
  double sigma_Nm = std::numeric_limits<double>::quiet_NaN();   //!< sqrt(||r_j||^2 / (N_j - p_j)), OLS
  double rms_error_Nm = std::numeric_limits<double>::quiet_NaN();
  double max_error_Nm = std::numeric_limits<double>::quiet_NaN();
  double fit_pct = std::numeric_limits<double>::quiet_NaN();    //!< 100 (1 - ||r|| / ||tau - mean tau||)
};

struct ArmFitSummary {
  ArmFitStatus status = ArmFitStatus::NotRun;
  std::string message = "fit_arm() was not called";
  Eigen::VectorXd theta;         //!< base parameters (0 where not identifiable: the predicting solution)
  Eigen::VectorXd stddev;        //!< NaN where not identifiable
  std::vector<bool> identifiable;
  Eigen::VectorXd relative_std_pct;      //!< 100 stddev / |theta| (NaN where not identifiable; inf at theta = 0)
  std::vector<bool> poorly_determined;   //!< identifiable, relative_std_pct > poorly_determined_pct
  double poorly_determined_pct = 10.0;   //!< the threshold used
  //! "identifiable", "poorly determined" or "not identifiable" for base parameter i.
  const char* verdict(int i) const;
  std::vector<ArmDataCombination> combinations;  //!< when not identifiable
  double condition_number = std::numeric_limits<double>::quiet_NaN();         //!< weighted Y_b as is
  double scaled_condition_number = std::numeric_limits<double>::quiet_NaN();  //!< columns at unit norm
  double sigma = std::numeric_limits<double>::quiet_NaN();  //!< weighted residual std (about 1 when the weights are right)
  double band_fill = 1.0;  //!< the covariance's divisor (header); 1 without decimation
  std::vector<ArmJointResidual> joints;
  size_t rows_used = 0;          //!< per joint (decimated samples, all records)
  ArmSignals signals;            //!< of the first record
  std::vector<ArmSignals> signals_per_record;  //!< every record's (each with its own cut-off when from the data)
  std::string BriefReport() const;
};

//! Fit. base must be of regressor (model::base_parameters). Several records are processed each on
//! its own and stacked (joint by joint): one parameter set, one sigma per joint over all of them.
ArmFitSummary fit_arm(const model::ArmRegressor& regressor, const model::BaseParameters& base,
                      const std::vector<ArmRecord>& records, const ArmFitOptions& options);
inline ArmFitSummary fit_arm(const model::ArmRegressor& regressor, const model::BaseParameters& base,
                             const ArmRecord& record, const ArmFitOptions& options) {
  return fit_arm(regressor, base, std::vector<ArmRecord>{record}, options);
}

//! Measured and predicted torque on the rows the fit would use (same processing), per joint.
struct ArmPrediction {
  bool ok = false;
  std::string message;
  std::vector<double> t_s;        //!< the used rows' times
  Eigen::MatrixXd tau, tau_hat;   //!< decimated measured torque and Y_b theta
  std::vector<ArmJointResidual> joints;  //!< sigma_Nm left NaN
  ArmSignals signals;
};
ArmPrediction predict_arm(const model::ArmRegressor& regressor, const model::BaseParameters& base,
                          const Eigen::VectorXd& theta, const ArmRecord& record, const ArmSignalOptions& options);

//! The decimated base regressor (rows: joint 0's samples, then joint 1's, ...) and torque of
//! processed signals, as fit_arm() builds them.
void arm_decimated_regressor(const model::ArmRegressor& regressor, const model::BaseParameters& base,
                             const ArmSignals& signals, Eigen::MatrixXd* Yb, Eigen::VectorXd* tau);
//! The same over several records, stacked joint by joint (joint 0's rows of every record, then joint 1's, ...).
void arm_stacked_regressor(const model::ArmRegressor& regressor, const model::BaseParameters& base,
                           const std::vector<ArmSignals>& signals, Eigen::MatrixXd* Yb, Eigen::VectorXd* tau);

}  // namespace jointdyn::identify
