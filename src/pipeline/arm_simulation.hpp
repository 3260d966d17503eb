// jointdyn/pipeline/arm_simulation.hpp: `jointdyn arm CONFIG --simulate` (issue 12 item 4): the
// coupled arm under its position loops beside the independent-joint prediction of the same steps
// (analysis/arm_simulation.hpp states both models), per-joint step figures, and the run's JSON,
// text and CSV (its plot: pipeline/figures.hpp). Works on any model::RigidBodyDynamics (the KDL
// arm, or a closed form in tests); writes nothing itself (the command stages the files in an io::OutputSet).
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "analysis/arm_simulation.hpp"
#include "core/display_units.hpp"
#include "io/config/arm_config.hpp"
#include "io/writers/output.hpp"
#include "pipeline/arm_held.hpp"

namespace jointdyn::pipeline {

//! What to simulate. Fields mirror the flags (named in the InputErrors).
struct ArmSimulateRequest {
  std::vector<std::string> steps;  //!< --step JOINT=RAD (repeatable): reference step of that joint [rad]
  std::vector<double> q0_rad;      //!< --q: start configuration [rad], one per joint; empty = all 0
  double duration_s = 1.0;         //!< --duration [s], > 0
  bool gravity = true;             //!< --gravity on|off
  //! --sample-rate [Hz]: held-voltage loop; 0 = continuous; NaN (not given) = the arm config's
  //! analysis.sample_rate_hz (simulate_arm(cfg, ...)), else continuous.
  double sample_rate_hz = std::numeric_limits<double>::quiet_NaN();
  double dt_s = std::numeric_limits<double>::quiet_NaN();  //!< --dt: record interval of a continuous loop [s]; NaN: 1e-3
  std::vector<std::string> loop_gains;  //!< --loop-gain [JOINT=]V_PER_RAD: Kp of all joints or one
  std::vector<std::string> moves;  //!< --move JOINT=DELTA_RAD:DURATION_S (repeatable): a rest-to-rest move from t = 0
  std::string profile;             //!< --profile minimum-jerk|trapezoid ("" = minimum-jerk)
  std::string trajectory;          //!< --trajectory FILE.csv (time_s, <joint>_position_rad)
  std::string controller;   //!< --controller p|pd|pid: every joint's; "" = each joint's controller key
  //! --feedforward none|gravity|gravity+task (analysis::Feedforward); "" = the arm config's
  //! arm.feedforward (simulate_arm(cfg, ...)), else none.
  std::string feedforward;
};

//! Per joint: step figures of both runs and how far apart they are.
struct ArmJointSummary {
  std::string name;
  double q0_rad = 0.0, q_ref_rad = 0.0;
  analysis::StepFigures coupled, independent;  //!< max_error_rad: against the reference at each instant
  double coupling_torque_ratio_max = 0.0;  //!< analysis::coupling_torque_ratio_max
  double prediction_error_rad = 0.0;       //!< max_t |q_independent(t) - q_coupled(t)|
  analysis::TrackingFigures tracking;      //!< the coupled run against its reference at each instant
  analysis::DriveFigures drive;            //!< what the coupled run asked of the drive
};

struct ArmSimulateResult {
  analysis::ArmSimulationOptions options;
  std::vector<analysis::JointServo> drives;  //!< as simulated (loop gains applied)
  analysis::ArmReference reference;          //!< the task (steps, moves or a trajectory)
  analysis::ArmTrajectory coupled, independent;
  std::vector<ArmJointSummary> joints;
  bool ok() const { return coupled.status == analysis::OdeStatus::Ok; }
  std::string message;  //!< why the coupled run stopped early ("" when ok)
  //! Plausibility notes, never errors: from simulate_arm(cfg, ...) first the config's (a link
  //! inertia that is not a physical body, io::ArmConfig::warnings) and a --q outside a range, then
  //! a joint whose coupled trajectory leaves its limits (the simulation has no end stops, so what
  //! follows that moment is not the real arm's); then the drive's: per joint a rating the run
  //! exceeds (rms current over continuous_current_A, motor speed over max_motor_speed_rad_s, with
  //! the time) and the amplifier limiting the loop (supply or peak current, from when).
  std::vector<std::string> warnings;
  //! simulate_arm(cfg, ...): the joints without motor data, locked at their angle (they are fixed
  //! joints of the simulated arm, so they do not move at all), with the torque that holds them at
  //! the start and its max over the run (pipeline/arm_held.hpp).
  std::vector<HeldJoint> held;
};

//! Simulate. InputError ("--step elbow=0.5: unknown joint 'elbow'; the arm's joints: ...") for an
//! unknown joint, a malformed or repeated step or gain, a --q of the wrong length, a duration
//! <= 0, bad motor data (validate_servos). drives[j] belongs to joint j of arm, named drives[j].motor.name.
ArmSimulateResult simulate_arm(const model::RigidBodyDynamics& arm, std::vector<analysis::JointServo> drives,
                               const ArmSimulateRequest& request);

//! The arm of a config (io::load_arm_config): its KDL dynamics (model::ArmDynamics) and its
//! joints' motor data, Coulomb friction 0 and loop gain 1 V/rad (the paper's unity feedback)
//! unless --loop-gain says otherwise. An out-of-range start (--q) is the caller's warning to give;
//! a trajectory that leaves the config's joint limits is in warnings. A --step, --move or
//! --loop-gain naming a held joint (no motor data) is an InputError; held is filled in.
ArmSimulateResult simulate_arm(const io::ArmConfig& cfg, const ArmSimulateRequest& request);

//! {"units": "SI", "warnings": [...], "duration_s", "sample_rate_hz", "gravity", "integrator": {...}, "joints":
//! [{"name", "q0_rad", "q_ref_rad", "coupled": {"max_error_rad", "overshoot_pct", "settling_s", "settled"},
//! "independent": {...}, "coupling_torque_ratio_max", "prediction_error_rad",
//! "reference": {"profile" (step, minimum-jerk, trapezoid, table; still: no reference of its own, the
//! loop keeps the joint at q0), "move_rad" (end - start), "size_rad" (what the % are of: |move|, a
//! table's peak-to-peak range), "duration_s"}, "tracking": {"max_error_rad", "end_error_rad",
//! "max_error_pct", "end_error_pct"}, "drive": {"limits": {supply_voltage_V, peak_current_A,
//! continuous_current_A, max_motor_speed_rad_s: number or null}, "unchecked": [keys not given],
//! "exceeded": [keys of the ratings the run passed], "peak_voltage_V", "peak_command_V",
//! "peak_current_A", "rms_current_A", "peak_motor_speed_rad_s", "saturated_fraction"}}]}. "settled": false
//! with "settling_s": null when the step had not settled by the end of the run; both null for a
//! joint not stepped; "settled" null in the coupled run when it stopped early (unknown).
//! "max_error_rad" (coupled, independent) is against the reference at each instant (a move's or a
//! trajectory's, not where it ends); overshoot and settling are against the final reference.
io::Json arm_simulation_json(const ArmSimulateResult& r);

//! The per-joint tables for a terminal: the step figures, then (moves and trajectories) the
//! tracking, then the drive; speeds and currents in `units` (--units rpm, mA).
std::string arm_simulation_text(const ArmSimulateResult& r, const units::DisplayUnits& units = units::DisplayUnits());

//! time_s, then per joint <name>_position_rad, <name>_velocity_rad_s, <name>_current_A,
//! <name>_voltage_V (the coupled run, applied), then per joint <name>_independent_position_rad,
//! then per joint <name>_reference_rad and <name>_command_V (before the amplifier).
std::string arm_simulation_csv(const ArmSimulateResult& r);

}  // namespace jointdyn::pipeline
