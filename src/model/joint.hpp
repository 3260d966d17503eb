// jointdyn/model/joint.hpp: one robot joint = armature circuit + DC motor + gear + link.
// Paper eqs. 19-22: J = n Jm + Jl/n, B = n Bm + Bl/n (link side, in motor-torque units),
// back-EMF term n Ke (eq. 20; eq. 21 drops the n, offered as BackEmfConvention::PaperEq21).
#pragma once
#include <limits>
#include <string>
#include <vector>

namespace jointdyn::model {

enum class BackEmfConvention {
  Physical,   //!< V = R i + L di/dt + n Ke q'  (eq. 20; the default)
  PaperEq21,  //!< V = R i + L di/dt + Ke q'    (eq. 21 as printed; equal to Physical at n = 1)
};

//! The position controller of a joint, C(s) = Kp + Ki/s + Kd s/(Tf s + 1) on e = q_ref - q
//! (analysis/loop_spec.hpp builds it; its words p, pd, pid are model/joint_fields.hpp's).
enum class ControllerKind {
  P,    //!< Kp: the paper's proportional loop (Kd, Ki not used)
  PD,   //!< Kp + Kd s/(Tf s + 1)
  PID,  //!< Kp + Ki/s + Kd s/(Tf s + 1)
};

//! A joint as the user describes it. Either give the components (motor and link inertia and
//! damping plus the gear ratio) or the link-side totals J and B directly, as the paper's
//! Table 2 does. A total, when given (not NaN), replaces the reflected components.
struct JointParams {
  std::string name = "joint";
  double motor_inertia_kg_m2 = 0.0;        //!< Jm [kg m^2], rotor (+ gear) inertia
  double motor_damping_Nms_per_rad = 0.0;  //!< Bm [N m s/rad], motor viscous friction
  double link_inertia_kg_m2 = 0.0;         //!< Jl [kg m^2], link inertia about the joint axis
  double link_damping_Nms_per_rad = 0.0;   //!< Bl [N m s/rad], link-side viscous friction
  double total_inertia_kg_m2 = std::numeric_limits<double>::quiet_NaN();      //!< J [kg m^2]; NaN = n Jm + Jl/n
  double total_damping_Nms_per_rad = std::numeric_limits<double>::quiet_NaN();  //!< B [N m s/rad]; NaN = n Bm + Bl/n
  double resistance_ohm = 1.0;             //!< R [ohm], armature resistance
  double inductance_H = 1e-3;              //!< L [H], armature inductance
  double torque_constant_Nm_per_A = 0.1;   //!< Kt [N m/A]
  double back_emf_V_s_per_rad = 0.1;       //!< Ke [V s/rad]
  double gear_ratio = 1.0;                 //!< n = r_l / r_m, so theta_m = n q
  //! Kp [V/rad], proportional position loop gain: V = Kp (q_ref - q) with the P controller. Not part
  //! of the plant; every analysed loop is C(s) G(s), C = Kp for P. 1 is the paper's unity feedback.
  double loop_gain_V_per_rad = 1.0;
  //! Kd [V s/rad], derivative gain (PD, PID): the term Kd s/(Tf s + 1) of C(s).
  double derivative_gain_V_s_per_rad = 0.0;
  //! Ki [V/(rad s)], integral gain (PID): the term Ki/s of C(s).
  double integral_gain_V_per_rad_s = 0.0;
  //! Tf [s], derivative filter time constant (PD, PID); 0 = an unfiltered derivative Kd s.
  double derivative_filter_s = 0.0;
  ControllerKind controller = ControllerKind::P;
  BackEmfConvention back_emf_convention = BackEmfConvention::Physical;
};

//! The lumped third-order plant seen from the link: (J s + B)(L s + R) + Kb Kt.
//! Templated so the same struct carries doubles (analysis) and Ceres Jets (identify).
template <typename T>
struct Lumped {
  T J;   //!< [kg m^2] link-side inertia (motor-torque units, eq. 19)
  T B;   //!< [N m s/rad] link-side viscous damping
  T R;   //!< [ohm]
  T L;   //!< [H]
  T Kt;  //!< [N m/A]
  T Kb;  //!< [V s/rad] back-EMF coefficient on link speed: n Ke (or Ke under PaperEq21)
};

//! The paper's Table 2 joint I as link-side totals: J = 0.001 kg m^2, R = 2.5 ohm, L = 0.004 H,
//! Kt = Ke = 0.1, n = 1, with damping B (the paper sweeps it; 0.001 N m s/rad is its first value).
//! configs/paper_joint1.yaml holds the same joint (tests/io_model_config_test.cpp checks they agree).
JointParams paper_joint1(double damping_Nms_per_rad = 0.001);

//! Reflect the components to the link (eq. 19) and pick the back-EMF term (eq. 20/21).
Lumped<double> lump(const JointParams& p);

//! One problem found by validate(): the field, its value and what was expected.
struct FieldIssue {
  std::string field;
  double value;
  std::string expected;  //!< e.g. "> 0"
};
//! Physical checks, as model::joint_fields() states them (R, L, Kt, Ke, n, total J > 0; the other
//! inertias and damping >= 0; all finite), then the reflected inertia > 0. Issues come in table
//! order; `field` is the YAML key.
std::vector<FieldIssue> validate(const JointParams& p);

//! The same joint with J and B given as the link-side totals lump() reflects (components zeroed):
//! the form a truth file or a fit result states.
JointParams link_side_totals(const JointParams& p);

//! A joint known by its link-side totals J, B at its gear ratio n0 (a fit) split into motor and
//! link parts from the motor inertia Jm (datasheet): Jl = n0 (J - n0 Jm), and, when Bm is given
//! (not NaN), Bl = n0 (B - n0 Bm); then the joint at another n reflects as J(n) = n Jm + Jl/n
//! (eq. 19). Without Bm, B stays the fitted link-side total. False, with the reason in *why, when
//! Jl <= 0 or Bl < 0 (the motor part alone exceeds the total).
//! The inertia-matching gear ratio sqrt(Jl/Jm): the n at which the reflected link inertia Jl/n^2
//! equals the motor's Jm, so a motor torque buys the most link acceleration. NaN unless the
//! joint is given by components (total J not given) with Jm > 0 and Jl > 0.
double inertia_matching_gear_ratio(const JointParams& p);

bool split_at_gear(const JointParams& totals, double Jm, double Bm, JointParams* out, std::string* why);

}  // namespace jointdyn::model
