// jointdyn/pipeline/design_task_run.hpp: "certified means buildable" (issue 22 item 6): a design
// of a rigid-body arm's joints simulated on the task with the amplifiers' limits, by the same code
// as `arm --simulate` (pipeline/arm_simulation.hpp), and judged: inside every rating (no rms
// current over continuous_current_A, no motor speed over max_motor_speed_rad_s; the supply and
// the peak current are enforced by the amplifier, so what shows is its saturation) and tracking
// within a tolerance (the end error, at the end of the run, <= tolerance % of the move; a joint
// the task holds still: within the tolerance of the task's largest move).
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "io/config/arm_config.hpp"
#include "pipeline/design_joints.hpp"
#include "pipeline/drive_design.hpp"
#include "io/writers/output.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/arm_task.hpp"

namespace jointdyn::pipeline {

struct DesignTaskRequest {
  ArmTaskRequest task;               //!< the design's --move / --trajectory (from q = 0 unless q0_rad)
  double sample_rate_hz = 0.0;       //!< the design's loop rate (analysis.sample_rate_hz / --rate); 0 = continuous
  double tracking_tolerance_pct = 1.0;  //!< --tracking-tolerance [% of the move], > 0
  double settle_fraction = 0.5;      //!< the run lasts the task's length times (1 + this)
  std::string feedforward = "none";  //!< the run's feed-forward (analysis::Feedforward's words)
};

struct DesignTaskRun {
  ArmSimulateResult run;
  std::vector<io::Json> joints;     //!< per designed joint: its "simulated" block
  std::vector<bool> passed;         //!< per designed joint: inside every rating and tracking
  std::vector<std::string> verdicts;  //!< per designed joint, a few words: "inside every rating, tracking within 1 %"
  std::vector<std::string> errors;  //!< "joint joint2: end error 1.48 % of the move > 1 %", a rating's warning
};

//! designed: (index of the joint in the arm, its designed data: gear ratio, Kp, damping; link
//! inertia is the arm's). InputError for a bad task or tolerance.
DesignTaskRun simulate_design_task(const io::ArmConfig& cfg, const DesignTaskRequest& request,
                                   const std::vector<std::pair<size_t, model::JointParams>>& designed);

struct DesignDriveCertificate {
  bool certified = false;           //!< every designed joint certified
  std::vector<std::string> errors;  //!< why not, one line each (the drive check's, then the run's)
  ArmSimulateResult run;            //!< the task's run at the design (for the speed-torque figure)
};
//! `design CONFIG --move ...` on a rigid-body arm: design_drive_check() at each joint's designed n
//! and simulate_design_task() at its designed data; (*joints)[i] (the design's JSON of run.joints[i])
//! gets "drive" (with "simulated") and "certified" (margins ok, n inside its range, the run
//! inside every rating and tracking within tracking_tolerance_pct); *text one line per joint.
DesignDriveCertificate design_drive_certificate(const io::ArmConfig& cfg, const DriveDesignRequest& drive,
                                                double tracking_tolerance_pct, double sample_rate_hz,
                                                const DesignRun& run, io::Json* joints, std::string* text);

}  // namespace jointdyn::pipeline
