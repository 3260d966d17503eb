// jointdyn/model/arm_regressor.hpp: the arm's inverse dynamics written linear in its parameters,
//   tau = Y(q, q', q'') pi                                  (link side, SI; Khalil & Dombre ch. 9)
// built directly from the recursive Newton-Euler equations (Atkeson, An & Hollerbach 1986): the
// forward pass gives each link's angular velocity w, angular acceleration w' and the acceleration
// a of its frame origin (gravity as a base acceleration -g); the wrench of link j about its origin,
// in its frame, is A_j pi_j with
//   f = m a + (S(w') + S(w)^2) (m c),   n = I_o w' + w x (I_o w) - a x (m c)   (S(v) x = v x x),
// and the backward pass carries A_j down to every joint i <= j and projects the moment on axis i.
// Plain Eigen (no KDL): tests check Y pi against model::ArmDynamics (KDL's RNE) to 1e-10.
//
// Parameters (column order), per moving link k (fixed links after it are lumped into it):
//   m, mx, my, mz (m c), Ixx, Ixy, Ixz, Iyy, Iyz, Izz
// with c the centre of mass and I_o = I_c + m (c'c 1 - c c') the inertia ABOUT THE LINK FRAME
// ORIGIN (the joint frame of model/arm_model.hpp: on joint k's axis), in link-frame axes; then
// per joint (the enabled ones of ArmFrictionTerms, in this order):
//   Ia (armature, rotor inertia n^2 Jm: tau += Ia q''), Fv (viscous: Fv q'), Fc (Coulomb:
//   Fc sign(q'), sign = 0 for |q'| <= coulomb_rest_rad_s), offset (a constant torque).
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "model/arm_model.hpp"

namespace jointdyn::model {

//! Which per-joint terms the regressor has besides the links' 10 inertial parameters.
struct ArmJointTerms {
  bool armature = true;  //!< Ia q''
  bool viscous = true;   //!< Fv q'
  bool coulomb = true;   //!< Fc sign(q')
  bool offset = true;    //!< a constant torque
  //! |q'| at or below this [rad/s] counts as rest for the Coulomb term (sign 0): a joint held
  //! still, its velocity only rounding or an encoder's flicker, carries no Coulomb column.
  double coulomb_rest_rad_s = 1e-4;
  int count() const { return int(armature) + int(viscous) + int(coulomb) + int(offset); }
};

class ArmRegressor {
 public:
  static constexpr int kLinkParameters = 10;

  ArmRegressor() : gravity_(Eigen::Vector3d::Zero()) {}  //!< an empty arm (dof 0)
  explicit ArmRegressor(const ArmModel& arm, const ArmJointTerms& terms = {});

  int dof() const { return static_cast<int>(bodies_.size()); }
  int num_parameters() const { return static_cast<int>(names_.size()); }
  const ArmJointTerms& terms() const { return terms_; }
  //! "<link>.m", "<link>.mx", ..., "<link>.Izz", then "<joint>.Ia", "<joint>.Fv", "<joint>.Fc", "<joint>.offset".
  const std::vector<std::string>& names() const { return names_; }
  //! SI unit of parameter k ("kg", "kg m", "kg m^2", "N m s/rad", "N m").
  std::string unit(int k) const;
  //! Index of the first per-joint term (10 dof).
  int joint_terms_begin() const { return kLinkParameters * dof(); }

  //! Y [dof x num_parameters()] at one state. Y must already have that size.
  void compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
               Eigen::Ref<Eigen::MatrixXd> Y) const;
  Eigen::MatrixXd compute(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) const;

  //! pi of an arm with this one's kinematics: its links' inertials (lumped as above), Ia = n^2 Jm,
  //! Fv = n^2 Bm + Bl (model/joint.hpp's lump), Fc = arm.coulomb_friction_Nm (0 when absent),
  //! offset 0.
  Eigen::VectorXd parameters(const ArmModel& arm) const;

 private:
  struct Body {
    Eigen::Matrix3d R0;  //!< parent moving frame (or base) -> joint frame at q = 0
    Eigen::Vector3d p0;  //!< [m] joint frame origin in the parent moving frame
    Eigen::Vector3d axis;
  };
  std::vector<Body> bodies_;
  ArmJointTerms terms_;
  std::vector<std::string> names_;
  Eigen::Vector3d gravity_;
};

//! The 10 parameters of one rigid body (mass, CoM and inertia about the CoM, in frame F) about
//! the origin of frame F: [m, m c, Ixx, Ixy, Ixz, Iyy, Iyz, Izz] of I_o = I_c + m (c'c 1 - c c').
Eigen::Matrix<double, 10, 1> link_parameters(double mass_kg, const Eigen::Vector3d& com_m,
                                             const Eigen::Matrix3d& inertia_com_kg_m2);

//! The inverse: mass, CoM and inertia about the CoM of a 10-vector (com 0 when m = 0).
void link_inertials(const Eigen::Matrix<double, 10, 1>& p, double* mass_kg, Eigen::Vector3d* com_m,
                    Eigen::Matrix3d* inertia_com_kg_m2);

}  // namespace jointdyn::model
