// jointdyn/io/config/arm_config.hpp: a rigid-body arm from YAML: the links from a URDF (arm.urdf, read
// by io/config/urdf_reader.hpp) or a DH table (arm.dh), plus per-joint motor data and gravity. Keys and
// units: configs/README.md ("Rigid-body arm"). The rod form of configs/paper_arm.yaml (arm.links)
// is read by io/config/model_config.hpp for margins/design; load_arm_config refuses it with a message
// saying how to convert.
#pragma once
#include <string>
#include <vector>

#include "io/config/config_sources.hpp"
#include "io/config/model_config.hpp"
#include "model/arm_model.hpp"
#include "model/drive.hpp"

namespace jointdyn::io {

struct ArmConfig {
  std::string path;
  model::ArmModel arm;
  //! Per moving joint (parallel to arm.motors): the drive's limits, NaN where not given.
  std::vector<model::DriveLimits> drives;
  //! The `analysis:` section (as a joint config's): its sample_rate_hz and computation delay are
  //! the loop every command analyses, designs and (`arm --simulate` without --sample-rate) runs.
  AnalysisSettings analysis;
  //! arm.feedforward (none, gravity, gravity+task; default none): the feed-forward of `arm
  //! --simulate` and of the design's task run when no --feedforward is given. `design --out`
  //! writes it, with analysis.sample_rate_hz, so the written arm reruns the certificate's task.
  std::string feedforward = "none";
  std::string description;            //!< "urdf <file>" or "dh standard" / "dh modified"
  std::vector<std::string> warnings;  //!< "file:line: link 'link1': ...": loaded, but not physical
  ConfigSources sources;
  //! Moving joints without motor data (no arm.joints entry): held still by their gearbox, at
  //! held_rad (arm.hold_rad, else 0 or the middle of the range when 0 is outside it). `arm` has
  //! them as fixed joints at that angle, so everything that reads `arm` (dynamics, workspace,
  //! design, simulation) sees the motorised joints only, the held ones locked exactly.
  std::vector<std::string> held_joints;
  std::vector<double> held_rad;
  //! The chain with every joint moving (held ones with placeholder motors: Jm 0, n 1), and per
  //! joint of it whether it is motorised; for the torque a held joint carries.
  model::ArmModel full;
  std::vector<bool> motorised;
};

//! The pose of the full chain (every joint of cfg.full) from the motorised joints' q and the held
//! joints' held_rad.
Eigen::VectorXd full_pose(const ArmConfig& cfg, const Eigen::VectorXd& q_motorised);

//! Hold the held joints at other angles (one per held joint, in held_joints' order): rebuilds
//! cfg->arm from cfg->full. InputError naming `flag` for a count that does not match.
void hold_at(ArmConfig* cfg, const std::vector<double>& held_rad, const std::string& flag);

//! A --q given for the full chain (cfg.full.dof() values) on an arm with held joints: holds them
//! at their values there (hold_at) and returns the motorised joints' part; a --q of cfg.arm.dof()
//! values (or empty) is returned as is.
std::vector<double> split_full_pose(ArmConfig* cfg, const std::vector<double>& q, const std::string& flag);

//! The words held_joints_line() starts with, so a note carrying it can be told apart.
inline constexpr const char* kHeldJointsNote = "held (no motor data, locked by the gearbox)";
//! "held (no motor data, locked by the gearbox): panda_joint1 at 0 rad, ..." or "" when none.
std::string held_joints_line(const ArmConfig& cfg);

//! True when the file's arm: section is a rigid-body description (has arm.urdf or arm.dh).
bool is_rigid_body_arm_config(const std::string& path);

//! Load arm.urdf (base_link, tip_link required) or arm.dh (convention standard|modified, links:
//! a list of rows), arm.gravity_m_s2 (default [0, 0, -9.81]) and arm.joints (one map of motor keys
//! per motorised joint, keyed by joint name; with the optional drive keys of model/drive.hpp; a
//! moving joint without an entry is held, see ArmConfig::held_joints) and arm.hold_rad (a map
//! joint -> angle for held joints). Throws InputError with file:line (or the URDF file
//! and element) for bad input: unknown keys, a joint name not in the chain, no joint with motor
//! data, a hold_rad for a motorised joint or outside the range, a NaN or negative-eigenvalue inertia. Physically inconsistent but usable inertias load,
//! with a warning naming the link and why (model::check_inertia()).
ArmConfig load_arm_config(const std::string& path);

}  // namespace jointdyn::io
