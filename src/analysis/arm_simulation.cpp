// jointdyn/analysis/arm_simulation.cpp: the coupled arm (dopri5 through ode_integrator.hpp, one
// integration per record interval) and the independent-joint prediction (exact ZOH, model/state_space.hpp);
// the figures of a run are in arm_simulation_figures.cpp.
#include "analysis/arm_simulation.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cassert>
#include <cmath>

#include "analysis/arm_simulation_modes.hpp"
#include "model/joint_fields.hpp"
#include "model/state_space.hpp"

namespace jointdyn::analysis {
namespace {


// Per-joint constants of the coupled model, link side (the header's equations).
struct LinkSideDrive {
  Eigen::VectorXd D;      //!< n lump().J = n^2 Jm + Jl [kg m^2]
  Eigen::VectorXd Bv;     //!< n lump().B [N m s/rad]
  Eigen::VectorXd nKt;    //!< n Kt [N m/A]
  Eigen::VectorXd Kb;     //!< lump().Kb [V s/rad]
  Eigen::VectorXd R, L;   //!< [ohm], [H]
  Eigen::VectorXd Fc;     //!< [N m]
  Eigen::VectorXd wc;     //!< [rad/s]
  Eigen::VectorXd Kp;     //!< [V/rad]
  std::vector<model::DriveLimits> limits;  //!< the amplifiers
  Eigen::VectorXd i_max;  //!< peak_current_A, inf when not given [A]
  Eigen::VectorXd Tf;     //!< [s], derivative filter (0 = none)
  std::vector<const JointServo*> servo;  //!< each joint's drive, for control_voltage()
  //! A continuous loop needs the controller states I, r (x = [q, q', i, I, r]) when some joint
  //! has an integral or a filtered derivative; otherwise x = [q, q', i] as the P loop always had.
  bool controller_states = false;
};

LinkSideDrive link_side(const std::vector<JointServo>& drives) {
  const int n = static_cast<int>(drives.size());
  LinkSideDrive d;
  for (Eigen::VectorXd* v : {&d.D, &d.Bv, &d.nKt, &d.Kb, &d.R, &d.L, &d.Fc, &d.wc, &d.Kp, &d.Tf}) v->resize(n);
  for (int j = 0; j < n; ++j) {
    const model::Lumped<double> m = model::lump(drives[j].motor);
    const double gear = drives[j].motor.gear_ratio;
    d.D[j] = model::armature_kg_m2(drives[j].motor);  // n lump().J, the one definition
    d.Bv[j] = gear * m.B;
    d.nKt[j] = gear * m.Kt;
    d.Kb[j] = m.Kb;
    d.R[j] = m.R;
    d.L[j] = m.L;
    d.Fc[j] = drives[j].coulomb_friction_Nm;
    d.wc[j] = drives[j].coulomb_smoothing_rad_s;
    d.Kp[j] = drives[j].loop_gain_V_per_rad;
    d.limits.push_back(drives[j].drive);
    const model::JointParams& c = drives[j].motor;
    d.Tf[j] = c.controller == model::ControllerKind::P ? 0.0 : c.derivative_filter_s;
    d.servo.push_back(&drives[j]);
    d.controller_states = d.controller_states || c.controller == model::ControllerKind::PID ||
                          (c.controller == model::ControllerKind::PD && d.Tf[j] > 0.0);
  }
  d.i_max = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  for (int j = 0; j < n; ++j)
    if (model::DriveLimits::given(d.limits[j].peak_current_A)) d.i_max[j] = d.limits[j].peak_current_A;
  return d;
}

// The coupled right-hand side with its work buffers (allocated once: f runs ~10^5 times a run).
class CoupledRhs {
 public:
  CoupledRhs(const model::RigidBodyDynamics& arm, const LinkSideDrive& d, const ArmReference& ref,
             const ArmSimulationOptions& o)
      : arm_(arm), d_(d), ref_(ref), o_(o), n_(arm.dof()), q_(n_), qd_(n_), c_(n_), tau_(n_),
        qdd_(n_), V_(n_), V_cmd_(n_), friction_(n_), i_(n_), M_(n_, n_), llt_(n_), I_(Eigen::VectorXd::Zero(n_)),
        r_(Eigen::VectorXd::Zero(n_)), q_prev_(n_), ff_(Eigen::VectorXd::Zero(n_)), g_ref_(n_), M_ref_(n_, n_),
        ref_constant_(ref.steps_only()) {
    V_.setZero();
    V_cmd_.setZero();
  }

  //! The number of states: 3n, or 5n with the controller states of a continuous loop.
  int states() const { return (o_.sample_rate_hz <= 0.0 && d_.controller_states ? 5 : 3) * n_; }

  //! Hold the commanded voltage (sampled loop) for the interval starting at state x, time t;
  //! k = the period's index.
  void hold(const Eigen::VectorXd& x, int k, double t) {
    if (o_.sample_rate_hz <= 0.0) return;
    reference_at(t);
    const double dt = 1.0 / o_.sample_rate_hz;
    if (k == 0) q_prev_ = x.head(n_);  // at rest before the start: no rate
    for (int j = 0; j < n_; ++j) {
      const double e = q_ref_[j] - x[j];
      r_[j] = (d_.Tf[j] * r_[j] + (x[j] - q_prev_[j])) / (d_.Tf[j] + dt);
      if (winding_up(j, control_voltage(*d_.servo[j], {e, I_[j], r_[j], ff_[j]}), e, x)) {
        V_cmd_[j] = control_voltage(*d_.servo[j], {e, I_[j], r_[j], ff_[j]});  // I_k = I_(k-1)
        continue;
      }
      I_[j] += dt * e;  // backward Euler, loop_spec.hpp's C(z)
      V_cmd_[j] = control_voltage(*d_.servo[j], {e, I_[j], r_[j], ff_[j]});
    }
    q_prev_ = x.head(n_);
  }

  void operator()(const Eigen::VectorXd& x, Eigen::VectorXd& dxdt, double t) {
    if (o_.sample_rate_hz <= 0.0) reference_at(t);
    accelerations(x);
    dxdt.head(n_) = qd_;
    dxdt.segment(n_, n_) = qdd_;
    if (o_.open_circuit) {
      dxdt.segment(2 * n_, n_).setZero();
    } else {
      dxdt.segment(2 * n_, n_) = (V_ - d_.R.cwiseProduct(x.segment(2 * n_, n_)) - d_.Kb.cwiseProduct(qd_)).cwiseQuotient(d_.L);
    }
    if (x.size() > 3 * n_) {  // I' = e; r' = (q' - r)/Tf (r = q' when Tf = 0: no state)
      dxdt.segment(3 * n_, n_) = q_ref_ - q_;
      for (int j = 0; j < n_; ++j) {
        dxdt[4 * n_ + j] = d_.Tf[j] > 0.0 ? (qd_[j] - x[4 * n_ + j]) / d_.Tf[j] : 0.0;
        if (anti_windup(j) && V_[j] != V_cmd_[j] && dxdt[3 * n_ + j] * (V_cmd_[j] - V_[j]) > 0.0) dxdt[3 * n_ + j] = 0.0;
      }
    }
  }

  //! q'' at x (and V when continuous); leaves M_ (links only + D), c_ (C q' + g) for record().
  void accelerations(const Eigen::VectorXd& x) {
    q_ = x.head(n_);
    qd_ = x.segment(n_, n_);
    if (o_.sample_rate_hz <= 0.0) {
      const bool states = x.size() > 3 * n_;
      for (int j = 0; j < n_; ++j) {
        const double rate = states && d_.Tf[j] > 0.0 ? x[4 * n_ + j] : qd_[j];
        V_cmd_[j] = control_voltage(*d_.servo[j], {q_ref_[j] - q_[j], states ? x[3 * n_ + j] : 0.0, rate, ff_[j]});
      }
    }
    const auto i = x.segment(2 * n_, n_);  // the current (x may carry the controller states after it)
    i_ = i.cwiseMax(-d_.i_max).cwiseMin(d_.i_max);  // the limiter's current (see the header)
    for (int j = 0; j < n_; ++j) V_[j] = applied_voltage(V_cmd_[j], i[j], qd_[j], d_.R[j], d_.Kb[j], d_.limits[j]);
    if (o_.gravity) {
      arm_.mass_matrix_and_bias(q_, qd_, M_, c_);  // c_ = C q' + g: one pass (KDL's kinematics once)
    } else {
      arm_.mass_matrix(q_, M_);
      arm_.coriolis(q_, qd_, c_);
    }
    friction_ = d_.Fc.cwiseProduct(qd_.cwiseQuotient(d_.wc).array().tanh().matrix());
    tau_ = -d_.Bv.cwiseProduct(qd_) - friction_ - c_;
    if (!o_.open_circuit) tau_ += d_.nKt.cwiseProduct(i_);
    model::solve_forward_dynamics(M_, d_.D, tau_, llt_, qdd_);  // M_ becomes M + D
  }

  //! Row k of the trajectory at state x (call after hold(x), so a sampled V is this interval's);
  //! *dxdt = f(x), the integrator's first derivative of the interval.
  void record(const Eigen::VectorXd& x, int k, ArmTrajectory* tr, Eigen::VectorXd* dxdt) {
    (*this)(x, *dxdt, tr->t_s[static_cast<size_t>(k)]);
    tr->q_rad.row(k) = q_.transpose();
    tr->qd_rad_s.row(k) = qd_.transpose();
    tr->i_A.row(k) = x.segment(2 * n_, n_).transpose();
    tr->V_V.row(k) = V_.transpose();
    tr->V_command_V.row(k) = V_cmd_.transpose();
    tr->q_ref_rad.row(k) = q_ref_.transpose();
    tr->qdd_rad_s2.row(k) = qdd_.transpose();
    for (int j = 0; j < n_; ++j) {
      const double own = M_(j, j) * qdd_[j];  // M_ holds M + D here
      tr->own_inertia_Nm(k, j) = own;
      tr->coupling_Nm(k, j) = M_.row(j).dot(qdd_) - own + c_[j];
    }
  }

  //! A period whose current comes within this fraction of the peak (at t_k or in the transient's
  //! target (V - Kb q'_k) / R) integrates x itself: the limiter's kink would break the modes' law.
  static constexpr double kLimiterNear = 0.9;
  //! A transient below this many absolute tolerances is left to dopri5 (it takes the period in a step).
  static constexpr double kNegligibleTransient = 100.0;
  //! The held period's fast modes at x_k (call after record(x_k): M_ and llt_ are x_k's), f =
  //! dxdt = F(x_k). False (integrate x itself) for an open circuit, a continuous loop, or a joint
  //! whose current limiter may start or stop acting in the period (a kink the modes do not
  //! follow); a joint the limiter holds at t_k (i' = 0) is left out of the modes.
  bool start_modes(const Eigen::VectorXd& x, const Eigen::VectorXd& dxdt, ElectricalModes* modes) {
    if (o_.open_circuit || o_.sample_rate_hz <= 0.0 || !o_.electrical_modes) return false;
    int free = 0;
    for (int j = 0; j < n_; ++j) {
      const double i = x[2 * n_ + j], qd = x[n_ + j];
      // Held at the limit (V = R i + Kb q' within the supply: i' = 0): no electrical mode.
      held_[j] = std::abs(i) >= d_.i_max[j] && V_[j] != V_cmd_[j] && V_[j] == d_.R[j] * i + d_.Kb[j] * qd;
      if (held_[j]) continue;
      ++free;
      // The limiter near: at i_k or where the transient heads.
      const double Vs = model::DriveLimits::given(d_.limits[j].supply_voltage_V) ? d_.limits[j].supply_voltage_V : INFINITY;
      const double i_inf = (std::clamp(V_cmd_[j], -Vs, Vs) - d_.Kb[j] * qd) / d_.R[j];
      if (std::max(std::abs(i), std::abs(i_inf)) >= kLimiterNear * d_.i_max[j]) return false;
    }
    if (free == 0) return false;
    B_ = llt_.solve(Eigen::MatrixXd(d_.nKt.asDiagonal()));
    return modes->start(B_, dxdt.segment(n_, 2 * n_), kNegligibleTransient * o_.ode.abs_tol, held_);
  }

 private:
  const model::RigidBodyDynamics& arm_;
  const LinkSideDrive& d_;
  const ArmReference& ref_;
  const ArmSimulationOptions& o_;
  int n_;
  //! The reference at the held instant (sampled) or at t; q', q'' for a feed-forward.
  Eigen::VectorXd q_ref_, qd_ref_, qdd_ref_;
  Eigen::VectorXd q_, qd_, c_, tau_, qdd_, V_, V_cmd_, friction_, i_;
  Eigen::MatrixXd M_, B_;
  std::vector<bool> held_ = std::vector<bool>(static_cast<size_t>(n_), false);  //!< start_modes(): at the limit
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::VectorXd I_, r_, q_prev_;  //!< sampled loop: the controller's states between periods
  Eigen::VectorXd ff_;              //!< V_ff [V] per joint, at the reference of q_ref_
  bool ff_done_ = false;            //!< ff_ computed once (a step reference is constant from t = 0)
  Eigen::VectorXd g_ref_;           //!< g(q_ref) for the feed-forward
  Eigen::MatrixXd M_ref_;           //!< M(q_ref) for the task feed-forward
  bool ref_constant_;               //!< steps only: q_ref constant from t = 0, q'_ref = q''_ref = 0

  bool anti_windup(int j) const {
    return o_.anti_windup && d_.servo[j]->motor.controller == model::ControllerKind::PID;
  }
  //! Sampled anti-windup: at state x the amplifier limits V_hold (the command of the unchanged
  //! integral) and the error e pushes further into that limit.
  bool winding_up(int j, double V_hold, double e, const Eigen::VectorXd& x) const {
    if (!anti_windup(j) || o_.open_circuit) return false;
    const double Va = applied_voltage(V_hold, x[2 * n_ + j], x[n_ + j], d_.R[j], d_.Kb[j], d_.limits[j]);
    return Va != V_hold && e * (V_hold - Va) > 0.0;
  }

  //! q_ref_, qd_ref_, qdd_ref_ at t, and the feed-forward V_ff at that reference (the header's).
  void reference_at(double t) {
    ref_.sample(t, &q_ref_, &qd_ref_, &qdd_ref_);
    if (o_.feedforward == Feedforward::None || (ff_done_ && ref_constant_)) return;
    ff_done_ = true;
    if (o_.gravity) arm_.gravity(q_ref_, g_ref_);
    else g_ref_.setZero();
    const bool task = o_.feedforward == Feedforward::GravityTask && !qdd_ref_.isZero(0.0);
    if (task) arm_.mass_matrix(q_ref_, M_ref_);
    for (int j = 0; j < n_; ++j) {
      double tau = g_ref_[j];
      double qd = 0.0;
      if (o_.feedforward == Feedforward::GravityTask) {
        qd = qd_ref_[j];
        tau += d_.Bv[j] * qd;
        if (task) tau += (M_ref_(j, j) + d_.D[j]) * qdd_ref_[j];
      }
      ff_[j] = feedforward_voltage(d_.servo[j]->motor, tau, qd);
    }
  }
};

// The record instants: k * interval, k = 0..N, N = round(duration / interval) (>= 1).
std::vector<double> record_times(const ArmSimulationOptions& o) {
  const double h = o.interval_s();
  const long N = std::max(1L, std::lround(o.duration_s / h));
  std::vector<double> t(static_cast<size_t>(N) + 1);
  for (long k = 0; k <= N; ++k) t[static_cast<size_t>(k)] = static_cast<double>(k) * h;
  return t;
}

void size_rows(ArmTrajectory* tr, int rows, int n, bool coupled) {
  for (Eigen::MatrixXd* m : {&tr->q_rad, &tr->qd_rad_s, &tr->i_A, &tr->V_V, &tr->q_ref_rad, &tr->V_command_V})
    m->setZero(rows, n);
  if (coupled)
    for (Eigen::MatrixXd* m : {&tr->qdd_rad_s2, &tr->coupling_Nm, &tr->own_inertia_Nm}) m->setZero(rows, n);
}

void truncate_rows(ArmTrajectory* tr, int rows) {
  tr->t_s.resize(static_cast<size_t>(rows));
  for (Eigen::MatrixXd* m : {&tr->q_rad, &tr->qd_rad_s, &tr->i_A, &tr->V_V, &tr->q_ref_rad, &tr->V_command_V,
                             &tr->qdd_rad_s2, &tr->coupling_Nm, &tr->own_inertia_Nm})
    if (m->rows() > rows) m->conservativeResize(rows, Eigen::NoChange);
}

}  // namespace

namespace {
struct FeedforwardName {
  Feedforward kind;
  const char* word;
};
constexpr FeedforwardName kFeedforwardNames[] = {
    {Feedforward::None, "none"}, {Feedforward::Gravity, "gravity"}, {Feedforward::GravityTask, "gravity+task"}};
}  // namespace

const char* to_string(Feedforward f) {
  for (const auto& n : kFeedforwardNames)
    if (n.kind == f) return n.word;
  return "?";
}

bool parse_feedforward(const std::string& w, Feedforward* out) {
  for (const auto& n : kFeedforwardNames)
    if (w == n.word) {
      *out = n.kind;
      return true;
    }
  return false;
}

const std::vector<std::string>& feedforward_names() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& n : kFeedforwardNames) v.push_back(n.word);
    return v;
  }();
  return k;
}

double control_voltage(const JointServo& drive, const ControlTerms& t) {
  const model::JointParams& c = drive.motor;
  double V = drive.loop_gain_V_per_rad * t.error_rad;
  if (c.controller != model::ControllerKind::P) V -= c.derivative_gain_V_s_per_rad * t.rate_rad_s;
  if (c.controller == model::ControllerKind::PID) V += c.integral_gain_V_per_rad_s * t.integral_rad_s;
  return t.feedforward_V == 0.0 ? V : V + t.feedforward_V;
}

double feedforward_voltage(const model::JointParams& motor, double tau_Nm, double qd_ref_rad_s) {
  const model::Lumped<double> m = model::lump(motor);
  return m.R * tau_Nm / (motor.gear_ratio * m.Kt) + m.Kb * qd_ref_rad_s;
}

namespace {
// One joint of the independent prediction under a PD or PID controller (no feed-forward: the
// linear model has no gravity). Sampled: the ZOH plant with the controller's difference equations
// (backward Euler, as CoupledRhs::hold); continuous: x = [q, q', i, I, r] closed by the controller,
// input q_ref (held over each record interval), exact over each interval (exp of the 6 x 6
// augmented matrix).
void predict_with_controller(const JointServo& d, const model::ContinuousSS<double>& c, double q0, double qd0,
                             const JointProfile& profile, double h, bool sampled, int j, ArmTrajectory* tr) {
  const model::JointParams& m = d.motor;
  const double Kp = d.loop_gain_V_per_rad, Kd = m.derivative_gain_V_s_per_rad, Tf = m.derivative_filter_s;
  const double Ki = m.controller == model::ControllerKind::PID ? m.integral_gain_V_per_rad_s : 0.0;
  const int rows = static_cast<int>(tr->t_s.size());
  auto put = [&](int k, double q, double qd, double i, double V, double ref) {
    tr->q_rad(k, j) = q;
    tr->qd_rad_s(k, j) = qd;
    tr->i_A(k, j) = i;
    tr->V_V(k, j) = V;
    tr->V_command_V(k, j) = V;
    tr->q_ref_rad(k, j) = ref;
  };
  auto ref_at = [&](int k) { return profile.at(tr->t_s[static_cast<size_t>(k)]).q_rad; };
  if (sampled) {
    const model::DiscreteSS<double> z = model::discretize_zoh(c, h);
    model::Vec3<double> x(q0, qd0, 0.0);
    double I = 0.0, r = 0.0, q_prev = q0;
    for (int k = 0; k < rows; ++k) {
      const double ref = ref_at(k), e = ref - x(0);
      I += h * e;
      r = (Tf * r + (x(0) - q_prev)) / (Tf + h);
      q_prev = x(0);
      const double V = control_voltage(d, {e, I, r, 0.0});
      put(k, x(0), x(1), x(2), V, ref);
      x = z.Ad * x + z.bd * V;
    }
    return;
  }
  // V = Kp (ref - q) + Ki I - Kd r', r' = r (Tf > 0) or q' (Tf = 0).
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.block<3, 3>(0, 0) = c.A;
  M.block<3, 1>(0, 0) -= Kp * c.b;
  M.block<3, 1>(0, 3) = Ki * c.b;
  if (Tf > 0.0) {
    M.block<3, 1>(0, 4) = -Kd * c.b;
    M(4, 1) = 1.0 / Tf;
    M(4, 4) = -1.0 / Tf;
  } else {
    M.block<3, 1>(0, 1) -= Kd * c.b;
  }
  M(3, 0) = -1.0;
  M.block<3, 1>(0, 5) = Kp * c.b;  // the input q_ref
  M(3, 5) = 1.0;
  const Eigen::Matrix<double, 6, 6> E = model::expm<double, 6>(M * h);
  Eigen::Matrix<double, 6, 1> x;
  x << q0, qd0, 0.0, 0.0, qd0, 0.0;
  for (int k = 0; k < rows; ++k) {
    x(5) = ref_at(k);  // the reference held over [t_k, t_k+1]
    const double rate = Tf > 0.0 ? x(4) : x(1);
    put(k, x(0), x(1), x(2), control_voltage(d, {x(5) - x(0), x(3), rate, 0.0}), x(5));
    x = E * x;
  }
}
}  // namespace

bool ArmSimulationOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(duration_s > 0.0 && std::isfinite(duration_s))) return fail("duration_s: need a finite time > 0 (s)");
  if (!(sample_rate_hz >= 0.0 && std::isfinite(sample_rate_hz))) return fail("sample_rate_hz: need >= 0 (Hz; 0 = continuous loop)");
  if (!(output_dt_s > 0.0 && std::isfinite(output_dt_s))) return fail("output_dt_s: need a finite interval > 0 (s)");
  if (interval_s() > duration_s) return fail("duration_s: shorter than one record interval (" + std::to_string(interval_s()) + " s)");
  if (duration_s / interval_s() > 1e8) return fail("duration_s / interval: more than 1e8 samples");
  std::string e;
  if (!ode.IsValid(&e)) return fail("ode." + e);
  return true;
}

std::vector<std::string> validate_servos(const std::vector<JointServo>& drives) {
  std::vector<std::string> out;
  for (const JointServo& d : drives) {
    for (const model::FieldIssue& f : model::validate(d.motor))
      out.push_back("joint " + d.motor.name + ": " + f.field + " = " + std::to_string(f.value) + ": expected " + f.expected);
    if (!(d.coulomb_friction_Nm >= 0.0 && std::isfinite(d.coulomb_friction_Nm)))
      out.push_back("joint " + d.motor.name + ": coulomb_friction_Nm = " + std::to_string(d.coulomb_friction_Nm) +
                    ": expected a finite value >= 0");
    if (!(d.coulomb_smoothing_rad_s > 0.0 && std::isfinite(d.coulomb_smoothing_rad_s)))
      out.push_back("joint " + d.motor.name + ": coulomb_smoothing_rad_s = " + std::to_string(d.coulomb_smoothing_rad_s) +
                    ": expected a finite value > 0");
    if (!std::isfinite(d.loop_gain_V_per_rad))
      out.push_back("joint " + d.motor.name + ": loop_gain_V_per_rad: expected a finite value");
    const auto [key, value] = model::invalid_drive_field(d.drive);
    if (!key.empty())
      out.push_back("joint " + d.motor.name + ": " + key + " = " + std::to_string(value) + ": expected a finite value > 0 (or not given)");
  }
  return out;
}

double applied_voltage(double V, double i, double qd, double R, double Kb, const model::DriveLimits& lim) {
  const double Vs = model::DriveLimits::given(lim.supply_voltage_V) ? lim.supply_voltage_V
                                                                     : std::numeric_limits<double>::infinity();
  V = std::clamp(V, -Vs, Vs);
  if (!model::DriveLimits::given(lim.peak_current_A)) return V;
  const double hold = R * i + Kb * qd;  // the voltage of di/dt = 0
  if (i >= lim.peak_current_A && V > hold) return std::max(hold, -Vs);
  if (i <= -lim.peak_current_A && V < hold) return std::min(hold, Vs);
  return V;
}

ArmTrajectory simulate_coupled(const model::RigidBodyDynamics& arm, const std::vector<JointServo>& drives,
                               const ArmStart& start, const Eigen::VectorXd& q_ref_rad,
                               const ArmSimulationOptions& options) {
  return simulate_coupled(arm, drives, start, step_reference(start.q_rad, q_ref_rad), options);
}

ArmTrajectory predict_independent(const model::RigidBodyDynamics& arm, const std::vector<JointServo>& drives,
                                  const ArmStart& start, const Eigen::VectorXd& q_ref_rad,
                                  const ArmSimulationOptions& options) {
  return predict_independent(arm, drives, start, step_reference(start.q_rad, q_ref_rad), options);
}

ArmTrajectory simulate_coupled(const model::RigidBodyDynamics& arm, const std::vector<JointServo>& drives,
                               const ArmStart& start, const ArmReference& reference,
                               const ArmSimulationOptions& options) {
  const int n = arm.dof();
  assert(static_cast<int>(drives.size()) == n && start.q_rad.size() == n && reference.dof() == n);
  assert(options.IsValid(nullptr));
  const LinkSideDrive d = link_side(drives);
  CoupledRhs rhs(arm, d, reference, options);
  ArmTrajectory tr;
  tr.t_s = record_times(options);
  const int rows = static_cast<int>(tr.t_s.size());
  size_rows(&tr, rows, n, true);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(rhs.states());
  x.head(n) = start.q_rad;
  if (start.qd_rad_s.size() == n) x.segment(n, n) = start.qd_rad_s;
  if (x.size() > 3 * n) x.tail(n) = x.segment(n, n);  // the filtered rate starts at the rate
  OdeIntegrator ode(options.ode);
  Eigen::VectorXd dxdt(x.size()), x_f, x_f_dot, xs_work;
  const OdeRhs f = [&rhs](const Eigen::VectorXd& xs, Eigen::VectorXd& dxdt, double t) { rhs(xs, dxdt, t); };
  // The sampled loop's periods in y = x - x_f(t - t_k) (arm_simulation_modes.hpp).
  ElectricalModes modes(d.Kb.cwiseQuotient(d.L), d.R.cwiseQuotient(d.L));
  double t_k = 0.0;
  const OdeRhs f_modes = [&](const Eigen::VectorXd& y, Eigen::VectorXd& dydt, double t) {
    modes.at(t - t_k, &x_f, &x_f_dot);
    xs_work = y + x_f;
    rhs(xs_work, dydt, t);
    dydt -= x_f_dot;
  };
  for (int k = 0; k < rows; ++k) {
    x.segment(2 * n, n) = x.segment(2 * n, n).cwiseMax(-d.i_max).cwiseMin(d.i_max);  // the ideal limiter (see the header)
    rhs.hold(x, k, tr.t_s[k]);
    rhs.record(x, k, &tr, &dxdt);
    if (k + 1 == rows) break;
    t_k = tr.t_s[k];
    if (rhs.start_modes(x, dxdt, &modes)) {
      modes.at(0.0, nullptr, &x_f_dot);
      dxdt -= x_f_dot;
      tr.status = ode.integrate(f_modes, x, t_k, tr.t_s[k + 1], &dxdt);
      modes.at(tr.t_s[k + 1] - t_k, &x_f, nullptr);
      x += x_f;
    } else {
      tr.status = ode.integrate(f, x, tr.t_s[k], tr.t_s[k + 1], &dxdt);
    }
    if (tr.status != OdeStatus::Ok) {
      truncate_rows(&tr, k + 1);
      break;
    }
  }
  tr.steps = ode.accepted_steps();
  tr.rejected = ode.rejected_steps();
  return tr;
}

ArmTrajectory predict_independent(const model::RigidBodyDynamics& arm, const std::vector<JointServo>& drives,
                                  const ArmStart& start, const ArmReference& reference,
                                  const ArmSimulationOptions& options) {
  const int n = arm.dof();
  assert(static_cast<int>(drives.size()) == n && start.q_rad.size() == n && reference.dof() == n);
  Eigen::MatrixXd M0;
  arm.mass_matrix(start.q_rad, M0);
  ArmTrajectory tr;
  tr.t_s = record_times(options);
  const int rows = static_cast<int>(tr.t_s.size());
  size_rows(&tr, rows, n, false);
  const double h = options.interval_s();
  const bool sampled = options.sample_rate_hz > 0.0;
  for (int j = 0; j < n; ++j) {
    model::Lumped<double> m = model::lump(drives[j].motor);
    m.J += M0(j, j) / drives[j].motor.gear_ratio;  // eq. 19: Jl / n
    model::ContinuousSS<double> c = model::state_space(m);
    if (options.open_circuit) {  // i' = 0 from i = 0: no torque
      c.A.row(2).setZero();
      c.b.setZero();
    }
    const double Kp = drives[j].loop_gain_V_per_rad;
    const JointProfile& profile = reference.joints[static_cast<size_t>(j)];
    const double qd0 = start.qd_rad_s.size() == n ? start.qd_rad_s[j] : 0.0;
    if (drives[j].motor.controller != model::ControllerKind::P && !options.open_circuit) {
      predict_with_controller(drives[j], c, start.q_rad[j], qd0, profile, h, sampled, j, &tr);
      continue;
    }
    if (!sampled) {  // V = Kp (q_ref - q) inside the loop: input q_ref, A - Kp b e1^T
      c.A.col(0) -= Kp * c.b;
      c.b *= Kp;
    }
    const model::DiscreteSS<double> z = model::discretize_zoh(c, h);
    model::Vec3<double> x(start.q_rad[j], qd0, 0.0);
    for (int k = 0; k < rows; ++k) {
      const double ref = profile.at(tr.t_s[static_cast<size_t>(k)]).q_rad;
      const double V = options.open_circuit ? 0.0 : Kp * (ref - x(0));
      tr.q_rad(k, j) = x(0);
      tr.qd_rad_s(k, j) = x(1);
      tr.i_A(k, j) = x(2);
      tr.V_V(k, j) = V;
      tr.V_command_V(k, j) = V;
      tr.q_ref_rad(k, j) = ref;
      x = z.Ad * x + z.bd * (sampled ? V : ref);
    }
  }
  return tr;
}

}  // namespace jointdyn::analysis
