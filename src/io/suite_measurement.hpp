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

//! Read the measurement CSVs (columns time_s, voltage_V and any of position_rad, velocity_rad_s,
//! current_A) and the optional config (fit:, design:, analysis: sections; a joint: section is
//! allowed and ignored: the fit starts from the data). InputError with file:line on bad input.
SuiteInputs load_suite_inputs(const std::vector<std::string>& data, const std::string& config);

//! One measurement CSV as a record.
identify::Measurement read_suite_record(const std::string& path);

}  // namespace jointdyn::io
