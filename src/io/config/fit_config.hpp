// jointdyn/io/config/fit_config.hpp: the `data:` and `identify:` sections of a fit config (keys in
// datasets/README.md). A `joint:` section, when present, gives start values. Every value keeps
// its origin for --print-config.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "io/config/config_sources.hpp"
#include "io/data/measurement.hpp"
#include "model/joint.hpp"

namespace jointdyn::io {

struct FitConfig {
  std::string path;                    //!< "" when no config was given
  DataMapping data;
  std::vector<std::string> files;      //!< data.files, resolved against the config's folder
  double position_noise_rad = identify::kNaN;   //!< data.noise.position_rad (NaN: estimate)
  double velocity_noise_rad_s = identify::kNaN; //!< data.noise.velocity_rad_s
  double current_noise_A = identify::kNaN;      //!< data.noise.current_A
  identify::FitOptions options;
  std::string joint_name = "fitted";
  ConfigSources sources;
};

//! Defaults when path is empty. Throws InputError (file:line:col) for unknown keys, bad
//! values, unknown units or parameter names.
FitConfig load_fit_config(const std::string& path);

//! Record a FitOptions default set in sources (used when no config is given).
void note_fit_defaults(FitConfig* cfg);

//! Parse "NAME=VALUE" for --fix/--initial (NAME: J, B, R, L, Kt, Ke); InputError naming the flag.
std::pair<int, double> parse_param_assignment(const std::string& text, const std::string& flag);
//! NAME=VALUE for a motor term (Fc, offset, deadzone; case-insensitive): true with *term and
//! *value set; false when NAME is not a motor term. Throws InputError for a bad value (Fc and
//! deadzone >= 0, offset any finite number).
bool parse_motor_term_assignment(const std::string& text, const std::string& flag, int* term, double* value);
//! Parse "NAME=LO:HI" for --bound (either side may be empty).
void parse_param_bound(const std::string& text, const std::string& flag, identify::FitOptions* o);

}  // namespace jointdyn::io
