// jointdyn/io/config/joint_section.hpp: INTERNAL to io (MapReader, yaml-cpp). The motor, gear and
// electrical keys of one joint map (model::joint_fields()), shared by the joint and rod-arm
// configs (model_config.cpp) and the rigid-body arm config (arm_config.cpp), and the `analysis:`
// section both read.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "io/config/model_config.hpp"
#include "io/config/yaml_reader.hpp"
#include "model/drive.hpp"
#include "model/joint.hpp"

namespace jointdyn::io {

//! Reads the joint keys of one map. in_arm: motor_inertia_kg_m2 is required and the total
//! inertia_kg_m2 refused (the link inertia comes from the arm); *link_inertia_given says whether
//! link_inertia_kg_m2 was written. Each key's location goes to (*where)[prefix.key]. The joint's
//! `controller:` (p, pd, pid) defaults to default_controller (an arm's own `controller:`); a
//! controller gain the controller does not have (Kd with p, Ki with p or pd) is refused.
model::JointParams read_joint(MapReader& r, const std::string& default_name, bool in_arm, bool* link_inertia_given,
                              std::map<std::string, std::string>* where,
                              model::ControllerKind default_controller = model::ControllerKind::P);
//! The map's `controller:` key (p, pd, pid), fallback when absent.
model::ControllerKind read_controller(MapReader& r, model::ControllerKind fallback);

}  // namespace jointdyn::io

namespace jointdyn::io {

//! Reads the drive keys of one joint map (model::drive_fields(); all optional, absent = NaN) and
//! marks them known, so a misspelt one gets "did you mean". A given value that is not a finite
//! number > 0 is an InputError at its line. Plausibility notes (model::drive_plausibility_warnings)
//! go to *warnings as "file:line: 'PREFIX.key' = ...", when warnings is not null.
model::DriveLimits read_drive(MapReader& r, const model::JointParams& motor, std::vector<std::string>* warnings);

}  // namespace jointdyn::io

namespace jointdyn::io {

//! The config's `analysis:` section (absent = the defaults: a continuous loop, the paper's peak,
//! GM >= 6 dB, PM >= 45 deg), every key recorded in *src; an unknown key is an InputError.
AnalysisSettings read_analysis(const YAML::Node& root, const std::string& file, ConfigSources* src);

}  // namespace jointdyn::io
