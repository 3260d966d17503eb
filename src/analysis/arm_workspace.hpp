// jointdyn/analysis/arm_workspace.hpp: what each joint of an arm sees over its workspace (the box
// of joint limits): the range of its link inertia M_ii, the reflected inertia the joint model
// uses, the largest gravity torque and the largest coupling. These are the design inputs of the
// independent-joint scheme: the inertia range each joint's loop must tolerate.
//
// Conventions (link side, SI):
//  - link inertia M_ii(q) [kg m^2]: the links' own mass matrix diagonal (no rotor);
//  - reflected inertia [kg m^2]: the joint model's J = (a + M_ii) / n with a the armature
//    model::armature_kg_m2() = n^2 Jm, i.e. n Jm + M_ii / n (paper eq. 19), in the same
//    motor-torque units as `margins` and `design`;
//  - gravity_max_abs_Nm: max |g_i(q)|;
//  - coupling: max over j != i of |M_ij| / M_ii with M including the rotors (n^2 Jm on the
//    diagonal), so it shrinks as the gear ratio grows.
// Search (WorkspaceMethod::Search; Auto's choice unless the grid fits the budget): the joints
// that change something (every joint but the first, which moves the whole arm about one axis and
// so never changes M; the first too when it changes gravity, i.e. its axis is not vertical) are
// sampled by a Halton sequence
// (bases 2, 3, 5, ...; a low-discrepancy sample, so no grid per joint), then each extreme is
// refined from its `starts` best sample points that lie apart (at least a quarter of a range in
// some joint): first by exact coordinate descent (along one joint every entry of M(q) is a
// trigonometric polynomial of degree <= 2 in that angle and g(q) of degree 1, so five evaluations
// give each curve exactly, and the curve's best point within the range is taken), then polished
// by projected gradient descent (central differences, Armijo backtracking, Barzilai-Borwein
// steps); then each extreme is polished once more from its best pose. M_ii is searched over the
// joints after i only: in an open chain it depends on nothing else. The budget is a number of
// evaluations (one evaluation = M(q) and g(q)); `evaluations` caps the total: half goes to the
// sample, half to the refinements (shared out as they finish: three fifths to the refinements
// from the starts, a tenth to the polish, the rest to confirmation). Confirmation: for each
// extreme, how many of its refinements (from distinct starts) ended within 1e-6 relative of the
// best value (the value is what a design reads; two basins agreeing on it to 1e-6 confirm it,
// even at different poses): two or more is two basins agreeing; one says the extreme was reached
// from one start only. An extreme not yet confirmed is refined further in rounds while the budget
// lasts: each refinement continued from where it ended (one stopped by its share of the budget
// finishes), then one more from a spare start (up to 3 x `starts` further sample points apart).
// Grid (WorkspaceMethod::Grid): `grid` points per joint over those joints, then each extreme
// refined from its best grid point by a bounded compass search (step halved down to 1e-10 of
// the range); grid^joints evaluations, for small arms.
// Periodicity: M and g are 2 pi-periodic in every revolute angle, so a continuous joint (no
// range) or a range of 2 pi or more is searched over one period [min, min + 2 pi) with the local
// search wrapping around it. Joints that change nothing are held at 0 (or at the middle of
// their range when 0 is outside it); q_at_* lists every joint.
#pragma once
#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

#include "model/arm_model.hpp"
#include "model/rigid_body.hpp"

namespace jointdyn::analysis {

struct JointLimits {
  double min_rad = -3.14159265358979323846;  //!< [rad]
  double max_rad = 3.14159265358979323846;   //!< [rad]
  bool periodic = false;  //!< no range to keep to (a continuous joint): searched over one period from min_rad
  //! True when the search may use one period: periodic, or a range of 2 pi or more.
  bool one_period() const { return periodic || max_rad - min_rad >= 2.0 * 3.14159265358979323846; }
};

enum class WorkspaceMethod {
  Auto,    //!< Grid when grid^(joints searched) <= evaluations (small arms: as before), else Search
  Search,  //!< Halton sample plus local refinement within a budget of evaluations (default)
  Grid,    //!< a full grid of `grid` points per joint plus compass refinement (small arms)
};
const char* to_string(WorkspaceMethod m);

struct WorkspaceOptions {
  WorkspaceMethod method = WorkspaceMethod::Auto;
  long evaluations = 200000;  //!< Search: total budget of evaluations (M and g at one pose), >= 1000
  int starts = 4;             //!< Search: refinements per extreme from distinct sample points (1..32)
  int grid = 73;              //!< Grid: points per joint over its range, ends included (>= 2)
  bool refine = true;         //!< refine each extreme past the sample or grid
  bool IsValid(std::string* error) const;
};

//! How one extreme was confirmed: its refinements from distinct starts, and how many agreed.
struct ExtremeCheck {
  int refinements = 0;  //!< local searches run (distinct starts; fewer when the sample had fewer apart)
  int agreeing = 0;     //!< of those, the ones ending within 1e-6 relative of the best
  double gain = 0.0;    //!< (best refined - best sample) / |best refined|: what refinement added (>= 0)
};

//! One joint's link-inertia range over the workspace, where it is reached.
struct LinkInertiaRange {
  std::string name;
  double min_kg_m2 = std::numeric_limits<double>::quiet_NaN();  //!< min over q of M_ii(q) [kg m^2]
  double max_kg_m2 = std::numeric_limits<double>::quiet_NaN();  //!< max over q of M_ii(q) [kg m^2]
  Eigen::VectorXd q_at_min, q_at_max;                           //!< [rad], every joint
};

struct JointWorkspace {
  LinkInertiaRange link;                                            //!< M_ii range (links only)
  double reflected_inertia_min_kg_m2 = std::numeric_limits<double>::quiet_NaN();  //!< n Jm + min M_ii / n
  double reflected_inertia_max_kg_m2 = std::numeric_limits<double>::quiet_NaN();  //!< n Jm + max M_ii / n
  double gravity_max_abs_Nm = std::numeric_limits<double>::quiet_NaN();           //!< max |g_i(q)| [N m]
  Eigen::VectorXd q_at_gravity_max;
  double coupling_max = std::numeric_limits<double>::quiet_NaN();  //!< max_j!=i |M_ij| / M_ii (rotors in M)
  Eigen::VectorXd q_at_coupling_max;
  //! Confirmation of the four extremes: link min, link max, gravity max, coupling max (Search only).
  ExtremeCheck check_link_min, check_link_max, check_gravity_max, check_coupling_max;
};

struct WorkspaceSummary {
  WorkspaceMethod method = WorkspaceMethod::Search;  //!< the method used (Auto resolved)
  std::vector<JointWorkspace> joints;
  std::vector<int> grid_joints;  //!< the joints searched over (0-based), grid or sample
  long evaluations = 0;          //!< M and g evaluations, sample or grid plus refinement
  long sample_evaluations = 0;   //!< of those, the sample's or the grid's
  //! Search: every extreme's refinements agreeing from at least two distinct starts.
  bool confirmed = false;
  int extremes_confirmed = 0;    //!< Search: extremes with agreeing >= 2 (of 4 per joint)
};

//! The joints a search or grid runs over (0-based), as described above.
std::vector<int> searched_joints(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits);
//! The method a request resolves to (Auto: Grid when grid^(joints searched) <= evaluations).
WorkspaceMethod resolved_method(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits,
                                const WorkspaceOptions& options);
//! Evaluations a request will take before refinement: grid^(joints searched) for Grid (saturates
//! at LONG_MAX), the sample for Search. The joints searched as arm_workspace() picks them.
long planned_evaluations(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits,
                         const WorkspaceOptions& options);

//! Rotor terms of the joints: the armature n^2 Jm per joint (link side) and the gear ratio n.
struct JointDrive {
  std::string name;
  double rotor_inertia_kg_m2 = 0.0;  //!< armature n^2 Jm [kg m^2] (model::armature_kg_m2)
  double motor_inertia_kg_m2 = 0.0;  //!< Jm [kg m^2]
  double gear_ratio = 1.0;           //!< n
};

//! The workspace table of any RigidBodyDynamics with these limits and drives (one each per joint).
WorkspaceSummary arm_workspace(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits,
                               const std::vector<JointDrive>& drives, const WorkspaceOptions& options = {});
//! The same for an ArmModel (limits from its segments, drives from its motors; KDL dynamics).
WorkspaceSummary arm_workspace(const model::ArmModel& arm, const WorkspaceOptions& options = {});

//! Each joint's link-inertia range over the workspace: min and max of M_ii(q) [kg m^2] (links
//! only, no rotor) over the joint limits, with the poses, searched and refined as above. This is
//! the range a joint's design must hold for (`design --robust workspace`); the joint model's
//! link_inertia_kg_m2 (Jl) takes values in [min_kg_m2, max_kg_m2].
std::vector<LinkInertiaRange> link_inertia_ranges(const model::ArmModel& arm, const WorkspaceOptions& options = {});

//! Limits and drives of an ArmModel's moving joints, base to tip (a joint without a range,
//! ArmSegment::limited false, is periodic).
std::vector<JointLimits> joint_limits(const model::ArmModel& arm);
std::vector<JointDrive> joint_drives(const model::ArmModel& arm);

//! M_ii (links only) on a grid over one or two other joints (`axes`, 0-based), the remaining
//! joints at `q_rest`: values(r, c) at q[axes[0]] = grid r, q[axes[1]] = grid c (one column when
//! axes has one joint). For the workspace maps.
struct InertiaMap {
  int joint = 0;
  std::vector<int> axes;
  std::vector<double> q0_rad, q1_rad;  //!< grid values of axes[0], axes[1]
  Eigen::MatrixXd values_kg_m2;
};
InertiaMap inertia_map(const model::RigidBodyDynamics& dyn, const std::vector<JointLimits>& limits, int joint,
                       const std::vector<int>& axes, const Eigen::VectorXd& q_rest, int grid);

}  // namespace jointdyn::analysis
