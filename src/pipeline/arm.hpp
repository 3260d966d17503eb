// jointdyn/pipeline/arm.hpp: the work of `jointdyn arm`: an arm config loaded (io/config/arm_config.hpp),
// then either its dynamics at one state (M, M_link, C q', g, torque) or its workspace table
// (analysis/arm_workspace.hpp) with optional maps of M_ii. Results as JSON and as text.
#pragma once
#include <string>
#include <vector>

#include "analysis/arm_workspace.hpp"
#include "io/config/arm_config.hpp"
#include "io/writers/output.hpp"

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

//! "q[2] = 3 rad is outside the range [-2.356, 2.356] of joint 'joint3'" for each such value; a
//! joint without a range (URDF continuous, a DH row without range_rad) has none to be outside.
std::vector<std::string> out_of_range(const io::ArmConfig& cfg, const Eigen::VectorXd& q);

//! A workspace request: the search options and the time it may take.
struct WorkspaceRequest {
  analysis::WorkspaceOptions options;
  double budget_s = 10.0;             //!< refuse (InputError) a request estimated to take longer [s]
  std::string flag = "--workspace";   //!< the flag that set the size (--grid or --evaluations), for messages
};

//! A workspace run: the table, the method and its cost.
struct WorkspaceRun {
  analysis::WorkspaceOptions options;  //!< as requested (method Auto kept; summary.method is the one used)
  analysis::WorkspaceSummary summary;
  double budget_s = 0.0;
  double seconds_per_evaluation = 0.0;  //!< measured before the run (M and g at one pose) [s]
  double estimate_s = 0.0;              //!< planned evaluations x seconds_per_evaluation [s]
  double time_s = 0.0;                  //!< wall time of the search [s]
};

//! Measure an evaluation, estimate the request, refuse it before it starts when the estimate is
//! over the budget (InputError naming request.flag, with the estimate and what to do), else run it.
WorkspaceRun run_workspace(const io::ArmConfig& cfg, const WorkspaceRequest& request);

//! {"source", "units", "warnings" (the config's), "method" ("grid" | "halton_search"), "grid" (null
//! for a search), "grid_joints" (the joints searched), "evaluations", "sample_evaluations", "time_s",
//! "estimate_s", "budget_s", "confirmation": {"confirmed", "extremes_confirmed", "extremes", "rule"}
//! (search only; null for a grid), "joints": [{"name", "link_inertia_min_kg_m2",
//! "link_inertia_max_kg_m2", "q_at_min", "q_at_max", "reflected_inertia_min_kg_m2",
//! "reflected_inertia_max_kg_m2", "gravity_max_abs_Nm", "q_at_gravity_max", "coupling_max",
//! "q_at_coupling_max", "checks" (search only: per extreme {"refinements", "agreeing", "gain"})}]}.
io::Json workspace_json(const io::ArmConfig& cfg, const WorkspaceRun& run);
std::string workspace_text(const io::ArmConfig& cfg, const WorkspaceRun& run);

}  // namespace jointdyn::pipeline
