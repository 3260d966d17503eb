// jointdyn/identify/arm_consistent.hpp: a physically consistent full parameter set nearest to an
// IDIM-WLS base solution (issue 25 item 3; the aim of Sousa & Cortesao 2014 and Gaz et al. 2019).
// Each link is parametrised so that every value is a body: its pseudo-inertia
//   J = [[Sigma, m c], [(m c)', m]],  Sigma = tr(I_o)/2 1 - I_o   (I_o about the link origin)
// is positive definite exactly when m > 0 and the inertia about the CoM is positive definite with
// strict triangle inequalities (Wensing, Kim & Slotine 2017), and J = U U' with the log-Cholesky
// factor U = e^a [[e^d1, s12, s13, t1], [0, e^d2, s23, t2], [0, 0, e^d3, t3], [0, 0, 0, 1]]
// (Rucker & Wensing 2022), 10 free numbers per link; Ia, Fv, Fc as squares (>= 0), offsets free.
// Objective (Levenberg-Marquardt, numeric Jacobian):
//   || W X (K pi(u) - theta) ||^2 / s^2  +  prior_weight || u - u_prior ||^2
// the weighted torque difference to the base solution (X the fit's decimated base regressor, W its
// weights, s its residual std) plus a small pull to the prior (the arm config's set, made physical
// by clamping J's eigenvalues) that fixes what the data do not determine. Pure math.
#pragma once
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

#include "identify/arm_fit.hpp"

namespace jointdyn::identify {

//! A bound on a link's centre of mass c [m] in its link frame (the frame of ArmRegressor's m c):
//! lo < c < hi componentwise. With the log-Cholesky factor above, c = (t1, t2, t3) exactly, so
//! the box is kept by t_i = lo_i + (hi_i - lo_i) (1 + tanh s_i) / 2 with s_i free.
struct CenterOfMassBox {
  bool given = false;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
};

struct ArmConsistentOptions {
  double prior_weight = 1e-4;   //!< on || u - u_prior ||^2 (u dimensionless but a)
  //! Per link (regressor order), or empty: none. A prior outside its box starts at the nearest point
  //! inside (1e-6 of the width in).
  std::vector<CenterOfMassBox> com_boxes;
  //! Levenberg-Marquardt steps. A centre-of-mass box that moves a link's mass far from the prior
  //! takes several hundred (the PUMA test with link 3's c_y capped: about 1000; 200 stopped 7 % short).
  int max_iterations = 1000;
  double tolerance = 1e-10;     //!< stop when the cost falls by less than this fraction
  bool IsValid(std::string* error) const;
};

struct ArmConsistentResult {
  bool ok = false;
  std::string message = "consistent_parameters() was not called";
  Eigen::VectorXd pi;            //!< the full set (model::ArmRegressor order), physical
  Eigen::VectorXd base;          //!< K pi
  //! 100 ||X (K pi - theta)|| / ||X theta||: how far its torque prediction is from the base solution's.
  double torque_difference_pct = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  bool converged = false;        //!< the cost stopped falling (false: max_iterations spent; message says so)
};

//! prior: a full set (e.g. the config's, regressor.parameters(arm)); need not be physical.
ArmConsistentResult consistent_parameters(const model::ArmRegressor& regressor, const model::BaseParameters& base,
                                          const ArmFitSummary& fit, const Eigen::VectorXd& prior,
                                          const ArmConsistentOptions& options = {});

}  // namespace jointdyn::identify
