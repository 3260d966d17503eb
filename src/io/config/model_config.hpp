// jointdyn/io/config/model_config.hpp: joint and arm models, analysis settings and sweeps from YAML.
// Keys and units: configs/README.md. Every value keeps its file:line so that validate()
// failures found after parsing still point at the line.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/loop_spec.hpp"
#include "analysis/margins.hpp"
#include "analysis/peak_gain.hpp"
#include "io/config/config_sources.hpp"
#include "model/arm.hpp"
#include "model/drive.hpp"
#include "model/joint.hpp"
#include "model/transfer_function.hpp"

namespace jointdyn::io {

//! The config's analysis: section: the loop settings (analysis/loop_spec.hpp: output, dead time,
//! sampling) and the options of the figures computed on it.
struct AnalysisSettings : analysis::LoopSettings {
  analysis::PeakOptions peak;       //!< analysis.peak_definition, peak_w_lo_rad_s, peak_w_hi_rad_s
  analysis::MarginOptions margins;  //!< analysis.band_rad_s: [lo, hi]
  double min_gm_dB = 6.0;           //!< engineering verdict: GM >= this
  double min_pm_deg = 45.0;         //!< engineering verdict: PM >= this
};

struct SweepSettings {
  std::string param;           //!< "B", "J", "R", "L", "Kt", "Ke", "n" or a joint key
  std::vector<double> values;
  std::string where;           //!< file:line of the sweep section
};

struct ModelConfig {
  std::string path;
  std::vector<model::JointParams> joints;  //!< one for a joint config; three for an arm
  //! Per joint (parallel to joints): the drive's limits (supply_voltage_V, peak_current_A,
  //! continuous_current_A, max_motor_speed_rad_s), NaN where not given (unchecked);
  //! empty for a ModelConfig built in code (all unchecked).
  std::vector<model::DriveLimits> drives;
  //! Plausibility notes about the loaded values, never errors ("file:line: 'joint.peak_current_A' = ...").
  std::vector<std::string> warnings;
  std::optional<model::Arm> arm;
  AnalysisSettings analysis;
  std::optional<SweepSettings> sweep;
  ConfigSources sources;
  //! "joint.resistance_ohm" (or "arm.joints.base.resistance_ohm") -> "file:line:col"
  std::map<std::string, std::string> where;
  //! Index of the joint named `name`, or throws InputError listing the names.
  size_t joint_index(const std::string& name) const;
  //! Location of a joint's field (its line, or the joint section's line when defaulted).
  std::string where_field(size_t joint, const std::string& field) const;
};

//! Load a joint or arm config (also a fit result written by `jointdyn fit --out`).
//! Throws InputError for syntax errors, unknown keys, missing keys, unparsable or
//! non-physical values, each with file:line:col.
ModelConfig load_model_config(const std::string& path);

//! Top-level sections a config may hold. Sections other modules read are listed here too,
//! so that an unknown section is still reported with a hint.
const std::vector<std::string>& known_sections();

//! Check a joint (after CLI overrides) and throw at the offending field's location.
void validate_joint(const ModelConfig& cfg, size_t joint);

//! The loop of joint `joint` as the config closes it (its analysis: settings); its open loop is
//! analysis::open_loop(loop_spec(cfg, j)).
analysis::LoopSpec loop_spec(const ModelConfig& cfg, size_t joint);

//! Set a joint parameter by its short name (J, B, R, ..., model::joint_fields()) or YAML key;
//! false if unknown.
bool set_joint_param(model::JointParams* p, const std::string& name, double value);
//! Short names accepted by set_joint_param (model::joint_field_names()), for help texts.
const std::vector<std::string>& joint_param_names();
//! The short name or YAML key closest to a misspelt one ("" if none), for "did you mean".
std::string closest_joint_param(const std::string& word);

}  // namespace jointdyn::io
