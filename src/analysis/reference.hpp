// jointdyn/analysis/reference.hpp: the references a position loop follows (issue 22 item 3), as
// a value the simulation samples each period: per joint a step, a rest-to-rest move or a table.
//   step:          q(t) = q0 + D for t >= 0 (q' = q'' = 0: a step has no feed-forward)
//   minimum jerk:  q(t) = q0 + D (10 s^3 - 15 s^4 + 6 s^5), s = t / T (Flash & Hogan 1985),
//                  peak q' = 1.875 D / T at s = 1/2, peak |q''| = 5.7735 D / T^2 at s = (3 -+ sqrt 3)/6
//   trapezoid:     constant acceleration a for T_a = f T, cruise, then -a for T_a (f in (0, 1/2]):
//                  cruise speed v = D / (T - T_a), a = v / T_a; f = 1/3 (default) gives v = 1.5 D / T
//   table:         a natural cubic spline through (t_k, q_k) (q'' continuous), q held before the
//                  first and after the last time (q' = q'' = 0 there)
// All moves start at t = 0 and end at rest at q0 + D for t >= T. SI: rad, rad/s, rad/s^2, s.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace jointdyn::analysis {

enum class ProfileShape { Step, MinimumJerk, Trapezoid, Table };
const char* to_string(ProfileShape s);  //!< "step", "minimum-jerk", "trapezoid", "table"
//! The inverse of to_string; false when the word is none of them.
bool parse_profile_shape(const std::string& word, ProfileShape* out);

//! The reference of one joint at one instant.
struct ReferencePoint {
  double q_rad = 0.0, qd_rad_s = 0.0, qdd_rad_s2 = 0.0;
};

//! One joint's reference. Build it with the functions below.
struct JointProfile {
  ProfileShape shape = ProfileShape::Step;
  double q0_rad = 0.0;       //!< start
  double delta_rad = 0.0;    //!< D: the move (a step's size); a table's: last - first
  double duration_s = 0.0;   //!< T (moves; 0 for a step; a table's last time)
  double accel_fraction = 1.0 / 3.0;  //!< trapezoid: T_a / T
  std::vector<double> t_s, q_rad, m_rad_s2;  //!< table: knots and the spline's second derivatives
  ReferencePoint at(double t_s) const;
  //! The final value (t -> inf).
  double final_rad() const { return shape == ProfileShape::Table && !q_rad.empty() ? q_rad.back() : q0_rad + delta_rad; }
  //! The size of the move, what tracking errors are a percentage of: |D| for a step or a move; a
  //! table's peak-to-peak range max q - min q over its knots and q0 (a periodic trajectory ends
  //! where it starts, so its end minus start is no size).
  double move_size_rad() const;
};

JointProfile step_profile(double q0_rad, double delta_rad);
//! duration_s > 0 (asserted).
JointProfile minimum_jerk_profile(double q0_rad, double delta_rad, double duration_s);
//! duration_s > 0, 0 < accel_fraction <= 0.5 (asserted).
JointProfile trapezoid_profile(double q0_rad, double delta_rad, double duration_s, double accel_fraction = 1.0 / 3.0);
//! t_s strictly increasing, at least 2 points, same size as q_rad (asserted).
JointProfile table_profile(std::vector<double> t_s, std::vector<double> q_rad);

//! The arm's reference: one profile per joint.
struct ArmReference {
  std::vector<JointProfile> joints;
  int dof() const { return static_cast<int>(joints.size()); }
  //! Every joint at t (vectors resized to dof()).
  void sample(double t_s, Eigen::VectorXd* q_rad, Eigen::VectorXd* qd_rad_s, Eigen::VectorXd* qdd_rad_s2) const;
  Eigen::VectorXd final_rad() const;
  //! True when every joint is a step (the step figures' case).
  bool steps_only() const;
};

//! Steps from q0 to q_ref at t = 0 (q_ref = q0: held).
ArmReference step_reference(const Eigen::VectorXd& q0_rad, const Eigen::VectorXd& q_ref_rad);

}  // namespace jointdyn::analysis
