// jointdyn/design/arm_excitation.hpp: an exciting trajectory for arm identification (Swevers,
// Ganseman, Tukel, De Schutter & Van Brussel 1997): per joint a periodic Fourier series
//   q_j(t) = c_j + sum_{l=1..K} a_jl / (l w) sin(l w t) - b_jl / (l w) cos(l w t),   w = 2 pi f
// starting and ending at rest (q'(0) = sum_l a_jl = 0 and q''(0) = w sum_l l b_jl = 0: a_j1 and
// b_j1 follow from the others), chosen to minimise the condition number of the base regressor
// Y_b stacked over the period. Every candidate is made feasible before it is scored: joint j's
// coefficients are scaled by the largest factor that keeps q inside 95 % of its range (c_j centres
// it), |q'| <= max velocity and |q''| <= max acceleration. NLopt COBYLA (design/nlopt_backend) over
// the free coefficients in [-1, 1] from a seeded random start. Pure math.
#pragma once
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

#include "model/arm_base_parameters.hpp"

namespace jointdyn::design {

struct ExcitationOptions {
  int harmonics = 5;                    //!< K >= 2
  double base_frequency_Hz = 0.1;       //!< f; the period is 1 / f
  double max_velocity_rad_s = 1.0;      //!< every joint
  double max_acceleration_rad_s2 = 3.0; //!< every joint
  int points = 60;                      //!< states per period in the condition number
  int max_evals = 1500;                 //!< NLopt objective calls
  unsigned seed = 1;
  bool IsValid(std::string* error) const;
};

struct ExcitationResult {
  bool ok = false;
  //! ok, but NLopt stopped at max_evals (NLOPT_MAXEVAL_REACHED) rather than on its tolerance: the
  //! best trajectory found is kept (design's DesignStatus::MaxEvaluations, "max_evaluations").
  bool evaluation_limit = false;
  std::string message = "optimize_excitation() was not called";
  Eigen::MatrixXd a, b;        //!< dof x K, scaled (feasible)
  Eigen::VectorXd c;           //!< [rad] per joint
  double condition_number = std::numeric_limits<double>::quiet_NaN();          //!< of Y_b over the points
  double initial_condition_number = std::numeric_limits<double>::quiet_NaN();  //!< of the random start
  int evaluations = 0;
  double base_frequency_Hz = 0.1;
  //! q, q', q'' at time t [s].
  void state(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd) const;
};

//! limits: per joint [lo, hi] (the arm's moving joints' ranges).
ExcitationResult optimize_excitation(const model::ArmRegressor& regressor, const model::BaseParameters& base,
                                     const std::vector<std::pair<double, double>>& limits,
                                     const ExcitationOptions& options);

}  // namespace jointdyn::design
