// jointdyn/model/rigid_body.hpp: the link-side rigid-body dynamics of an open chain of revolute
// joints, tau = M(q) q'' + C(q, q') q' + g(q), as an interface. The KDL-backed arm model
// (URDF or DH, model/arm_dynamics.hpp) implements it; the coupled arm simulation and the workspace
// analysis use only this interface, and tests implement it in closed form
// (tests/two_link_closed_form.hpp). Beside it the two things every arm computation shares: the
// armature a joint's drive adds (defined once here) and the one forward-dynamics solve.
// SI, link side: q [rad], tau [N m]. M here is the links' own (no rotor inertia n^2 Jm).
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "model/joint.hpp"

namespace jointdyn::model {

class RigidBodyDynamics {
 public:
  virtual ~RigidBodyDynamics() = default;
  //! Number of joints.
  virtual int dof() const = 0;
  //! M(q) [kg m^2], dof x dof, symmetric positive (semi-)definite; links only.
  virtual void mass_matrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) const = 0;
  //! C(q, q') q' [N m].
  virtual void coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& c) const = 0;
  //! g(q) [N m]: the torque gravity asks of each joint (tau = ... + g(q) holds the arm still).
  virtual void gravity(const Eigen::VectorXd& q, Eigen::VectorXd& g) const = 0;
  //! C(q, q') q' + g(q) [N m]; an implementation may do it in one pass (KDL's: one RNE).
  virtual void bias_forces(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& b) const {
    Eigen::VectorXd g;
    coriolis(q, qd, b);
    gravity(q, g);
    b += g;
  }
  //! M(q) and C(q, q') q' + g(q) at once (g alone at q' = 0); an implementation may share the
  //! kinematics (KDL's: one pass for both).
  virtual void mass_matrix_and_bias(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::MatrixXd& M,
                                    Eigen::VectorXd& b) const {
    mass_matrix(q, M);
    bias_forces(q, qd, b);
  }
};

//! The inertia a joint's drive adds on the diagonal of M, link side [kg m^2]: n lump(motor).J =
//! n^2 Jm + Jl (Jl: link inertia the motor data carry beyond the arm's links, 0 in an arm config;
//! n J when the motor data give the total J). The one definition: the KDL model's armature, the
//! workspace's rotor terms and the coupled simulation's D all come from here.
inline double armature_kg_m2(const JointParams& motor) { return motor.gear_ratio * lump(motor).J; }

//! The one forward-dynamics solve: q'' = (M + diag(armature))^-1 (tau - bias) [rad/s^2] by
//! Cholesky. M is overwritten with M + diag(armature); llt keeps the factor (no allocation once sized).
inline void solve_forward_dynamics(Eigen::MatrixXd& M, const Eigen::VectorXd& armature, const Eigen::VectorXd& tau_minus_bias,
                                   Eigen::LLT<Eigen::MatrixXd>& llt, Eigen::VectorXd& qdd) {
  if (armature.size() == M.rows()) M.diagonal() += armature;
  llt.compute(M);
  qdd = llt.solve(tau_minus_bias);
}

}  // namespace jointdyn::model
