// jointdyn/model/arm_model.hpp: an open chain of revolute joints as plain data (pinocchio's
// immutable Model): kinematics and link inertials in URDF form, per-joint motor data, gravity.
// Both descriptions arrive here: a URDF (io/config/urdf_reader.cpp) maps one to one, a DH table
// (standard or modified, dh_segments() below) is converted. model/arm_dynamics.hpp computes
// M(q), C(q, q')q', g(q) from it (Orocos KDL underneath).
//
// Frames (URDF): a segment is one joint plus the link it moves. Its child link frame is
//   T_parent_child(q) = [origin_rotation, origin_m] * Rot(axis, q)
// and the link's centre of mass and inertia tensor are given in that child frame (an inertial
// origin rotation is applied before they get here: I_link = R I_urdf R^T).
// SI, link side: q [rad], M [kg m^2], torques [N m].
#pragma once
#include <Eigen/Core>

#include <string>
#include <vector>

#include "model/joint.hpp"

namespace jointdyn::model {

//! One joint and its child link.
struct ArmSegment {
  std::string joint_name = "joint";
  std::string link_name = "link";
  bool fixed = false;  //!< a fixed joint (URDF type "fixed"): its link moves with the parent
  Eigen::Matrix3d origin_rotation = Eigen::Matrix3d::Identity();  //!< parent link frame -> joint frame
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();             //!< [m] joint frame origin in the parent frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                //!< unit rotation axis, joint frame
  double min_rad = -3.14159265358979323846;  //!< joint range [rad] (continuous joints: [-pi, pi])
  double max_rad = 3.14159265358979323846;
  bool limited = false;  //!< the range is the joint's (URDF revolute <limit>, DH range_rad), not the default
  double mass_kg = 0.0;                                             //!< m [kg]
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();                  //!< [m] centre of mass, link frame
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();          //!< [kg m^2] about the CoM, link-frame axes
};

//! The arm: segments from the base link to the tip link, with motor data per moving joint.
struct ArmModel {
  std::string name = "arm";
  std::string base_link = "base_link";
  std::string tip_link = "tip";
  std::vector<ArmSegment> segments;  //!< base to tip; fixed ones included
  std::vector<JointParams> motors;   //!< one per moving (non-fixed) segment, base to tip; name = joint name
  //! Coulomb friction Fc [N m] per moving joint, link side (|n| times the motor-side Tc), >= 0;
  //! used by the coupled simulation (arm.joints.NAME.coulomb_friction_Nm; 0 when not given).
  std::vector<double> coulomb_friction_Nm;
  Eigen::Vector3d gravity_m_s2{0.0, 0.0, -9.81};  //!< gravitational acceleration in the base frame

  //! Number of moving joints.
  int dof() const;
  //! The moving segments, base to tip (pointers into segments).
  std::vector<const ArmSegment*> moving() const;
  //! Index (0-based, among moving joints) of the joint with this name; -1 if none.
  int joint_index(const std::string& joint_name) const;
};

//! One DH row: a revolute joint and the link it moves. Standard DH (Denavit-Hartenberg 1955,
//! as the Robotics Toolbox's DHRobot): A_i = Rz(q + theta) Tz(d) Tx(a) Rx(alpha). Modified DH
//! (Craig 1986): A_i = Rx(alpha) Tx(a) Rz(q + theta) Tz(d), alpha and a of the previous axis.
//! Mass, CoM and inertia are in link frame i (the frame after A_i) in both conventions.
struct DhRow {
  std::string joint_name = "joint";
  std::string link_name = "link";
  double d_m = 0.0, a_m = 0.0, alpha_rad = 0.0, theta_rad = 0.0;
  double min_rad = -3.14159265358979323846, max_rad = 3.14159265358979323846;
  bool limited = false;  //!< range_rad was given
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();  //!< about the CoM, frame i axes
};

enum class DhConvention { Standard, Modified };

//! The segments of a DH table in the URDF form above. Standard DH: the segment's link frame is
//! frame i-1 turned by q_i about z; the fixed part Tz(d) Tx(a) Rx(alpha) becomes the next joint's
//! origin, and the link's CoM and inertia are carried into that frame. Modified DH maps directly.
std::vector<ArmSegment> dh_segments(const std::vector<DhRow>& rows, DhConvention convention);

//! Rotation matrix of URDF roll-pitch-yaw angles: Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rpy_rotation(double roll_rad, double pitch_rad, double yaw_rad);

//! What check_inertia() found about one link's inertia tensor.
struct InertiaCheck {
  bool error = false;        //!< not finite, far outside any arm, not symmetric, a negative eigenvalue, or mass < 0
  std::string message;       //!< "" when nothing to say; otherwise why (errors and warnings)
};

//! Physical consistency of a link (mass, CoM, inertia about the CoM). Errors: a NaN or infinite
//! entry, a value far outside any arm (mass > 1e6 kg, |CoM| > 1e3 m, |inertia| > 1e6 kg m^2: the
//! torques would overflow or mean nothing), negative mass, an asymmetric tensor, an eigenvalue
//! < -1e-12 * trace. Warnings (the set
//! loads; published sets are not always consistent): a principal moment larger than the sum of
//! the other two (triangle inequality, with 1e-9 relative slack), which also covers a tensor of
//! rank 1, semi-definite in a way no body is. A thin rod (one zero eigenvalue, the other two
//! equal) is a consistent limit and passes silently.
InertiaCheck check_inertia(double mass_kg, const Eigen::Vector3d& com_m, const Eigen::Matrix3d& inertia_kg_m2);

}  // namespace jointdyn::model
