// jointdyn/io/suite_measurement.hpp: what one suite dataset feeds the fit: its records (from
// measurement CSVs), the fit options and analysis settings of its config, and whether the config
// asks for a design. The one place the suite touches the measurement and fit-config readers.
#pragma once
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "identify/measurement.hpp"
#include "io/model_config.hpp"

namespace jointdyn::io {

struct SuiteInputs {
  std::vector<identify::Measurement> records;
  std::vector<identify::FrequencyMeasurement> frf;
  identify::FitOptions fit;        //!< the config's fit: section over FitOptions defaults
  bool wants_design = false;       //!< the config has a design: section
  ModelConfig analysis_config;     //!< analysis: settings (defaults when the config has none)
};

//! Read the measurement CSVs and the optional config as `jointdyn fit` does: io::read_measurements
//! (time or frequency data by header; the config's data: block maps names and units) and
//! io::load_fit_config (identify: section; a joint: section gives start values and, with its
//! analysis: section, the design's settings). data empty: the config's data.files.
//! InputError with file:line on bad input.
SuiteInputs load_suite_inputs(const std::vector<std::string>& data, const std::string& config);

//! The config's data.files (resolved against its folder), for manifest entries without data:.
std::vector<std::string> suite_config_files(const std::string& config);

}  // namespace jointdyn::io
