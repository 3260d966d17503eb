// jointdyn/io/arm_config.hpp: a rigid-body arm from YAML: the links from a URDF (arm.urdf, read
// by io/urdf_reader.hpp) or a DH table (arm.dh), plus per-joint motor data and gravity. Keys and
// units: configs/README.md ("Rigid-body arm"). The rod form of configs/paper_arm.yaml (arm.links)
// is read by io/model_config.hpp for margins/design; load_arm_config refuses it with a message
// saying how to convert.
#pragma once
#include <string>
#include <vector>

#include "io/config_sources.hpp"
#include "model/arm_model.hpp"
#include "model/drive.hpp"

namespace jointdyn::io {

struct ArmConfig {
  std::string path;
  model::ArmModel arm;
  //! Per moving joint (parallel to arm.motors): the drive's limits, NaN where not given.
  std::vector<model::DriveLimits> drives;
  std::string description;            //!< "urdf <file>" or "dh standard" / "dh modified"
  std::vector<std::string> warnings;  //!< "file:line: link 'link1': ...": loaded, but not physical
  ConfigSources sources;
};

//! True when the file's arm: section is a rigid-body description (has arm.urdf or arm.dh).
bool is_rigid_body_arm_config(const std::string& path);

//! Load arm.urdf (base_link, tip_link required) or arm.dh (convention standard|modified, links:
//! a list of rows), arm.gravity_m_s2 (default [0, 0, -9.81]) and arm.joints (one map of motor keys
//! per moving joint, keyed by joint name; with the optional drive keys of model/drive.hpp). Throws InputError with file:line (or the URDF file
//! and element) for bad input: unknown keys, a joint name not in the chain, a joint without motor
//! data, a NaN or negative-eigenvalue inertia. Physically inconsistent but usable inertias load,
//! with a warning naming the link and why (model::check_inertia()).
ArmConfig load_arm_config(const std::string& path);

}  // namespace jointdyn::io
