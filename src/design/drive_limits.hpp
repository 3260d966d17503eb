// jointdyn/design/drive_limits.hpp: the gear ratios a joint's drive can execute a task with
// (issue 22 item 5; Pasch & Seering 1984, Giberti et al. 2010: the usable range of ratios from
// the motor and the task). Ideal tracking: the joint follows the task exactly, and at gear ratio n
//   motor current   i(t) = (tau(t) / n + n (Jm q''(t) + Bm q'(t)) + Tc sgn q'(t)) / Kt
//   voltage         V(t) = R i + L di/dt + n Ke q'(t)
//   motor speed     w(t) = n |q'(t)|
//   holding         i_h  = tau_hold / (n Kt)
// tau(t) is the link-side torque the task asks of the joint (the arm's inverse dynamics
// M(q) q'' + C(q, q') q' + g(q) along it, task_link_torques() below; the rotor's n^2 Jm q'' and
// friction are the n (Jm q'' + Bm q') and Tc terms, motor side); di/dt by central differences of
// the samples (one-sided at the ends), Coulomb's sign steps left out of it (an ideal current step).
// Limits, each checked only when its rating is given (model::DriveLimits):
//   peak current    max |i|               <= peak_current_A
//   rms current     sqrt(1/T int i^2 dt)  <= continuous_current_A   (trapezoidal rule over the samples)
//   voltage         max |V|               <= (1 - headroom) supply_voltage_V  (headroom kept for the loop)
//   motor speed     max w                 <= max_motor_speed_rad_s
//   holding         i_h                   <= continuous_current_A   (tau_hold: the worst gravity torque)
// Search: n on a log grid over [n_lo, n_hi], the feasible runs refined at both ends by bisection
// to rel 1e-12; the widest feasible run (in log n) is the interval, and at each end the limit
// that becomes violated past it binds. None feasible: the n that minimises the largest relative
// excess max_j (value_j / allowed_j - 1), the excess of every limit there, and each limit's own
// range, so the conflicting pair can be named. Pure math: no files, no stdout.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "analysis/reference.hpp"
#include "model/drive.hpp"
#include "model/joint.hpp"
#include "model/rigid_body.hpp"

namespace jointdyn::design {

//! The motor of one joint, motor side, SI.
struct DriveMotor {
  double R_ohm = 1.0, L_H = 0.0, Kt_Nm_per_A = 0.1, Ke_V_s_per_rad = 0.1;
  double Jm_kg_m2 = 0.0;         //!< rotor (+ gear) inertia
  double Bm_Nms_per_rad = 0.0;   //!< motor viscous friction
  double Tc_Nm = 0.0;            //!< motor-side Coulomb friction
};
//! The motor terms of a joint's data (Jm, Bm, R, L, Kt, Ke); Tc = the link-side Coulomb Fc / n.
DriveMotor drive_motor(const model::JointParams& joint, double coulomb_link_Nm = 0.0);

//! The task as one joint's link sees it: samples at increasing t_s (>= 2).
struct JointTask {
  std::vector<double> t_s;
  std::vector<double> qd_rad_s, qdd_rad_s2;  //!< link speed and acceleration
  std::vector<double> tau_Nm;                //!< link-side torque of the task (inverse dynamics)
  double holding_torque_Nm = 0.0;            //!< |g| the joint must hold (the worst pose's)
};

struct GearSearchOptions {
  double voltage_headroom = 0.1;  //!< fraction of the supply kept for the loop, [0, 1)
  double n_lo = 1e-2, n_hi = 1e5;  //!< search range of n
  int points_per_decade = 100;
  bool IsValid(std::string* error) const;
};

//! What the task asks of the drive at one gear ratio.
struct TaskDemand {
  double gear_ratio = 0.0;
  double peak_current_A = 0.0, rms_current_A = 0.0, peak_voltage_V = 0.0, peak_motor_speed_rad_s = 0.0;
  double holding_current_A = 0.0;
};
TaskDemand task_demand(const DriveMotor& motor, const JointTask& task, double gear_ratio);

//! The limits by name: "peak_current", "rms_current", "voltage", "motor_speed", "holding_current".
const std::vector<std::string>& drive_limit_names();

//! One limit at one n: the task's value, what the rating allows, the relative excess value/allowed - 1.
struct LimitCheck {
  std::string limit;
  double value = 0.0, allowed = 0.0, excess = 0.0;
};
//! One limit alone: the n it allows within the search range ([lo, hi]; both NaN: none; lo = n_lo
//! or hi = n_hi: open at that end within the search).
struct LimitRange {
  std::string limit;
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = std::numeric_limits<double>::quiet_NaN();
  double best_excess = 0.0;  //!< min over the search of its excess (> 0: no ratio meets it alone)
};

struct GearInterval {
  bool feasible = false;
  bool checked = false;  //!< at least one limit was given (else the interval is the whole search range)
  double n_min = std::numeric_limits<double>::quiet_NaN(), n_max = std::numeric_limits<double>::quiet_NaN();
  std::string binding_min, binding_max;  //!< the limit past each end; "search range" when open there
  int runs = 0;                          //!< feasible runs found (> 1: the interval is the widest)
  double closest_n = std::numeric_limits<double>::quiet_NaN();  //!< none feasible: the least-violating n
  std::vector<LimitCheck> at_closest;    //!< every checked limit at closest_n (none feasible)
  std::vector<LimitRange> alone;         //!< every checked limit's own range
  std::string message;                   //!< one line: the interval, or the limits that conflict and by how much
};
//! Preconditions: options.IsValid(), task.t_s increasing with >= 2 samples, vectors of one size.
GearInterval gear_interval(const DriveMotor& motor, const model::DriveLimits& limits, const JointTask& task,
                           const GearSearchOptions& options = {});

//! Per joint the task of `reference` sampled every dt_s over [0, duration_s] on the arm (ideal
//! tracking): tau = M(q) q'' + C(q, q') q' + (gravity ? g(q) : 0) at the reference; holding
//! torque = the given |g| per joint (holding_Nm[j]; empty: max |g| along the task).
std::vector<JointTask> task_link_torques(const model::RigidBodyDynamics& arm, const analysis::ArmReference& reference,
                                         double duration_s, double dt_s, bool gravity,
                                         const std::vector<double>& holding_Nm = {});

}  // namespace jointdyn::design
