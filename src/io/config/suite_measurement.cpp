// jointdyn/io/config/suite_measurement.cpp: a suite dataset's design and analysis settings.
#include "io/config/suite_measurement.hpp"

#include "core/error.hpp"
#include "io/config/fit_config.hpp"
#include "io/config/yaml_reader.hpp"

namespace jointdyn::io {

std::vector<std::string> suite_config_files(const std::string& config) {
  if (config.empty()) return {};
  return load_fit_config(config).files;
}

SuiteInputs load_suite_inputs(const std::string& config) {
  SuiteInputs in;
  if (config.empty()) return in;
  const YAML::Node root = load_yaml_file(config);
  in.wants_design = root["design"].IsDefined() && !root["design"].IsNull();
  if (root["joint"].IsDefined() || root["arm"].IsDefined()) in.analysis_config = load_model_config(config);
  return in;
}

}  // namespace jointdyn::io
