// jointdyn/pipeline/arm_task.hpp: the task of an arm run from its flags (issue 22 item 3): steps
// (--step JOINT=RAD), rest-to-rest moves (--move JOINT=DELTA_RAD:DURATION_S, --profile
// minimum-jerk|trapezoid) or a trajectory file (--trajectory FILE.csv: time_s and
// <joint>_position_rad columns), from the start --q, as an analysis::ArmReference. Used by
// `arm --simulate` and by the drive check of a design (pipeline/drive_design.hpp).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "analysis/reference.hpp"

namespace jointdyn::io {
struct ArmConfig;
}

namespace jointdyn::pipeline {

//! The flags that make a task. Fields mirror the flags (named in the InputErrors).
struct ArmTaskRequest {
  std::vector<std::string> steps;  //!< --step JOINT=RAD (repeatable)
  std::vector<std::string> moves;  //!< --move JOINT=DELTA_RAD:DURATION_S (repeatable), all starting at t = 0
  std::string profile;             //!< --profile minimum-jerk|trapezoid: the moves' shape; "" = minimum-jerk
  std::string trajectory;          //!< --trajectory FILE.csv; "" = none
  std::vector<double> q0_rad;      //!< --q: start [rad], one per joint; empty = 0 (or a trajectory's first row)
};

struct ArmTask {
  Eigen::VectorXd q0_rad;             //!< the start
  analysis::ArmReference reference;   //!< one profile per joint (a joint not moved: a step of 0)
  double duration_s = 0.0;            //!< the longest move's T (0 for steps only)
  std::vector<std::string> warnings;  //!< a trajectory that does not start at --q
};

//! The task for the joints `names` (base to tip). InputError naming the flag for: a --q of the wrong
//! length, an unknown joint (with the joint list and "did you mean"), a malformed or repeated
//! step/move, a joint both stepped and moved, a duration <= 0, an unknown --profile, a trajectory
//! with steps or moves; for the file: no time_s or joint column, a time not increasing or < 0,
//! fewer than 2 rows (file:line), a column other than time_s, <joint>_position_rad and excite's
//! <joint>_velocity_rad_s / <joint>_acceleration_rad_s2 (file:1 with "did you mean"). Joints a
//! trajectory does not name are held at --q.
ArmTask arm_task(const std::vector<std::string>& names, const ArmTaskRequest& request);

//! The index of joint `name` in a "--flag NAME=VALUE" argument `arg`, or an InputError naming
//! the argument, the known joints and the closest one.
size_t joint_index_in(const std::vector<std::string>& names, const std::string& name, const std::string& arg);

//! The task's warnings about the joint ranges, one per moving joint of cfg with a range (not
//! continuous) whose reference leaves it: "joint 'joint2': the reference q_ref = 5 rad is outside its
//! range [-1.92, 1.92] rad" (the end of the move), or for a trajectory that leaves and comes back,
//! "... the reference reaches q = 2.1 rad at t = 0.5 s, outside its range ...". The one check of
//! `arm --simulate`, `arm --gear-range` and `design` with a task. reference.dof() joints, base to tip.
std::vector<std::string> reference_out_of_range(const io::ArmConfig& cfg, const analysis::ArmReference& reference);
//! reference_out_of_range of the task `request` makes for cfg's motorised joints.
std::vector<std::string> task_out_of_range(const io::ArmConfig& cfg, const ArmTaskRequest& request);

//! The move profiles --profile accepts: "minimum-jerk, trapezoid".
const std::vector<std::string>& move_profile_names();

}  // namespace jointdyn::pipeline
