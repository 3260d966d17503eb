// jointdyn/python/arm_identify_module.cpp: the Python module's arm identification, as the CLI's
// `jointdyn fit ARM_CONFIG --data LOG.csv`, `jointdyn validate IDENTIFIED.json --data OTHER.csv` and
// `jointdyn excite ARM_CONFIG` (pipeline/arm_identify.hpp), with their JSON as dicts.
#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "pipeline/arm_identify.hpp"
#include "python/module_common.hpp"

namespace jointdyn::python {
namespace {

//! out= (when given): text written whole or not at all, as the CLI's --out.
void write_out(const std::string& path, const std::string& text) {
  if (path.empty()) return;
  io::OutputSet outputs;
  outputs.stage(path, text);
  outputs.commit();
}

}  // namespace

py::object fit_arm(const std::string& config, const py::object& data, const py::kwargs& kw) {
  const Options o("fit_arm", kw, {"cutoff_hz", "out"});
  pipeline::ArmFitRequest req;
  req.config = config;
  req.data = texts(data);
  if (req.data.empty()) throw InputError("--data", "give one log or more (data=\"log.csv\" or a list)");
  double cutoff = 0.0;
  if (o.get("cutoff_hz", &cutoff)) {
    if (!(cutoff > 0.0)) throw InputError("--cutoff-hz", "expected a cut-off > 0 [Hz]");
    req.cutoff_Hz = cutoff;
  }
  std::string out;
  o.get("out", &out);
  if (!out.empty()) io::check_output_path(out);
  pipeline::ArmFitRun run;
  {
    py::gil_scoped_release unlocked;
    run = pipeline::fit_arm_config(req);
  }
  io::Json j = pipeline::arm_fit_json(run);
  if (!j.contains("warnings")) j["warnings"] = io::Json::array();
  write_out(out, io::dump_json(j) + "\n");  // the file `validate_arm` (and `jointdyn validate`) reads
  return to_python(j);
}

py::object validate_arm(const std::string& identified, const py::object& data) {
  const pipeline::ArmValidateRun run = pipeline::validate_arm_identification(identified, texts(data));
  io::Json j = pipeline::arm_validate_json(run);
  if (!j.contains("warnings")) j["warnings"] = io::Json::array();  // as the CLI's JSON
  return to_python(j);
}

py::object excite(const std::string& config, const py::kwargs& kw) {
  const Options o("excite", kw, {"duration", "harmonics", "base_frequency", "max_velocity", "max_acceleration", "rate",
                                 "evals", "seed", "out"});
  pipeline::ArmExciteRequest req;
  req.config = config;
  o.get("duration", &req.duration_s);
  o.get("harmonics", &req.options.harmonics);
  o.get("base_frequency", &req.base_frequency_Hz);
  o.get("max_velocity", &req.options.max_velocity_rad_s);
  o.get("max_acceleration", &req.options.max_acceleration_rad_s2);
  o.get("rate", &req.rate_Hz);
  o.get("evals", &req.options.max_evals);
  o.get("seed", &req.options.seed);
  std::string out;
  o.get("out", &out);
  if (!out.empty()) io::check_output_path(out);
  pipeline::ArmExciteRun run;
  {
    py::gil_scoped_release unlocked;
    run = pipeline::excite_arm(req);
  }
  if (!out.empty()) write_out(out, pipeline::arm_excite_csv(run));
  io::Json j = pipeline::arm_excite_json(run);
  j["warnings"] = run.cfg.warnings;  // the arm config's (URDF inertias), as the CLI's JSON
  return to_python(j);
}

}  // namespace jointdyn::python
