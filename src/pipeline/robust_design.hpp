// jointdyn/pipeline/robust_design.hpp: `jointdyn design --range / --robust`: the uncertainty set
// of each joint (a box of joint parameters; an arm joint's link inertia over the workspace; the
// fit's K-sigma box) and design::robust_optimize over it.
//
// Workspace: an arm joint's margins depend on the configuration q only through its link inertia
// Jl(q), so the worst case over every configuration is the worst over the interval
// [min Jl, max Jl] (Jl is continuous on the connected joint box, so each value in between is
// taken at some q). The interval comes from a 181 x 181 grid over (shoulder, elbow) refined by a
// pattern search; a worst Jl is located back at a configuration by bisection on the segment
// between the lightest and the heaviest configurations. The dense check draws random q.
// Fit: FIT.yaml writes each parameter's 1-sigma std but not the covariance matrix, so the K-sigma
// ellipsoid is covered by the box value +- K std that contains every ellipsoid with these
// half-axes (conservative): its vertices, centre and interior axis points, refined per axis.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "design/robust.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/design_config.hpp"
#include "io/config/fit_result_info.hpp"
#include "io/config/model_config.hpp"
#include "io/writers/output.hpp"

namespace jointdyn::pipeline {

//! An arm joint's link inertia as a function of the configuration (the joints outboard of it).
struct JointWorkspace {
  std::vector<std::string> names;  //!< configuration coordinates, e.g. "shoulder", "elbow"
  std::vector<double> lo, hi;      //!< [rad]
  std::vector<double> nominal;     //!< [rad]
  std::function<double(const std::vector<double>& q)> link_inertia_kg_m2;
  //! Known extremes (from analysis::link_inertia_ranges); empty q_min: searched here.
  double J_min = 0.0, J_max = 0.0;
  std::vector<double> q_min, q_max;
};

//! Joint k of the paper-style arm: Jl(q1, q2) from model::link_inertia_kg_m2.
JointWorkspace arm_workspace(const model::Arm& arm, int joint);

//! Each moving joint of a rigid-body arm (io::load_arm_config: DH or URDF): Jl(q) = M_ii(q) of the
//! KDL dynamics, its range and poses from analysis::link_inertia_ranges (grid + compass search).
std::vector<JointWorkspace> rigid_arm_workspaces(const model::ArmModel& arm);
//! A rigid-body arm as the joints design works on: each motor with Jl = M_ii at the nominal pose
//! (every joint at 0, or mid-range when 0 is outside its range), default analysis settings. The
//! joints without motor data (a.held_joints) are not among them (they are locked in a.arm): a
//! note in warnings names them and their angles.
//! ws: rigid_arm_workspaces(arm.arm).
io::ModelConfig rigid_arm_model_config(const io::ArmConfig& arm, const std::vector<JointWorkspace>& ws);

//! A configuration where w's link inertia is J (in [Jl(q_lo), Jl(q_hi)]): bisection on the segment
//! from q_lo to q_hi (Jl is continuous, so it takes J there), to 2^-60 of the segment.
std::vector<double> pose_with_link_inertia(const JointWorkspace& w, const std::vector<double>& q_lo,
                                          const std::vector<double>& q_hi, double J);

//! The uncertainty set of workspace w for a joint ("Jl" over [min, max] Jl(q)).
design::UncertaintySet workspace_set(const JointWorkspace& w);
//! The fit's K-sigma box over the parameters the design does not vary (J as Jl = n0 (J - n0 Jm)
//! when the joint was split at its gear ratio, B likewise). InputError naming the parameter when a
//! std is missing.
design::UncertaintySet fit_set(const io::FitResultInfo& fit, double k_sigma, const model::JointParams& joint,
                               const std::vector<design::Variable>& vars);
//! The --range box.
design::UncertaintySet range_set(const std::vector<design::ParamRange>& ranges);
//! a and b together: the box of both (b's range replaces a's of the same name), both samplers.
design::UncertaintySet combine(const design::UncertaintySet& a, const design::UncertaintySet& b);

struct RobustJointDesign {
  size_t joint_index = 0;
  design::DesignProblem problem;
  design::RobustSummary summary;
};

//! Robust design of every joint of cfg (or only `joint`). fit: the FIT.yaml info (for fit:K);
//! workspaces: one per joint for --robust workspace (nullptr: from cfg.arm, the rod arm).
//! InputError for a workspace without an arm or fit:K without a fit.
std::vector<RobustJointDesign> robust_design_joints(const io::DesignSettings& ds, const io::ModelConfig& cfg,
                                                    const std::string& joint,
                                                    const std::optional<io::FitResultInfo>& fit,
                                                    const std::vector<JointWorkspace>* workspaces = nullptr);

//! The JSON of one joint: design_json's keys for the robust optimum plus "robust" {kind,
//! coverage, rounds, scenarios, certificate [...], check_points, nominal {...}}.
io::Json robust_json(const RobustJointDesign& r, const io::DesignSettings& ds);

}  // namespace jointdyn::pipeline
