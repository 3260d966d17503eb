// jointdyn/analysis/arm_simulation_modes.hpp: the electrical fast modes of one held control period
// of the coupled arm (analysis/arm_simulation.hpp), taken out of the state the integrator sees.
//
// Over a period the voltage is held, and the armature currents obey L i' = V - R i - Kb q', a
// linear ODE in i with the time constant L/R (0.28 ms for an RE 40, against a 1 ms period and
// mechanical time constants of tens of ms). An explicit error-controlled integrator spends most of
// its steps resolving that transient after each new voltage. The period's linearisation in
// z = [q' - q'_k, i - i_k] (t_k the period's start):
//   z' = A z + f,  A = [[0, B], [-diag(Kb/L), -diag(R/L)]],  f = [q''_k, i'_k],
//   B = (M(q_k) + D)^-1 diag(n Kt)   (the torque of a current on every link's acceleration;
//   a joint whose current limiter holds it at t_k has i' = 0: its row of the lower blocks is 0),
// has, with A = V diag(mu) V^-1, the solution z(s) = sum_m v_m d_m (exp(mu_m s) - 1), d_m =
// (V^-1 f)_m / mu_m. Its fast modes (Re mu_m < -kFastFraction min_j R_j/L_j: the electrical
// ones, shifted by the back-EMF coupling) give
//   x_f(s) = [sum_fast v^qd_m d_m ((exp(mu_m s) - 1)/mu_m - s), sum_fast v_m d_m (exp(mu_m s) - 1)]
// (zero at s = 0, the q part the integral of the q' part), and the integrator follows
// y = x - x_f(s):  y' = F(y + x_f(s), t) - x_f'(s),  y(t_k) = x(t_k),  x(t_k+1) = y + x_f(h).
// This is an exact change of variables whatever the modes are (F, the full nonlinear right-hand
// side with the amplifier's limits, is evaluated at x itself): the modes only decide how smooth
// y is, so how long the steps can be. V and its inverse are reused while B stays within
// kRefreshRelative of the B they were computed at (a stale basis costs steps, never accuracy).
#pragma once
#include <Eigen/Core>
#include <complex>
#include <vector>

namespace jointdyn::analysis {

class ElectricalModes {
 public:
  static constexpr double kFastFraction = 0.3;     //!< fast: Re mu < -0.3 min R/L
  static constexpr double kRefreshRelative = 1e-3;  //!< recompute the basis when max|dB| > 1e-3 max|B|

  //! kb_over_L = Kb/L [V s/rad / H], r_over_L = R/L [1/s] per joint (constant over a run).
  ElectricalModes(const Eigen::VectorXd& kb_over_L, const Eigen::VectorXd& r_over_L);

  //! A period starts: B [rad/s^2 per A] at x_k and f = [q''_k, i'_k] (2n). False when no fast mode
  //! was found or the fast modes' total excursion (max |x_f(inf)| over q', i) is at most
  //! `negligible` (a settled loop: the caller integrates x itself, without the transform's cost).
  //! held[j]: joint j's current limiter holds its i (i' = 0): its electrical row of A is zero.
  bool start(const Eigen::MatrixXd& B, const Eigen::VectorXd& f, double negligible, const std::vector<bool>& held);

  //! x_f(s) and x_f'(s), each 3n ([q, q', i]); either may be null.
  void at(double s, Eigen::VectorXd* x_f, Eigen::VectorXd* x_f_dot) const;

  long bases_computed() const { return bases_; }

 private:
  int n_;
  Eigen::VectorXd kb_over_L_, r_over_L_;
  Eigen::MatrixXd B_used_;       //!< the B of the current basis
  std::vector<bool> held_used_;  //!< and its held joints
  Eigen::MatrixXcd Vf_;          //!< 2n x m: the fast right eigenvectors
  Eigen::MatrixXcd Wf_;          //!< m x 2n: the matching rows of V^-1
  Eigen::VectorXcd mu_, d_;      //!< the fast eigenvalues [1/s] and this period's amplitudes
  //! All fast modes real (the usual case: R/L well above the back-EMF coupling): the same in
  //! real arithmetic, 1/mu kept.
  bool real_ = false;
  Eigen::MatrixXd Vr_, Wr_;
  Eigen::VectorXd mur_, inv_mur_, dr_;
  mutable Eigen::VectorXcd e_, w_;  //!< work
  mutable Eigen::VectorXd er_, wr_, zr_;
  long bases_ = 0;
  bool basis(const Eigen::MatrixXd& B, const std::vector<bool>& held);
  void at_real(double s, Eigen::VectorXd* x_f, Eigen::VectorXd* x_f_dot) const;
};

}  // namespace jointdyn::analysis
