// jointdyn/io/suite_measurement.cpp: the suite reads data and fit settings exactly as `jointdyn fit`
// does (io/measurement.hpp, io/fit_config.hpp), so a dataset scores the same in both.
#include "io/suite_measurement.hpp"

#include "core/error.hpp"
#include "io/fit_config.hpp"
#include "io/measurement.hpp"
#include "io/yaml_reader.hpp"

namespace jointdyn::io {

std::vector<std::string> suite_config_files(const std::string& config) {
  if (config.empty()) return {};
  return load_fit_config(config).files;
}

SuiteInputs load_suite_inputs(const std::vector<std::string>& data, const std::string& config) {
  SuiteInputs in;
  const FitConfig fc = load_fit_config(config);  // defaults when config is ""
  const std::vector<std::string>& files = data.empty() ? fc.files : data;
  if (files.empty())
    throw InputError(config, "no data: the dataset names no CSV and the config has no data.files");
  LoadedData d = read_measurements(files, fc.data);
  for (auto& m : d.time) {
    m.position_noise_rad = fc.position_noise_rad;
    m.velocity_noise_rad_s = fc.velocity_noise_rad_s;
    m.current_noise_A = fc.current_noise_A;
  }
  in.records = std::move(d.time);
  in.frf = std::move(d.frequency);
  in.fit = fc.options;
  if (config.empty()) return in;
  const YAML::Node root = load_yaml_file(config);
  in.wants_design = root["design"].IsDefined() && !root["design"].IsNull();
  if (root["joint"].IsDefined() || root["arm"].IsDefined()) in.analysis_config = load_model_config(config);
  return in;
}

}  // namespace jointdyn::io
