// jointdyn/pipeline/arm_held.hpp: the joints of an arm config without motor data (io::ArmConfig::
// held_joints), held still by their gearbox: which they are, the angle each is locked at and the
// torque that holds it, for every arm output (JSON "motorised_joints" and "held_joints", and a
// table line). A held joint is a fixed joint of cfg.arm; its torque comes from cfg.full, the chain
// with every joint moving, with the held joints' speed and acceleration 0.
#pragma once
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

#include "analysis/arm_workspace.hpp"
#include "io/config/arm_config.hpp"
#include "io/writers/output.hpp"

namespace jointdyn::pipeline {

struct HeldJoint {
  std::string name;
  double q_rad = 0.0;      //!< the angle it is locked at [rad]
  double torque_Nm = 0.0;  //!< the torque that holds it at the given state [N m] (gravity alone at rest)
  //! Over a run (a simulation's recorded states) or the workspace (gravity at rest, every pose of
  //! the motorised joints): max |torque| [N m]; NaN when neither.
  double torque_max_abs_Nm = std::numeric_limits<double>::quiet_NaN();
  std::string over;  //!< "run" or "workspace" with torque_max_abs_Nm
};

//! The held joints' torques at a state of the motorised joints (q, qd, qdd of cfg.arm; qd, qdd
//! empty = 0): inverse dynamics of cfg.full, links only, at the full pose with the held joints still.
std::vector<HeldJoint> held_joints(const io::ArmConfig& cfg, const Eigen::VectorXd& q, const Eigen::VectorXd& qd = {},
                                   const Eigen::VectorXd& qdd = {});

//! The same over a run (q, qd, qdd: samples x cfg.arm.dof()): torque_Nm at the first row at rest
//! (q' = q'' = 0, the torque that holds the start pose), torque_max_abs_Nm over every row.
std::vector<HeldJoint> held_joints_over(const io::ArmConfig& cfg, const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd,
                                        const Eigen::MatrixXd& qdd);

//! The largest gravity torque each held joint carries over the motorised joints' workspace (the
//! held ones at their angles), at rest: analysis::arm_workspace on cfg.full with the held joints'
//! ranges pinned to their angles, searched as `options` say; sets torque_max_abs_Nm and over.
void add_workspace_gravity(const io::ArmConfig& cfg, const analysis::WorkspaceOptions& options,
                           std::vector<HeldJoint>* held);

//! Adds "motorised_joints": [names] and "held_joints": [{"name", "q_rad", "torque_Nm",
//! "torque_max_abs_Nm" and "over" (a run or the workspace only)}] to j.
void add_held_json(const io::ArmConfig& cfg, const std::vector<HeldJoint>& held, io::Json* j);

//! "motorised: a, b; held (no motor data, locked by the gearbox): c at 0 rad (holding -3.2 N m), ...\n",
//! or "" when every joint is motorised.
std::string held_text(const io::ArmConfig& cfg, const std::vector<HeldJoint>& held);

//! The motorised joints' pose: q when given (one value per joint of cfg.arm), else each at 0 or
//! the middle of its range when 0 is outside it (the nominal pose).
Eigen::VectorXd motorised_pose(const io::ArmConfig& cfg, const std::vector<double>& q = {});

//! InputError naming `flag` when a JOINT=... spec (--step, --move) names a held joint: it has no
//! motor to move it.
void refuse_held_specs(const io::ArmConfig& cfg, const std::vector<std::string>& specs, const std::string& flag);

}  // namespace jointdyn::pipeline
