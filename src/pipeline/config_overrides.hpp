// jointdyn/pipeline/config_overrides.hpp: the overrides every front end applies to a loaded config
// (CLI flags, Python keywords): analysis settings, the digital loop, --set of joint fields. CLI >
// YAML > defaults, each value's origin recorded in the config's sources. The CLI binds its flags to
// these structs; Python fills them from keywords; both then call the same functions.
#pragma once
#include <string>
#include <vector>

#include "io/config/model_config.hpp"

namespace jointdyn::io {
struct ArmConfig;  // io/config/arm_config.hpp
}

namespace jointdyn::pipeline {

//! Overrides of the config's analysis: section (--band, --peak, --peak-w-lo/hi, --min-gm/-pm).
struct AnalysisArgs {
  std::string band;            //!< LO:HI [rad/s]; "" = not given
  std::string peak;            //!< paper|kv|band; "" = not given
  double peak_w_lo = -1;       //!< [rad/s]; <= 0 = not given
  double peak_w_hi = -1;       //!< [rad/s]; <= 0 = not given
  double min_gm_dB = -1e300;   //!< < -1e299 = not given
  double min_pm_deg = -1e300;  //!< < -1e299 = not given
};
//! Apply the overrides that were given to cfg->analysis, recording "cli (--flag)" as origin.
void apply_analysis_args(const AnalysisArgs& a, io::ModelConfig* cfg);

//! The digital loop: analysis.sample_rate_hz and analysis.computation_delay_samples.
struct RateArgs {
  double rate_hz = -1.0;           //!< < 0: not given
  bool computation_delay = false;  //!< one sample of computation delay
};
//! Apply the given overrides to cfg->analysis (origin "cli (--rate)"); InputError for a computation
//! delay without a rate, or a delay that is not a whole number of samples.
void apply_rate_args(const RateArgs& r, io::ModelConfig* cfg);

//! Parse "LO:HI" (rad/s) into the margins band; InputError naming the flag on failure.
void parse_band(const std::string& text, const std::string& flag, analysis::MarginOptions* m);

//! Refuses (InputError naming flag) a joint parameter that would change nothing: a component
//! (Jm, Jl, Bm, Bl) of a joint whose config gives the total (J or B) that replaces it.
//! Only the joint named `joint` is checked when it is not empty (design --joint). The message names
//! cfg.path and suggests `example` with each '%' replaced by the total's name (e.g. "--param %").
void refuse_shadowed_component(const std::string& flag, const std::string& name, const io::ModelConfig& cfg,
                               const std::string& joint = "", const std::string& example = "--range %=LO:HI");

//! One --set KEY=VALUE applied to every joint of cfg, or JOINT.KEY=VALUE (e.g. joint2.gear_ratio=80)
//! to the one joint named so; validated, recorded under the field's key. A controller gain the
//! joint's controller does not have (Kd, Tf on a P joint; Ki on P or PD) is refused.
void apply_set(const std::string& kv, io::ModelConfig* cfg);
//! The same on a list of joints (a rigid-body arm's motors); sources keys are prefix + joint name +
//! "." + key ("arm.joints.joint2.gear_ratio"; "" = "joint.KEY"); shadow_check: the config whose
//! totals shadow components (nullptr = no check).
void apply_set(const std::string& kv, std::vector<model::JointParams>* joints, io::ConfigSources* sources,
               const std::string& prefix, const io::ModelConfig* shadow_check);

//! --controller p|pd|pid: every joint's controller (the joint key controller), recorded as
//! "cli (--controller)"; InputError for another word. "" changes nothing.
void apply_controller(const std::string& controller, io::ModelConfig* cfg);

//! The same on a list of joints, sources keys prefix + joint name + ".controller" ("" = "joint.").
void apply_controller(const std::string& controller, std::vector<model::JointParams>* joints, io::ConfigSources* sources,
                      const std::string& prefix);

//! A rigid-body arm config's overrides: --controller (when not "") then each --set KEY=VALUE or
//! JOINT.KEY=VALUE on its motors (sources "arm.joints.JOINT.KEY"), mirrored into the full chain's
//! motors (ArmConfig::full), so holding the held joints at other angles keeps them.
void apply_arm_overrides(const std::vector<std::string>& set, const std::string& controller, io::ArmConfig* arm);
//! io::load_arm_config, then apply_arm_overrides: what `arm`, `margins`, `design` and `report` read.
io::ArmConfig load_arm_with_overrides(const std::string& config, const std::vector<std::string>& set,
                                      const std::string& controller = "");

//! Load a joint or arm config, apply --controller (when not "") and then each --set KEY=VALUE
//! (so --set can give the gains of the controller chosen).
io::ModelConfig load_with_overrides(const std::string& config, const std::vector<std::string>& set,
                                    const std::string& controller = "");

}  // namespace jointdyn::pipeline
