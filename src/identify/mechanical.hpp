// jointdyn/identify/mechanical.hpp: the mechanical (inverse dynamic) model of a current-, torque-
// or force-driven joint, identified by IDIM-LS from a closed- or open-loop record:
//   gain * u = J q'' + B q' + Fc sign(q') + offset                         (symmetric)
//   gain * u = J q'' + B+ q' [q'>0] + Fc+ [q'>0] + B- q' [q'<0] - Fc- [q'<0]  (asymmetric)
// Procedure (Janot, Gautier, Brunot 2019, EMPS benchmark): q filtered by a zero-phase Butterworth
// low-pass, q' and q'' by central differences, edge samples dropped, every regressor column and
// the force decimated in parallel (decimate()), then ordinary least squares.
// A current/force-driven record carries no electrical information: R, L and Ke are not
// identifiable from it, and this model never reports them.
// A robust loss (Huber, Cauchy) is solved by iteratively reweighted least squares (IRLS).
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "identify/idim.hpp"

namespace jointdyn::identify {

//! Which terms the model has. Offset and asymmetric Coulomb friction together are collinear
//! ([q'>0] + [q'<0] = 1 while moving), so IsValid rejects that combination.
struct MechanicalTerms {
  bool viscous = true;     //!< B q'
  bool coulomb = true;     //!< Fc sign(q')
  bool offset = true;      //!< constant force/torque (gravity on a tilted axis, amplifier offset)
  bool asymmetric = false; //!< separate B and Fc for q' > 0 and q' < 0
};

struct IdimOptions {
  double input_gain = 1.0;      //!< force/torque per unit of the logged input (EMPS: gtau, N/V)
  int filter_order = 4;         //!< Butterworth order for the position
  double cutoff_Hz = 100.0;     //!< Butterworth -3 dB frequency
  int decimation = 10;          //!< parallel decimation factor (1: none)
  int edge_samples = 50;        //!< samples dropped at each end after differentiation
  MechanicalTerms terms;
  //! Parameters held at a value (name -> value, names as mechanical_param_names): their column
  //! times the value moves to the measured side, and they get no standard deviation.
  std::vector<std::pair<std::string, double>> fixed;
  LeastSquaresOptions least_squares;
  //! Loss on the force residuals r: squared (ordinary least squares, the published IDIM-LS) or
  //! huber / cauchy, solved by IRLS: each pass weighs row k by w(r_k / c), c = loss_scale * s,
  //! s = 1.4826 median |r| of the previous pass (a robust residual std); Huber w(u) = min(1, 1/|u|),
  //! Cauchy w(u) = 1 / (1 + u^2) (the weights of ceres::HuberLoss / CauchyLoss at scale c).
  LossKind loss = LossKind::Squared;
  double loss_scale = 3.0;        //!< robust scale in residual stds (as FitOptions::loss_scale)
  int max_irls_iterations = 50;   //!< reweighted solves at most
  double irls_tolerance = 1e-9;   //!< converged when ||d theta|| <= this * ||theta||
  //! Relative tolerance on the sampling interval: the record must be uniformly sampled.
  double max_dt_deviation = 0.05;
  bool IsValid(std::string* error) const;
};

//! A record in SI units: time [s], position [m or rad], logged input [its own unit; times
//! input_gain gives N or N m].
struct MechanicalRecord {
  std::vector<double> t_s;
  std::vector<double> position;
  std::vector<double> input;
};

enum class IdimStatus {
  NotRun = -1,
  Solved = 0,
  RankDeficient = 1,  //!< the record does not excite every term (e.g. never moves backwards)
  BadRecord = 2,      //!< too short for the filter/decimation, or not uniformly sampled
};
const char* to_string(IdimStatus s);

//! Names of the parameters, in regressor column order: J, B, Fc, offset (symmetric) or
//! J, B_pos, Fc_pos, B_neg, Fc_neg[, offset] (asymmetric).
std::vector<std::string> mechanical_param_names(const MechanicalTerms& terms);
//! Unit of a parameter for a prismatic (N, kg, m) or revolute (N m, kg m^2, rad) joint.
std::string mechanical_param_unit(const std::string& name, bool prismatic);
//! What a parameter is ("inertia", "viscous friction, q' > 0", ...; "mass (inertia) M" when prismatic).
std::string mechanical_param_meaning(const std::string& name, bool prismatic);
//! "gain * u = J q'' + B q' + Fc sign(q') + offset" for these terms.
std::string mechanical_model_equation(const MechanicalTerms& terms);

//! The filtered, differentiated and decimated signals the least squares sees.
struct IdimSignals {
  std::vector<double> t_s;        //!< decimated times
  std::vector<double> position;   //!< filtered position (decimated)
  std::vector<double> velocity;   //!< q' (decimated column)
  std::vector<double> acceleration;
  std::vector<double> force;      //!< gain * u, decimated
  Eigen::MatrixXd X;              //!< regressor, one column per parameter
  double sample_rate_Hz = std::numeric_limits<double>::quiet_NaN();
  size_t raw_rows = 0;            //!< samples in the record
};

//! Build the IDIM regressor from a record. status is BadRecord with a message when the record
//! cannot be processed.
IdimSignals idim_signals(const MechanicalRecord& record, const IdimOptions& options, IdimStatus* status,
                         std::string* message);

struct IdimSummary {
  IdimStatus status = IdimStatus::NotRun;
  std::string message = "fit_idim() was not called";
  std::string method = "IDIM-LS";
  std::vector<std::string> names;
  Eigen::VectorXd theta;   //!< estimates, in names order (fixed ones at their value)
  Eigen::VectorXd stddev;  //!< standard deviations sigma sqrt(diag (X'X)^-1); NaN when fixed
  std::vector<bool> is_fixed;
  double condition_number = std::numeric_limits<double>::quiet_NaN();
  double relative_error_pct = std::numeric_limits<double>::quiet_NaN();  //!< 100 ||F - X theta|| / ||F||
  double fit_pct = std::numeric_limits<double>::quiet_NaN();             //!< force fit percent
  double sigma = std::numeric_limits<double>::quiet_NaN();               //!< residual std [N or N m]
  size_t rows_used = 0;
  IdimSignals signals;             //!< what was fitted (for plots)
  std::vector<double> predicted;   //!< X theta at the decimated times
  std::vector<std::string> weak;   //!< parameters in the undetermined direction when rank deficient
  LossKind loss = LossKind::Squared;  //!< as in the options
  int irls_iterations = 0;         //!< reweighted solves after the ordinary one (0: squared loss)
  bool irls_converged = true;      //!< false when max_irls_iterations ended the reweighting
  double loss_scale_force = std::numeric_limits<double>::quiet_NaN();  //!< final c [N or N m]
  size_t downweighted_rows = 0;    //!< rows with weight < 1 in the last pass
  std::string BriefReport() const;
};

//! IDIM-LS fit of the mechanical model.
IdimSummary fit_idim(const MechanicalRecord& record, const IdimOptions& options);

//! The force/torque a fitted model predicts on another record (same processing), with the
//! relative error and fit percent of that prediction: cross validation as in the benchmark.
struct IdimPrediction {
  IdimStatus status = IdimStatus::NotRun;
  std::string message;
  IdimSignals signals;
  std::vector<double> predicted;
  double relative_error_pct = std::numeric_limits<double>::quiet_NaN();
  double fit_pct = std::numeric_limits<double>::quiet_NaN();
};
IdimPrediction predict_idim(const MechanicalRecord& record, const IdimOptions& options, const Eigen::VectorXd& theta);

//! A position loop around the drive: u = kp kv (q_ref - q) - kv q'_est, |u| <= saturation
//! (0: none), computed once per sample and held (ZOH); q'_est = (q[k] - q[k-2]) / (2 dt), the
//! two-tap filtered position difference of the EMPS controller.
struct PositionLoop {
  double kp_1_s = 0.0;      //!< [1/s]
  double kv = 0.0;          //!< [input unit per (m/s) or (rad/s)]
  double saturation = 0.0;  //!< [input unit]
};

struct ClosedLoopSimulation {
  std::vector<double> position, velocity, input;  //!< at the record's times; input before the gain
};

//! Simulate the fitted mechanical model in the loop, driven by the reference position, from the
//! first measured position at rest. The plant is integrated by RK4 with `substeps` per sample.
//! added_input (empty: none) is added to the controller output before the saturation, as the
//! force pulses of the EMPS validation record are.
//! theta in mechanical_param_names(terms) order.
ClosedLoopSimulation simulate_closed_loop(const MechanicalTerms& terms, const Eigen::VectorXd& theta, double gain,
                                          const PositionLoop& loop, const std::vector<double>& t_s,
                                          const std::vector<double>& reference, double q0, int substeps = 10,
                                          const std::vector<double>& added_input = {});

}  // namespace jointdyn::identify
