// jointdyn/model/arm.hpp: the 3-DOF articulated arm (base yaw, shoulder pitch, elbow pitch)
// of the paper's Fig. 4, reduced to one link inertia per joint for independent joint control.
// Links are rods (uniform unless the centre of mass or inertia is given). Gravity and coupling
// are the disturbance d = tau_l / r of the independent-joint scheme, not modelled here.
#pragma once
#include <array>
#include <limits>
#include <string>

#include "model/joint.hpp"

namespace jointdyn::model {

struct ArmLink {
  std::string name = "link";
  double mass_kg = 0.0;    //!< m [kg]
  double length_m = 0.0;   //!< L [m], joint to joint
  double com_m = std::numeric_limits<double>::quiet_NaN();  //!< [m] from its proximal joint; NaN = L/2
  double inertia_com_kg_m2 = std::numeric_limits<double>::quiet_NaN();  //!< about the CoM, pitch axis; NaN = m L^2/12
};

enum class ArmPose {
  Nominal,    //!< every joint at its nominal angle
  WorstCase,  //!< each joint's link inertia maximised over the ranges of the joints outboard of it
};

struct ArmJoint {
  JointParams motor;          //!< motor, gear and electrical data; link_inertia_kg_m2 is computed
  bool link_inertia_given = false;  //!< true: keep motor.link_inertia_kg_m2 as given
  double nominal_rad = 0.0;   //!< angle used for ArmPose::Nominal
  double min_rad = -3.14159265358979323846;  //!< joint range, used for ArmPose::WorstCase
  double max_rad = 3.14159265358979323846;
};

//! Joint 0 base (yaw about the vertical), 1 shoulder (pitch), 2 elbow (pitch).
//! Shoulder angle q1 is the upper link's elevation; elbow angle q2 is relative to the upper link.
struct Arm {
  ArmLink upper;               //!< link 1, shoulder to elbow
  ArmLink fore;                //!< link 2, elbow to tip
  double payload_kg = 0.0;     //!< point mass at the tip
  std::array<ArmJoint, 3> joints;
  ArmPose pose = ArmPose::Nominal;
};

//! Link inertia [kg m^2] about joint k's axis at shoulder angle q1 and elbow angle q2,
//! counting every link outboard of joint k (the paper adds J_l2 to joint I; this is general).
double link_inertia_kg_m2(const Arm& arm, int joint, double q1_rad, double q2_rad);

//! The three joints with link_inertia_kg_m2 filled in at arm.pose (unless given).
std::array<JointParams, 3> arm_joints(const Arm& arm);

}  // namespace jointdyn::model
