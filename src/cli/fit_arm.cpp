// jointdyn/cli/fit_arm.cpp: `jointdyn fit ARM_CONFIG --data LOG.csv` (see fit_arm.hpp).
#include "cli/fit_arm.hpp"

#include <iostream>

#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "pipeline/arm_identify.hpp"

namespace jointdyn::cli {

int run_arm_fit(const ArmFitArgs& a, const std::vector<std::string>& given) {
  if (!given.empty())
    throw InputError(given.front(), "does not apply to a rigid-body arm config (" + a.config +
                                        "); an arm fit takes --data, --cutoff-hz, --format table|json, --out, --arm-config");
  for (const std::string* o : {&a.out, &a.arm_config})
    if (!o->empty()) io::check_output_path(*o);
  pipeline::ArmFitRequest req;
  req.config = a.config;
  req.data = a.data;
  if (a.cutoff_hz > 0) req.cutoff_Hz = a.cutoff_hz;
  const pipeline::ArmFitRun run = pipeline::fit_arm_config(req);
  io::Json json = pipeline::arm_fit_json(run);
  if (!json.contains("warnings")) json["warnings"] = io::Json::array();  // every command's JSON has them; this prints none
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, io::dump_json(json) + "\n");
  if (!a.arm_config.empty() && run.consistent.ok) {
    const pipeline::ArmConfigFiles files = pipeline::consistent_arm_config(run, a.arm_config);
    outputs.stage(files.urdf_path, files.urdf);
    outputs.stage(a.arm_config, files.yaml);
  }
  std::cout << (a.json ? io::dump_json(json) + "\n" : pipeline::arm_fit_text(run));
  outputs.commit();
  if (!a.out.empty() && !a.quiet)
    std::cerr << "jointdyn fit: wrote " << a.out << " (validate it with `jointdyn validate " << a.out << " --data OTHER.csv`)\n";
  if (!a.arm_config.empty() && !run.consistent.ok) std::cerr << "jointdyn fit: no consistent set, " << a.arm_config << " not written\n";
  else if (!a.arm_config.empty() && !a.quiet) std::cerr << "jointdyn fit: wrote " << a.arm_config << " and its URDF\n";
  return pipeline::exit_code(run);
}

}  // namespace jointdyn::cli
