// jointdyn/pipeline/fit_prep.hpp: the one preparation of a fit, for every front end (`jointdyn fit`,
// `jointdyn report`, the Python module): the config's data:/identify: (or experiment:) sections, the
// front end's settings over them (each with its origin), the records read, screened and given their
// noise levels, and the request identify::run_fit takes.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "identify/fit_request.hpp"
#include "identify/fit.hpp"
#include "io/config/config_sources.hpp"
#include "io/config/fit_config.hpp"
#include "io/writers/fit_writer.hpp"

namespace jointdyn::pipeline {

//! A front end's fit settings (the CLI's flags; Python's keywords): what is not given keeps the
//! config's value. Assignments are texts as the CLI takes them ("R=2.5", "B=1e-6:1").
struct FitSettings {
  std::string config;              //!< fit config (YAML) or "" (defaults)
  std::vector<std::string> data;   //!< record files; empty = the config's data.files
  std::vector<std::string> fix, initial, bound;
  bool untie_ke = false, estimate_x0 = false, estimate_offsets = false, remove_mean = false;
  bool coulomb = false, voltage_offset = false, dead_zone = false;
  int input_delay = -1, estimate_delay = -1;  //!< < 0: not given
  std::string loss;                           //!< "" = not given
  double loss_scale = -1;                     //!< <= 0: not given
  int starts = -1;                            //!< <= 0: not given
  long seed = -1;                             //!< < 0: not given
  double gear_ratio = -1;                     //!< <= 0: not given
  bool verbose = true;                        //!< the solver's progress on stderr
};

//! A request ready to run, what its reports need, and the settings with their origins.
struct PreparedFit {
  identify::FitRequest request;
  io::FitContext context;  //!< context.warnings: what the record screen found (channels dropped)
  io::ConfigSources sources;
  std::string where;  //!< the config (or "command line") for errors about the request
  bool mechanical() const { return request.family == identify::ModelFamily::Mechanical; }
};

using FitNoteFn = std::function<void(const std::string& note)>;

//! Prepare the fit of s: a current-, torque- or force-driven experiment config (IDIM-LS) or a
//! voltage-driven one (or none). settings_only: stop before reading any record (--print-config).
//! The request is valid (IsValid) unless settings_only. note (may be empty) gets one progress line.
//! Throws InputError naming the file, line and field for every bad setting or record.
PreparedFit prepare_fit(const FitSettings& s, bool settings_only = false, const FitNoteFn& note = {});

//! The joint-model settings of s that were given, by their flag names ("--fix", "--loss", ...): what
//! a fit that has no such model (a rigid-body arm's IDIM-WLS) refuses.
std::vector<std::string> given_joint_settings(const FitSettings& s);

//! Run a prepared fit (identify::run_fit of its request).
identify::FitResult run_fit(const PreparedFit& p);

//! The voltage-driven settings of s applied over a loaded fit config's options (the loss, fixed and
//! start values, bounds, motor terms, delay), each recorded in cfg->sources with its origin.
void apply_fit_settings(const FitSettings& s, io::FitConfig* cfg);

//! Records from elsewhere (Python's arrays) through the same screen and checks as files: each
//! record gets cfg's noise levels, channels holding one value are dropped (a warning) or refused.
PreparedFit prepare_fit_records(const io::FitConfig& cfg, std::vector<identify::Measurement> records,
                                io::FitContext context);

}  // namespace jointdyn::pipeline
