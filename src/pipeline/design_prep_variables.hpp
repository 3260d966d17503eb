// jointdyn/pipeline/design_prep_variables.hpp: what a design leaves free and what it fixes (issue 22
// item 8), the first lines of `jointdyn design`'s table and its JSON `free` / `fixed` arrays: each
// free variable with its box and where the box came from, and per joint each usual design variable
// (B, n, Kp and the controller's Kd, Ki) that is not free, with its value and origin (the config's
// file:line:col, --set, a fit, or the default). The rule deciding the free set is io/config/design_config.hpp's.
#pragma once
#include <string>
#include <vector>

#include "io/writers/output.hpp"
#include "pipeline/design_prep.hpp"

namespace jointdyn::pipeline {

struct FreeVariable {
  std::string name, unit;
  double lo = 0.0, hi = 0.0;
  std::vector<double> values;  //!< the available values (a list), else empty
  std::string from;            //!< "cli (--vary)", "configs/x.yaml:12:5" or "default"
};

struct FixedVariable {
  std::string joint, name, unit;
  double value = 0.0;
  std::string from;  //!< the value's origin; for a B reflected from Bm and Bl, both origins
};

struct DesignFreeSet {
  std::vector<FreeVariable> free;
  std::vector<FixedVariable> fixed;  //!< per designed joint, in the config's order
  bool name_joints = false;          //!< a config of several joints: each fixed line names its joint
  //! "  free        n in [1, 500] (cli (--vary)), ...\n  fixed       B = ... (origin), ...\n"; one fixed
  //! line per joint, named, in a config of several joints.
  std::string text() const;
  io::Json free_json() const;
  io::Json fixed_json() const;
};

//! The free set of in.ds and the fixed values of every designed joint (in.joint, or all).
DesignFreeSet design_free_set(const DesignInputs& in);

}  // namespace jointdyn::pipeline
