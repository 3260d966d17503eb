// jointdyn/pipeline/design_joints.hpp: `jointdyn design`'s search over the joints of a config:
// one design::DesignProblem per joint (io::make_design_problem from the settings), each optimized
// with the settings' options.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "design/optimize.hpp"
#include "io/config/design_config.hpp"
#include "io/config/model_config.hpp"

namespace jointdyn::pipeline {

struct JointDesign {
  size_t joint_index = 0;          //!< index into the config's joints
  design::DesignProblem problem;
  design::DesignSummary summary;
};

struct DesignRun {
  std::vector<JointDesign> joints;  //!< in the config's order
  //! Every joint has a feasible design (the command exits 0 and writes --out).
  bool all_ok() const;
};

//! Notes for the user while the search runs ("joint elbow: verify grid of 1e6 points...", or a
//! joint's failed status and message); the command prints them on stderr.
using DesignNoteFn = std::function<void(const std::string& note)>;

//! Points of the --verify-grid proof: points_per_axis^(continuous variables); 0 when off.
double verify_grid_points(const io::DesignSettings& settings);

//! Design every joint of cfg (or only the one named `joint`). InputError when the verify grid
//! is over 5e7 points or the joint is unknown; numerical outcomes are in each summary.
DesignRun design_joints(const io::DesignSettings& settings, const io::ModelConfig& cfg, const std::string& joint = "",
                        const DesignNoteFn& note = {});

}  // namespace jointdyn::pipeline
