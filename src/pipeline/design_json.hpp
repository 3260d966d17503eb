// jointdyn/pipeline/design_json.hpp: one joint's design result as JSON, the keys of
// `jointdyn design --format json` ("joints" entries). Shared by the CLI and the Python module.
#pragma once
#include <string>

#include "io/config/design_config.hpp"
#include "io/writers/output.hpp"
#include "pipeline/design_joints.hpp"

namespace jointdyn::pipeline {

//! {"name", "design" {B, n, Kp, ...}, "objective" {name, value, unit, sense}, "constraints" [...],
//! "active_constraints" [names], "inertia_matching_n" (sqrt(Jl/Jm) or null), "variables" [{name,
//! lo, hi, at_bound, bound_side "lower"|"upper"|""}], "evaluations", "status", "message", "preset", "variables", "margins", "stages", "seed",
//! "xtol_log10", "wall_time_s", "start", "verify_grid" (with --verify-grid), "figures" {Kv_per_s,
//! bandwidth_rad_s, crossover_rad_s}: what to rank designs by (design_ranking)}. "design" also holds
//! the controller's "controller", "Kd", "Tf" (PD, PID) and "Ki" (PID).
io::Json design_json(const JointDesign& r, const io::DesignSettings& ds);
//! Kv [1/s], closed-loop bandwidth and gain crossover [rad/s] of the designed loop (the start
//! design when the search found none).
analysis::RankingFigures design_ranking(const JointDesign& r);
//! "dB" for a peak:* objective, "rad/s" for crossover and bandwidth.
std::string objective_unit(const std::string& objective_name);

//! What a design constraint measures, with its unit (for tables), e.g. "gain margin [dB]".
std::string constraint_text(const std::string& constraint_name);

}  // namespace jointdyn::pipeline
