// jointdyn/pipeline/arm_margins.hpp: `jointdyn margins ARM_CONFIG` on a rigid-body arm (DH / URDF):
// per joint the worst gain and phase margins over the workspace, each with the pose where it is
// worst, beside the nominal pose's. The report's arm page and Python's margins() call the same
// functions.
//
// An arm joint's loop (the independent-joint model of `design`: J = n Jm + Jl / n, eq. 19) depends
// on the configuration q only through its link inertia Jl(q) = M_ii(q) (links only). Jl is
// continuous on the connected box of joint limits, so it takes every value of
// [min Jl, max Jl] and nothing else; the worst margin over the workspace is the worst over that
// interval. The interval and the poses of its ends come from the workspace search
// (pipeline::rigid_arm_workspaces, analysis::link_inertia_ranges), the same one `design --robust
// workspace` uses. Per margin: `scan_points` link inertias evenly over the interval (ends
// included), then golden-section refinement between the best one's neighbours; the pose of the
// worst inertia is found by bisection on the segment between the lightest and the heaviest poses
// (pipeline::pose_with_link_inertia), and the margins reported are those at that pose's own
// M_ii. "Worst" is the smallest: GM in dB (negative: unstable), PM in degrees; inf (no crossing)
// is the best.
#pragma once
#include <string>
#include <vector>

#include "analysis/loop_report.hpp"
#include "core/display_units.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/model_config.hpp"
#include "io/writers/output.hpp"
#include "pipeline/config_overrides.hpp"
#include "pipeline/robust_design.hpp"

namespace jointdyn::pipeline {

//! A front end's margins request on a rigid-body arm config (the CLI's flags, Python's keywords).
struct ArmMarginsRequest {
  std::string config;             //!< a rigid-body arm config (arm.dh or arm.urdf)
  std::vector<std::string> set;   //!< --set KEY=VALUE (every joint) or JOINT.KEY=VALUE
  std::string controller;         //!< --controller p|pd|pid ("" = the config's)
  AnalysisArgs analysis;          //!< --band, --peak, --min-gm, --min-pm
  RateArgs rate;                  //!< --rate, --computation-delay
  double delay_s = 0.0;           //!< --delay: a dead time in the loop [s]
  std::string joint;              //!< --joint NAME: only this joint ("" = every motorised joint)
  int scan_points = 65;           //!< link inertias scanned per margin before refinement (>= 3)
};

//! One joint's loop at one pose.
struct PoseMargins {
  std::vector<double> q_rad;         //!< the motorised joints' angles [rad]
  double link_inertia_kg_m2 = 0.0;   //!< M_ii(q), links only [kg m^2]
  model::JointParams joint;          //!< the joint model there (link_inertia_kg_m2 = M_ii(q))
  model::TransferFunction loop;      //!< analysis::open_loop of it
  analysis::LoopReport report;
};

//! One joint's margins over the workspace.
struct JointWorkspaceMargins {
  std::string name;
  size_t joint_index = 0;              //!< in the config's motorised joints
  double link_inertia_min_kg_m2 = 0.0;  //!< the workspace's range of M_ii [kg m^2]
  double link_inertia_max_kg_m2 = 0.0;
  PoseMargins nominal;                 //!< at the nominal pose (every joint 0, or mid-range)
  PoseMargins worst_gm;                //!< where the GM [dB] is smallest
  PoseMargins worst_pm;                //!< where the PM [deg] is smallest
  bool stable_everywhere = false;      //!< closed loop stable at every link inertia evaluated
  int evaluations = 0;                 //!< loops analysed (scan and refinement, both margins)
  //! The engineering verdict (GM >= min, PM >= min, stable) at the worst GM's and worst PM's poses.
  bool margins_met = false;
};

//! The worst margins of each joint of cfg (the motorised joints with Jl at the nominal pose and the
//! analysis settings, as rigid_arm_model_config builds them) over workspaces ws (one per joint,
//! rigid_arm_workspaces); only `joint` when not "" (InputError for an unknown name).
std::vector<JointWorkspaceMargins> workspace_margins(const io::ModelConfig& cfg, const std::vector<JointWorkspace>& ws,
                                                     const std::string& joint = "", int scan_points = 65);

struct ArmMarginsRun {
  io::ArmConfig arm;       //!< with the overrides
  io::ModelConfig cfg;     //!< the joints at the nominal pose, the analysis settings, the sources
  std::vector<JointWorkspaceMargins> joints;
  bool all_met() const;    //!< every joint's margins_met
};

//! Load with the overrides (controller, then --set), apply the analysis and rate flags, search the
//! workspace and find each joint's worst margins. InputError (exit 2) for bad input.
ArmMarginsRun run_arm_margins(const ArmMarginsRequest& request);

//! One joint: {"name", "link_inertia_min_kg_m2", "link_inertia_max_kg_m2", "gain_margin_dB",
//! "gain_margin_pose_rad", "gain_margin_link_inertia_kg_m2", "phase_margin_deg", "phase_margin_pose_rad",
//! "phase_margin_link_inertia_kg_m2", "stable_everywhere", "margins_met", "evaluations", "nominal",
//! "worst_gain_margin", "worst_phase_margin"}; the last three {"pose_rad", "link_inertia_kg_m2",
//! "loop": the keys of `jointdyn margins JOINT --format json` (io::loop_json)}.
io::Json joint_workspace_margins_json(const JointWorkspaceMargins& m, const io::AnalysisSettings& a);
//! {"source", "kind": "arm_workspace_margins", "units": "SI", "warnings", "pose_joints" (the names of
//! the pose vectors' entries), "all_met", "joints": [joint_workspace_margins_json]}.
io::Json arm_margins_json(const ArmMarginsRun& run);
//! The table: per joint its link-inertia range and the nominal, worst-GM and worst-PM rows with
//! GM, wg, PM, wp, Kv, bandwidth, stability, Jl and the pose; frequencies in shown's unit.
std::string arm_margins_text(const ArmMarginsRun& run, const units::DisplayUnits& shown = {});
//! CSV rows: joint, case (nominal | worst_gm | worst_pm), gm_db, wg_rad_s, pm_deg, wp_rad_s, stable,
//! link_inertia_kg_m2, q_rad (space-separated).
std::vector<std::vector<std::string>> arm_margins_rows(const ArmMarginsRun& run);

}  // namespace jointdyn::pipeline
