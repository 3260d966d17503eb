// jointdyn/cli/design_outputs.hpp: the files `jointdyn design` writes: --out (the designed joint or
// arm as a config, with the header that says how to check it, or the JSON report), --plot (the
// design maps and, with a task, each joint's speed-torque plane and current) and the CSV table.
#pragma once
#include <string>
#include <vector>

#include "core/display_units.hpp"
#include "io/writers/output.hpp"
#include "pipeline/design_joints.hpp"
#include "pipeline/design_prep.hpp"

namespace jointdyn::cli {

//! --plot: per joint the report's design map (pipeline/figures.hpp: the objective over the (B, n) log
//! box or along one variable, feasible region and optimum marked; maps: a nominal design), then with
//! a task each joint's speed-torque plane and current over the certificate's run. Staged in
//! *outputs; false with *error when gnuplot is missing or fails.
bool draw_map(const std::vector<pipeline::JointDesign>& runs, const pipeline::DesignOutcome& o, bool maps,
              const std::string& path, const units::DisplayUnits& shown, io::OutputSet* outputs, std::string* error);

//! --out: the designed model as a config (loadable by margins; a rigid-body arm config that `arm
//! --simulate` reads, with the loop it was certified in and the command that reruns its task) or,
//! for *.json, json_text. Staged in *outputs.
void write_design(const std::string& o, const pipeline::DesignInputs& in, const pipeline::DesignOutcome& outcome,
                  const std::string& json_text, io::OutputSet* outputs);

//! --format csv: one row per joint (status, objective, B, n, evaluations, margins, time).
std::string csv_text(const pipeline::DesignRun& run);

}  // namespace jointdyn::cli
