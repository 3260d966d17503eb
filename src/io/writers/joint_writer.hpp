// jointdyn/io/writers/joint_writer.hpp: the one writer of a joint as YAML (the keys of a `joint:`
// section, configs/README.md), used for DESIGN.yaml, FIT.yaml and simulate's truth file, so
// every field of model::joint_fields() and back_emf_convention is written the same way and
// load_model_config reads it back to the same JointParams.
#pragma once
#include <functional>
#include <string>

#include "model/joint.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::io {

struct JointYamlOptions {
  int indent = 2;          //!< spaces before each key
  bool write_name = true;  //!< the `name:` line first
  //! An arm joint: the inertia is always written as motor_inertia_kg_m2 (an arm takes no total J)
  //! and link_inertia_kg_m2 only when link_inertia_given (otherwise it comes from the geometry).
  bool arm_joint = false;
  bool link_inertia_given = false;
  //! A trailing comment for a field's line (without '#'; "" for none), e.g. a fit's 1-sigma.
  std::function<std::string(const model::JointField&)> comment;
};

//! The joint's keys, one "key: value" line each, in table order. A given total (J or B not NaN)
//! is written instead of its components, as the reader requires ("give either ..., not both");
//! numbers are written to round trip exactly (".nan"/".inf" for non-finite values). The controller
//! and its gains (Kd, Tf with PD/PID, Ki with PID) are written only when the controller is not P
//! (model::field_applies), so a P joint's YAML is what it was before controllers existed.
std::string joint_yaml(const model::JointParams& p, const JointYamlOptions& o = {});

//! A YAML double-quoted string ("a \"b\"").
std::string yaml_quoted(const std::string& s);
//! A number as YAML: shortest round-trip digits, ".nan", ".inf", "-.inf".
std::string yaml_number(double v);

}  // namespace jointdyn::io
