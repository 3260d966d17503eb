// jointdyn/io/config/suite_measurement.hpp: what a suite dataset's config says beyond the fit (whose records
// and options pipeline::prepare_fit reads as `jointdyn fit` does): its analysis settings and whether
// it asks for a design.
#pragma once
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "identify/measurement.hpp"
#include "io/config/model_config.hpp"

namespace jointdyn::io {

struct SuiteInputs {
  bool wants_design = false;       //!< the config has a design: section
  ModelConfig analysis_config;     //!< analysis: settings (defaults when the config has none)
};

//! The config's design: and analysis: settings (defaults for config ""). InputError with file:line.
SuiteInputs load_suite_inputs(const std::string& config);

//! The config's data.files (resolved against its folder), for manifest entries without data:.
std::vector<std::string> suite_config_files(const std::string& config);

}  // namespace jointdyn::io
