// jointdyn/pipeline/arm.hpp: the work of `jointdyn arm`: an arm config loaded (io/arm_config.hpp),
// then either its dynamics at one state (M, M_link, C q', g, torque) or its workspace table
// (analysis/arm_workspace.hpp) with optional maps of M_ii. Results as JSON and as text.
#pragma once
#include <string>
#include <vector>

#include "analysis/arm_workspace.hpp"
#include "io/arm_config.hpp"
#include "io/output.hpp"
#include "io/plot.hpp"

namespace jointdyn::pipeline {

//! The dynamics at one state, link side, SI: M with rotor inertia n^2 Jm on the diagonal, M_link
//! without; coriolis = C(q, q') q'; torque = M q'' + coriolis + gravity.
struct ArmState {
  Eigen::VectorXd q, qd, qdd;  //!< [rad], [rad/s], [rad/s^2]
  Eigen::MatrixXd M, M_link;   //!< [kg m^2]
  Eigen::VectorXd coriolis, gravity, torque;  //!< [N m]
};

//! Evaluate at q, qd, qdd (qd, qdd empty = zero). Throws InputError naming `flag_q` etc. when a
//! vector's length is not the arm's number of joints or a value is not finite.
ArmState arm_state(const io::ArmConfig& cfg, const std::vector<double>& q, const std::vector<double>& qd,
                   const std::vector<double>& qdd);

//! {"source", "units", "warnings", "joints": [names], "q", "qd", "qdd", "M", "M_link", "coriolis", "gravity",
//! "torque"}; warnings: the config's (io::ArmConfig::warnings), then out_of_range(cfg, s.q).
io::Json arm_state_json(const io::ArmConfig& cfg, const ArmState& s);
std::string arm_state_text(const io::ArmConfig& cfg, const ArmState& s);

//! "q[2] = 3 rad is outside joint 'joint3''s range [-2.356, 2.356]" for each such value.
std::vector<std::string> out_of_range(const io::ArmConfig& cfg, const Eigen::VectorXd& q);

//! {"source", "units", "warnings" (the config's), "grid", "grid_joints", "evaluations", "joints": [{"name",
//! "link_inertia_min_kg_m2", "link_inertia_max_kg_m2", "q_at_min", "q_at_max",
//! "reflected_inertia_min_kg_m2", "reflected_inertia_max_kg_m2", "gravity_max_abs_Nm",
//! "q_at_gravity_max", "coupling_max", "q_at_coupling_max"}]}.
io::Json workspace_json(const io::ArmConfig& cfg, const analysis::WorkspaceSummary& w, int grid);
std::string workspace_text(const io::ArmConfig& cfg, const analysis::WorkspaceSummary& w, int grid);

//! gnuplot job with a map of each M_ii over the (up to two) joints after it that change it:
//! a heat map over two joints, a curve over one; a joint whose M_ii is constant gets no panel.
//! `grid` points per axis. Returns false (and says why) when no M_ii changes at all.
bool workspace_plot_job(const io::ArmConfig& cfg, int grid, io::PlotJob* job, std::string* why);

}  // namespace jointdyn::pipeline
