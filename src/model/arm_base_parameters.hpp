// jointdyn/model/arm_base_parameters.hpp: the base (identifiable) parameters of tau = Y pi
// (Gautier 1990; Khalil & Dombre sec. 12.3): Y stacked over random states has rank r < p, and
//   Y pi = Y_b pi_b,   pi_b = pi_I + beta pi_D = K pi
// with Y_b = Y's independent columns I, the dependent ones D = Y_I beta. Each base parameter is
// led by one full parameter (its column in Y_b) and regroups into it the dependent ones with
// their coefficients.
// How: columns scaled to unit norm; the rank from a QR with column pivoting (Eigen's
// ColPivHouseholderQR, |R_kk| <= tolerance |R_00| counts as zero); the independent set chosen in
// parameter order (a column joins when its component orthogonal to those already chosen exceeds
// tolerance of its norm, modified Gram-Schmidt twice), so that, as in Khalil's regrouping, a
// link's mass and first moments fold into the previous link's inertia; beta by least squares.
// The two must agree on the count (status RankMismatch otherwise). Pure math.
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "model/arm_regressor.hpp"

namespace jointdyn::model {

struct BaseParameterOptions {
  int states = 0;                       //!< random states stacked; 0: max(100, 5 p / dof)
  unsigned seed = 1;                    //!< of the random states
  double max_velocity_rad_s = 2.0;      //!< q' uniform in +-this
  double max_acceleration_rad_s2 = 5.0; //!< q'' uniform in +-this (q uniform in each joint's range)
  double tolerance = 1e-8;              //!< relative: a column below this is dependent
  double coefficient_tolerance = 1e-9;  //!< |beta| below this is a structural zero
  bool IsValid(std::string* error) const;
};

//! Which columns of a matrix are independent, in column order, and how the others combine.
struct ColumnBasis {
  int rank = 0;                 //!< number of independent columns (the greedy selection's)
  int pivoted_rank = 0;         //!< rank by the column-pivoted QR (should equal rank)
  std::vector<int> independent; //!< column indices, ascending
  std::vector<int> dependent;   //!< the others, ascending
  Eigen::MatrixXd beta;         //!< rank x dependent.size(): X_D = X_I beta
  //! rank x cols: base = K full (K = [1 | beta] on I and D).
  Eigen::MatrixXd K;
};

//! Column basis of X (rows >= cols recommended). Zero columns (norm <= 1e-10 of the largest: rounding)
//! are dependent with beta 0.
ColumnBasis column_basis(const Eigen::MatrixXd& X, double tolerance = 1e-8, double coefficient_tolerance = 1e-9);

enum class BaseParameterStatus { Ok = 0, RankMismatch = 1 };

struct BaseParameters {
  BaseParameterStatus status = BaseParameterStatus::Ok;
  std::string message;
  int full_count = 0;             //!< p
  ColumnBasis basis;              //!< over the full parameters
  std::vector<std::string> names; //!< each base parameter's lead (a full parameter's name)
  std::vector<std::string> combinations;  //!< "link2.Ixx + 0.1865 link3.m - link3.Iyy"
  std::vector<std::string> units;         //!< of the lead
  int count() const { return basis.rank; }
  //! Base parameters that regroup only link inertials (lead below 10 dof) and the rest (joint terms).
  int inertial_count = 0, joint_term_count = 0;
  //! pi_b = K pi.
  Eigen::VectorXd base_of(const Eigen::VectorXd& pi) const { return basis.K * pi; }
  //! The columns of a full regressor (rows x p) that form Y_b (rows x count()).
  Eigen::MatrixXd base_columns(const Eigen::MatrixXd& Y) const;
};

//! The base parameters of an arm's regressor, from random states inside arm's joint ranges.
BaseParameters base_parameters(const ArmRegressor& regressor, const ArmModel& arm,
                               const BaseParameterOptions& options = {});

//! "a + 0.5 b - c" of coefficient vector k over names (terms with |k_i| <= tol left out; 6 digits).
std::string combination_text(const Eigen::VectorXd& k, const std::vector<std::string>& names, double tol = 1e-9);

}  // namespace jointdyn::model
