// jointdyn/pipeline/drive_design.hpp: the gear ratios each joint's drive can execute a task with
// (issue 22 item 5): the task from --q / --move / --trajectory (pipeline/arm_task.hpp), the arm's
// inverse dynamics along it (ideal tracking), the holding torque at the workspace's worst gravity
// pose, and design::gear_interval() per joint (design/drive_limits.hpp states the limits). A
// front end (design, arm) calls drive_gear_intervals() and prints drive_design_json/_text.
#pragma once
#include <string>
#include <vector>

#include "core/display_units.hpp"
#include "design/drive_limits.hpp"
#include "io/config/arm_config.hpp"
#include "io/writers/output.hpp"
#include "pipeline/arm_task.hpp"

namespace jointdyn::pipeline {

struct DriveDesignRequest {
  ArmTaskRequest task;            //!< the task; steps are refused (a step has no finite current)
  double dt_s = 1e-3;             //!< task sampling [s], > 0
  double duration_s = 0.0;        //!< over [0, duration]; 0 = the task's own length
  bool gravity = true;            //!< g(q) in the task's torques (and the holding check)
  //! "workspace" (default): hold the worst |g_i| over the joint limits (analysis::arm_workspace);
  //! "task": the worst along the task only.
  std::string holding = "workspace";
  design::GearSearchOptions search;  //!< voltage_headroom (--voltage-headroom), n search range
  //! The gear ratio per joint the task's demand is reported at (a design's n); empty = the config's.
  std::vector<double> gear_ratios;
  //! The feed-forward of the design's simulated task run (design --feedforward none|gravity|gravity+task);
  //! the gear range itself assumes ideal tracking. Empty: the arm config's arm.feedforward (else none).
  std::string feedforward;
};

struct JointDriveDesign {
  std::string name;
  model::DriveLimits limits;
  design::GearInterval interval;
  double config_gear_ratio = 0.0;  //!< n the demand is at: the config's, or DriveDesignRequest::gear_ratios
  design::TaskDemand at_config;    //!< the task's demand at that n
  double holding_torque_Nm = 0.0;
};

struct DriveDesignResult {
  std::vector<JointDriveDesign> joints;
  double duration_s = 0.0, dt_s = 0.0;
  std::string holding;
  double voltage_headroom = 0.1;
  bool feasible() const;  //!< every joint has an interval
  std::vector<std::string> warnings;
};

//! InputError for a bad task (arm_task()), steps, a dt or duration <= 0, an unknown holding mode,
//! a search option out of range (--voltage-headroom).
DriveDesignResult drive_gear_intervals(const io::ArmConfig& cfg, const DriveDesignRequest& request);

//! {"voltage_headroom", "holding", "duration_s", "feasible", "joints": [{"name", "limits": {...},
//! "unchecked": [...], "feasible", "gear_ratio_min", "gear_ratio_max", "binding_min", "binding_max",
//! "message", "closest_gear_ratio", "violations": [{"limit", "value", "allowed", "excess"}],
//! "gear_ratio": n of the config, "peak_current_A", "rms_current_A", "peak_voltage_V",
//! "peak_motor_speed_rad_s", "holding_current_A" (the task at that n), "holding_torque_Nm"}]}
io::Json drive_design_json(const DriveDesignResult& r);
//! One joint's block for a design's JSON (issue 22 item 5): {"gear_ratio_min", "gear_ratio_max",
//! "binding_min", "binding_max" (null when none), "voltage_headroom", "gear_ratio", "inside" (n in
//! the interval), "peak_current_A", "rms_current_A", "peak_voltage_V", "peak_motor_speed_rad_s",
//! "holding_current_A" (the task at that n), "unchecked", "message"}.
io::Json joint_drive_json(const JointDriveDesign& d, double voltage_headroom);
//! The table for a terminal; motor speeds and currents in `units` (--units rpm, mA).
std::string drive_design_text(const DriveDesignResult& r, const units::DisplayUnits& units = units::DisplayUnits());

//! The drive check of a design (issue 22 item 5, `design CONFIG --move ...` on a rigid-body arm):
//! per designed joint its "drive" block (joint_drive_json) at the designed ratio, and an error line
//! for each joint whose ratio lies outside its interval or that has none ("joint joint2: n = 44 is
//! below the drive's range [194.9, 369.5] (holding_current sets the lower end)"; "joint joint2: no
//! gear ratio meets every limit: ...").
struct DesignDriveCheck {
  std::vector<io::Json> drive;      //!< one per entry of `designed`
  std::vector<std::string> errors;  //!< empty: every designed ratio is inside its interval
  bool ok() const { return errors.empty(); }
};
//! designed: (index of the joint in the arm, designed gear ratio) per designed joint.
//! InputError as drive_gear_intervals() (its gear_ratios are replaced by the designed ones).
DesignDriveCheck design_drive_check(const io::ArmConfig& cfg, DriveDesignRequest request,
                                    const std::vector<std::pair<size_t, double>>& designed);

}  // namespace jointdyn::pipeline
