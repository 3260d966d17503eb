// jointdyn/pipeline/arm_json.hpp: what `jointdyn arm --format json` prints in each mode, with the
// arm's motorised and held joints (pipeline/arm_held.hpp): the one builder the CLI and Python call.
#pragma once
#include <vector>

#include "io/config/arm_config.hpp"
#include "io/writers/output.hpp"
#include "pipeline/arm.hpp"
#include "pipeline/arm_held.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/drive_design.hpp"

namespace jointdyn::pipeline {

//! Each arm mode's JSON with its motorised and held joints, as `jointdyn arm --format json` prints
//! it and Python's arm() returns it: the state at q, the workspace, a simulation, the gear range.
io::Json state_json_with_held(const io::ArmConfig& cfg, const ArmState& s);
io::Json workspace_json_with_held(const io::ArmConfig& cfg, const WorkspaceRun& run);
io::Json simulation_json_with_held(const io::ArmConfig& cfg, const ArmSimulateResult& r);
io::Json gear_range_json_with_held(const io::ArmConfig& cfg, const DriveDesignResult& r, const std::vector<double>& q);

}  // namespace jointdyn::pipeline
