// jointdyn/io/config/design_config.hpp: the `design:` section of a config (keys in configs/README.md,
// "design"), and writing a designed joint or arm back as a loadable config (DESIGN.yaml).
//
//   design:
//     vary:                      # decision variables, searched in log10 space: NAME: [lo, hi]
//       B: [1.0e-5, 10]          #   B total link-side damping [N m s/rad]; n gear ratio; also J R L Kt Ke Jm Bm Jl Bl
//       n: [1, 100]
//     gear_ratios: [5, 10, 20]   # optional: n restricted to these (enumerated)
//     objective: peak:paper      # peak:paper | peak:kv | peak:band | crossover | bandwidth
//     preset: classic            # classic (GM >= 6 dB, PM >= 45 deg, stable) | paper (PM deg > GM dB)
//     constraints: {min_gm_dB: 6, min_pm_deg: 45, min_peak_dB: 20, paper_rule: false,
//                   closed_loop_stable: true, crossover_band_rad_s: [1, 100]}
//     algorithm: {global: isres, local: cobyla, seed: 1, global_max_evals: 0, local_max_evals: 0,
//                 xtol_log10: 1.0e-10}
//     verify_grid: 0             # N: also search an N^d log grid (proof mode)
//
// Without a design: section: vary B in [1e-5, 10] with n fixed at the config's value, objective
// peak:<analysis.peak_definition>, preset classic.
//
// What is free, one rule for every front end (the CLI's --vary, the design: section, Python's
// vary=): when any variable is named (design.vary, design.gear_ratios or --vary, all of them
// together), exactly the named ones are free and every other joint parameter stays at its config
// value; a --vary box replaces the section's box of the same name. With none named, the default
// set (B in [1e-5, 10]) is free.
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "design/design_problem.hpp"
#include "design/optimize.hpp"
#include "design/robust.hpp"
#include "io/config/model_config.hpp"

namespace jointdyn::io {

struct DesignSettings {
  std::vector<design::Variable> variables;  //!< B first when varied, then n, then the others
  std::vector<std::string> variable_where;  //!< file:line of each variable (or "default" / "cli (--vary)")
  bool variables_named = false;             //!< the user named the free set (else: the default set)
  std::string objective;                    //!< a design::objective_names() entry
  design::ConstraintSettings constraints;
  design::DesignOptions options;
  std::string where;                        //!< the design: section's location (or the file)
  // Robust design (design/robust.hpp): any of these makes the design robust.
  std::vector<design::ParamRange> ranges;   //!< --range NAME=LO:HI (joint parameters, a box)
  bool robust_workspace = false;            //!< --robust workspace: each arm joint over its link-inertia range
  double robust_fit_sigma = std::numeric_limits<double>::quiet_NaN();  //!< --robust fit:K (NaN: off)
  design::RobustOptions robust;             //!< check points, seed, scan
  bool is_robust() const { return !ranges.empty() || robust_workspace || !std::isnan(robust_fit_sigma); }
};

//! Defaults from the model config, then the file's design: section (if any). Records every
//! value's origin in cfg->sources. Throws InputError at the offending key.
DesignSettings load_design_settings(const std::string& path, ModelConfig* cfg);

//! Defaults only (no file): vary B in [1e-5, 10], objective from the analysis settings.
DesignSettings default_design_settings(const ModelConfig& cfg);

//! Parse a --vary value: "B=1e-5:10" (log box) or "n=5,10,20" (available values). Replaces the
//! variable of that name or adds it; the first variable named replaces the default set (the rule
//! above). Throws InputError naming the flag.
void apply_vary(const std::string& text, DesignSettings* s, ConfigSources* sources);

//! Parse a --range value "J=LO:HI" (a joint parameter's short name, 0 <= LO <= HI < inf, LO > 0
//! for a parameter that must be > 0). Replaces the range of that name or adds it.
void apply_range(const std::string& text, DesignSettings* s, ConfigSources* sources);
//! Parse a --robust value: "workspace", "fit:K" or "workspace,fit:K" (K > 0 sigmas).
void apply_robust(const std::string& text, DesignSettings* s, ConfigSources* sources);

//! The design problem for joint `joint` of cfg, as `jointdyn design` builds it: the settings'
//! variables, objective and constraints (classic takes analysis.min_gm_dB / min_pm_deg unless
//! overridden), the analysis band and peak options, and the analysis: loop settings (delay and
//! output included). Throws InputError(s.where, ...) for an unknown objective or bad constraints.
design::DesignProblem make_design_problem(const DesignSettings& s, const ModelConfig& cfg, size_t joint);

//! A rigid-body arm config (arm.urdf / arm.dh, read by load_arm_config) with the designed values:
//! the source file's YAML with each designed joint's `fields` (short names, model::joint_fields())
//! set in its arm.joints entry, and a relative arm.urdf path rewritten relative to out_path, so that
//! `jointdyn arm OUT --simulate`, `arm OUT --workspace` and `design OUT` read the designed arm back.
//! header: comment lines without '#'. The loop the design was made for goes with it: loop.sample_rate_hz
//! and loop.computation_delay_samples as analysis.sample_rate_hz / computation_delay_samples (0: the
//! keys removed, a continuous loop), and loop.feedforward as arm.feedforward (the task run's), so
//! `arm OUT --simulate` with the design's task reruns the certificate's run without further flags.
struct DesignedLoop {
  double sample_rate_hz = 0.0;
  int computation_delay_samples = 0;
  std::string feedforward = "none";
};
std::string designed_arm_config_yaml(const std::string& source_path, const std::string& out_path,
                                     const std::vector<model::JointParams>& joints,
                                     const std::vector<std::string>& fields, const std::vector<std::string>& header,
                                     const DesignedLoop& loop = {});

//! The config with the designed joints, as YAML that load_model_config reads back (so
//! `jointdyn margins DESIGN.yaml` checks the design). header: comment lines without '#'.
std::string designed_config_yaml(const ModelConfig& cfg, const std::vector<model::JointParams>& joints,
                                 const std::vector<std::string>& header);

}  // namespace jointdyn::io
