// jointdyn/analysis/arm_simulation.hpp: the coupled arm under its joints' position loops, and
// beside it the independent-joint prediction of the same steps (issue 12 item 4).
//
// Coupled model, link side, SI (n = gear ratio, lump() = model/joint.hpp eq. 19-20):
//   (M(q) + D) q'' = n Kt i - n B q' - tau_c(q') - C(q,q')q' - g(q)
//   L i' = V - R i - Kb q'               (Kb = n Ke, lump()'s back-EMF term)
//   D = diag(n lump(motor).J) = diag(n^2 Jm + Jl): the rotor (n^2 Jm) on the diagonal, plus any
//       link inertia the motor data carries beyond the arm's links; n B = n^2 Bm + Bl likewise.
//   tau_c = Fc tanh(q' / w_c): Coulomb friction [N m, link side], smoothed over w_c [rad/s]
//       (JointServo::coulomb_smoothing_rad_s, default 0.01). Why smooth and not a sign held per
//       period: a held sign cannot hold a joint still. At rest under a torque below Fc the sign
//       flips every period and the mean friction is about zero, so the joint creeps as if there
//       were none (a true stick phase needs a constrained solve of the coupled arm). tanh keeps
//       the right-hand side smooth for the error-controlled dopri5, does not depend on the loop
//       rate, and sticks to within a creep of w_c atanh(|tau| / Fc). Its cost: stiffness, time
//       constant J w_c / Fc (J the joint's link-side inertia); dopri5 shortens its steps there.
//   V_c: each joint's position controller (model::ControllerKind, analysis/loop_spec.hpp's C(s)),
//       control_voltage(): V_c = Kp e + Ki I - Kd r + V_ff, e = q_ref(t) - q, I = integral of e, r
//       the measured rate q' through the derivative filter 1/(Tf s + 1) (derivative on the
//       measurement: the same loop C(s) G(s), no kick at a reference step), V_ff the feed-forward
//       below. The P controller is the paper's V_c = Kp (q_ref - q) (Kp = 1 V/rad by default).
//       sample_rate_hz > 0: V_c is computed from q(t_k), q_ref(t_k) and held over the period (one
//       integration per period, so the held command is exact), I and r by backward Euler as
//       loop_spec.hpp's C(z): I_k = I_(k-1) + dt e_k, r_k = (Tf r_(k-1) + q_k - q_(k-1)) / (Tf + dt);
//       0: continuous V_c(t), I and r integrated with the arm (two more states per joint, only
//       when a joint has them: x = [q, q', i] or [q, q', i, I, r]).
//   Anti-windup (ArmSimulationOptions::anti_windup, on by default): conditional integration. I
//       stops integrating while the amplifier limits (applied V != V_c, the supply clamp or the
//       current limiter) and e has the sign that would drive V_c further into the limit; it
//       integrates again as soon as e turns or the amplifier releases. Sampled: judged at t_k
//       with I_(k-1) (V_c of the unchanged integral against applied_voltage() at i(t_k), q'(t_k));
//       if limited that way, I_k = I_(k-1). Continuous: I' = 0 under the same test at every t.
//       Off: I integrates e also while the amplifier limits (the windup of a saturated step).
//   V_ff (ArmSimulationOptions::feedforward): gravity: the voltage that holds g(q_ref(t)) at rest,
//       R g_j(q_ref) / (n Kt) (0 when the run has no gravity); gravity+task adds the reference's
//       velocity and acceleration through the joint's model,
//       R ((M_jj(q_ref) + D_j) q''_ref + n B q'_ref) / (n Kt) + Kb q'_ref (zero for a step; a
//       motion profile gives them).
//   The amplifier (JointServo::drive, issue 22 item 2) between V_c and the motor: the applied
//       voltage is V_c clamped to +-supply, then an ideal current limiter: at |i| >= peak with V
//       pushing |i| further, V is the one that keeps di/dt = 0 (V = R i + Kb q', itself kept
//       within +-supply): applied_voltage() below. The torque uses i clamped to +-peak, and the
//       state's i is projected onto [-peak, peak] at every record instant, so an integrator step
//       that crosses the limit (dopri5 sees a kink there) leaves no trace in torque or record.
//       A limit not given (NaN) is not applied.
//   References (analysis/reference.hpp): steps, rest-to-rest moves or a table, all from t = 0,
//   from the start q0, q'0 (default at rest), with no current.
//
// Independent prediction: joint i alone, the linear third-order model of model/state_space.hpp
// at J = lump(motor).J + M_ii(q0)/n (the arm's link inertia at the start, reflected as eq. 19
// does), no coupling, no gravity, no Coulomb friction (the linear model has none), under the
// same loop: exact (matrix exponential) at the same instants (a moving reference held over each
// record interval when the loop is continuous), without the amplifier's limits (it is linear) and
// without any feed-forward (no gravity to hold; the task terms are not added either, so under
// Feedforward::GravityTask on a move it shows the feedback loop alone).
#pragma once
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "analysis/ode_integrator.hpp"
#include "analysis/reference.hpp"
#include "model/drive.hpp"
#include "model/joint.hpp"
#include "model/rigid_body.hpp"

namespace jointdyn::analysis {

//! One joint's drive: the motor data plus what the coupled simulation adds.
struct JointServo {
  model::JointParams motor;          //!< motor, gear, electrical data (link_inertia: extra beyond the arm's links)
  double coulomb_friction_Nm = 0.0;  //!< Fc [N m], link side, >= 0
  double coulomb_smoothing_rad_s = 0.01;  //!< w_c [rad/s] of Fc tanh(q' / w_c), > 0
  double loop_gain_V_per_rad = 1.0;  //!< Kp [V/rad] of V = Kp (q_ref - q)
  model::DriveLimits drive;          //!< the amplifier's supply and peak current (NaN: unlimited), the ratings
};

//! The amplifier: the voltage applied for a commanded V_command at current i and link speed qd,
//! V_command clamped to +-supply_voltage_V, then, at i >= peak_current_A with the voltage raising
//! i (V > R i + Kb qd), V = max(R i + Kb qd, -supply) (di/dt = 0 unless the supply cannot hold it,
//! when di/dt < 0); mirrored at i <= -peak. Kb = the back-EMF term on the link speed (lump().Kb).
double applied_voltage(double V_command, double i_A, double qd_rad_s, double R_ohm, double Kb_V_s_per_rad,
                       const model::DriveLimits& limits);

//! Feed-forward added to each joint's controller voltage (the header's V_ff).
enum class Feedforward { None, Gravity, GravityTask };
//! "none", "gravity", "gravity+task" and the inverse (false when unknown).
const char* to_string(Feedforward f);
bool parse_feedforward(const std::string& word, Feedforward* out);
const std::vector<std::string>& feedforward_names();

//! What a joint's controller acts on at one instant (the header's V law).
struct ControlTerms {
  double error_rad = 0.0;       //!< e = q_ref - q [rad]
  double integral_rad_s = 0.0;  //!< I = integral of e [rad s] (used by PID)
  double rate_rad_s = 0.0;      //!< r = the filtered measured rate [rad/s] (used by PD, PID)
  double feedforward_V = 0.0;   //!< V_ff [V]
};
//! The controller's voltage V = Kp e + Ki I - Kd r + V_ff [V] for the drive's controller (the terms
//! it has: model::field_applies), before any amplifier limit.
double control_voltage(const JointServo& drive, const ControlTerms& t);
//! V_ff [V] that produces the link-side torque tau_Nm at rest and the back-EMF of qd_ref:
//! R tau / (n Kt) + Kb qd_ref.
double feedforward_voltage(const model::JointParams& motor, double tau_Nm, double qd_ref_rad_s);

struct ArmSimulationOptions {
  double duration_s = 1.0;      //!< simulated time [s]
  double sample_rate_hz = 0.0;  //!< position-loop rate [Hz]; 0 = continuous loop
  double output_dt_s = 1e-3;    //!< record interval [s] when continuous (sampled: the period)
  bool gravity = true;          //!< include g(q)
  bool open_circuit = false;    //!< motor leads open: i = 0 throughout, no motor torque (the unpowered arm)
  Feedforward feedforward = Feedforward::None;  //!< V_ff of every joint (the header's)
  bool anti_windup = true;      //!< PID: conditional integration while the amplifier limits (the header's)
  //! Sampled loop: dopri5 follows the state less the held period's electrical fast modes
  //! (analysis/arm_simulation_modes.hpp: an exact change of variables, the transient of each new
  //! voltage taken in closed form); false: dopri5 on the state itself (the reference, several
  //! times the steps: it resolves every L/R transient).
  bool electrical_modes = true;
  OdeOptions ode;               //!< dopri5 tolerances
  bool IsValid(std::string* error) const;
  //! The record interval [s]: 1 / sample_rate_hz, or output_dt_s when continuous.
  double interval_s() const { return sample_rate_hz > 0.0 ? 1.0 / sample_rate_hz : output_dt_s; }
};

//! The start of a run: q0 [rad], q'0 [rad/s] (empty = 0).
struct ArmStart {
  Eigen::VectorXd q_rad;
  Eigen::VectorXd qd_rad_s;
};

//! A run at the instants t_s[k] = k * interval; row k of each matrix is that instant, column j joint j.
struct ArmTrajectory {
  std::vector<double> t_s;
  Eigen::MatrixXd q_rad, qd_rad_s, i_A, V_V;
  //! The reference at each instant, and the loop's commanded voltage before the amplifier (V_V is
  //! the applied one; they differ where the amplifier limits).
  Eigen::MatrixXd q_ref_rad, V_command_V;
  //! Coupled runs only: the link acceleration and the torque joint j's own model does not have,
  //! sum_{k != j} M_jk q''_k + (C q')_j + g_j [N m] (gravity only when on).
  Eigen::MatrixXd qdd_rad_s2, coupling_Nm;
  //! Coupled runs only: (M_jj(q) + D_j) q''_j [N m], the torque of the joint's own inertia.
  Eigen::MatrixXd own_inertia_Nm;
  OdeStatus status = OdeStatus::Ok;  //!< not Ok: the rows stop where the integration stopped
  long steps = 0;                    //!< accepted dopri5 steps (coupled)
  long rejected = 0;                 //!< rejected dopri5 steps (coupled)
  size_t samples() const { return t_s.size(); }
};

//! The coupled simulation. drives.size() == arm.dof() == start.q_rad.size() == reference.dof() (asserted);
//! options.IsValid() and drives valid (validate_servos()) are preconditions.
ArmTrajectory simulate_coupled(const model::RigidBodyDynamics& arm, const std::vector<JointServo>& drives,
                               const ArmStart& start, const ArmReference& reference,
                               const ArmSimulationOptions& options);
//! Steps to q_ref_rad at t = 0 (step_reference(start.q_rad, q_ref_rad)).
ArmTrajectory simulate_coupled(const model::RigidBodyDynamics& arm, const std::vector<JointServo>& drives,
                               const ArmStart& start, const Eigen::VectorXd& q_ref_rad,
                               const ArmSimulationOptions& options);

//! The independent-joint prediction at the same instants (the coupled-only matrices stay empty).
ArmTrajectory predict_independent(const model::RigidBodyDynamics& arm, const std::vector<JointServo>& drives,
                                  const ArmStart& start, const ArmReference& reference,
                                  const ArmSimulationOptions& options);
ArmTrajectory predict_independent(const model::RigidBodyDynamics& arm, const std::vector<JointServo>& drives,
                                  const ArmStart& start, const Eigen::VectorXd& q_ref_rad,
                                  const ArmSimulationOptions& options);

//! Problems with a drive: "joint <name>: <field> = <value>: expected ...", empty when fine
//! (model::validate() of the motor, then Fc >= 0, w_c > 0, Kp finite and each drive limit given > 0).
std::vector<std::string> validate_servos(const std::vector<JointServo>& drives);

//! Step-response figures of one joint (NaN = not defined).
struct StepFigures {
  //! max_t |q_ref - q(t)| [rad]: the step itself for a stepped joint unless it overshoots further;
  //! for a joint held still (q_ref = q0) the largest deflection the rest of the arm causes.
  double max_error_rad = std::numeric_limits<double>::quiet_NaN();
  //! 100 max(0, max_t (q - q_ref) sgn(step)) / |step| [%]; NaN for a zero step.
  double overshoot_pct = std::numeric_limits<double>::quiet_NaN();
  //! 2 % settling time [s]: the first t after which |q - q_ref| <= 0.02 |step| to the end of the
  //! run; inf when the last sample is outside the band; NaN for a zero step.
  double settling_s = std::numeric_limits<double>::quiet_NaN();
};
StepFigures step_figures(const std::vector<double>& t_s, const Eigen::VectorXd& q_rad, double q0_rad, double q_ref_rad);

//! Tracking figures of one joint against its reference at every record instant (NaN = not defined).
struct TrackingFigures {
  double max_error_rad = std::numeric_limits<double>::quiet_NaN();  //!< max_t |q_ref(t) - q(t)|
  double end_error_rad = std::numeric_limits<double>::quiet_NaN();  //!< |q_ref - q| at the last instant
  double move_rad = 0.0;  //!< the move's size, JointProfile::move_size_rad()
  double max_error_pct = std::numeric_limits<double>::quiet_NaN();  //!< 100 max_error / move; NaN for no move
  double end_error_pct = std::numeric_limits<double>::quiet_NaN();  //!< 100 end_error / move; NaN for no move
};
TrackingFigures tracking_figures(const ArmTrajectory& tr, int joint, const JointProfile& profile);

//! What a run asked of joint j's drive, over its record instants (figures at the instants; the
//! rms by the trapezoidal rule over time). Times are NaN when the rating was not passed or not given.
struct DriveFigures {
  double peak_voltage_V = 0.0;          //!< max |V applied|
  double peak_command_V = 0.0;          //!< max |V commanded| (before the amplifier)
  double peak_current_A = 0.0;          //!< max |i|
  double rms_current_A = 0.0;           //!< sqrt(1/T int i^2 dt)
  double peak_motor_speed_rad_s = 0.0;  //!< max n |q'|
  //! Record instants where the amplifier limits (|V applied - V commanded| > 1e-9 (1 + |V_c|)),
  //! over all instants.
  double saturated_fraction = 0.0;
  double first_saturated_s = std::numeric_limits<double>::quiet_NaN();  //!< first such instant
  //! With continuous_current_A = Ic: the instant where int_0^t i^2 dt first passes Ic^2 T (the
  //! run's thermal budget spent; the rms over the run exceeds Ic exactly when this exists).
  double rms_budget_spent_s = std::numeric_limits<double>::quiet_NaN();
  //! With max_motor_speed_rad_s: the first instant n |q'| passes it.
  double speed_exceeded_s = std::numeric_limits<double>::quiet_NaN();
};
DriveFigures drive_figures(const ArmTrajectory& tr, int joint, double gear_ratio, const model::DriveLimits& limits);

//! Coupling torque ratio of joint j: max_t |coupling_Nm(t, j)| / max_t |own_inertia_Nm(t, j)|,
//! the largest torque the independent model leaves out against the largest torque its own
//! inertia takes. A ratio of maxima, not the max of a ratio: q''_j crosses zero during every
//! step, where a pointwise ratio is unbounded. inf when the joint's own inertia torque is 0
//! throughout but coupling is not; NaN when both are 0.
double coupling_torque_ratio_max(const ArmTrajectory& coupled, int joint);

}  // namespace jointdyn::analysis
