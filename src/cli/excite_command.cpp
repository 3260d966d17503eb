// jointdyn/cli/excite_command.cpp: `jointdyn excite ARM_CONFIG` - an exciting trajectory for
// identifying a rigid-body arm (pipeline::excite_arm; the method: design/arm_excitation.hpp).
#include <iostream>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "io/writers/output.hpp"
#include "pipeline/arm_identify.hpp"

namespace jointdyn::cli {
namespace {

struct ExciteArgs {
  pipeline::ArmExciteRequest request;
  std::string out;
  Format format = Format::Table;
};

int run_excite(const ExciteArgs& a) {
  const pipeline::ArmExciteRun run = pipeline::excite_arm(a.request);
  for (const auto& w : run.cfg.warnings) std::cerr << "warning: " << w << "\n";  // the arm config's (URDF inertias)
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, pipeline::arm_excite_csv(run));
  const design::ExcitationResult& r = run.result;
  if (a.format == Format::Json) {
    io::Json j = pipeline::arm_excite_json(run);
    j["warnings"] = run.cfg.warnings;  // what stderr got
    std::cout << io::dump_json(j) << "\n";
  } else {
    const std::string status = r.evaluation_limit ? "stopped at the evaluation limit (--evals " +
                                                        std::to_string(a.request.options.max_evals) + ")"
                                                  : r.ok ? "solved (" + r.message + ")" : "failed (" + r.message + ")";
    std::cout << "excite " << run.cfg.arm.name << ": " << status << ", condition number " << io::format_number(r.condition_number) << " (random start "
              << io::format_number(r.initial_condition_number) << "), " << r.evaluations << " evaluations\n";
  }
  outputs.commit();
  if (!a.out.empty()) std::cerr << "jointdyn excite: wrote " << a.out << "\n";
  return r.ok ? 0 : 1;
}

void add_excite_command(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<ExciteArgs>();
  CLI::App* sub = app.add_subcommand("excite", "Exciting trajectory for identifying a rigid-body arm (Fourier series)");
  sub->footer(
      "Per joint a periodic Fourier series q(t) = c + sum_l a_l/(l w) sin(l w t) - b_l/(l w) cos(l w t)\n"
      "(Swevers et al. 1997) at rest at both ends, inside 95 % of each joint's range and the speed and\n"
      "acceleration limits, minimising the condition number of the arm's base regressor (NLopt COBYLA from a\n"
      "seeded random start). The CSV (--out) has time_s and per joint <joint>_position_rad,\n"
      "<joint>_velocity_rad_s, <joint>_acceleration_rad_s2: a controller can play it; log the arm along it and\n"
      "identify with `jointdyn fit ARM_CONFIG --data LOG.csv`. When --evals runs out before COBYLA's tolerance\n"
      "it says \"stopped at the evaluation limit\" (JSON status max_evaluations, exit 0) and keeps the best found.\n"
      "Examples:\n"
      "  jointdyn excite configs/puma560.yaml --duration 10 --harmonics 5 --base-frequency 0.1 --out excite.csv\n"
      "  jointdyn excite configs/puma560.yaml --duration 20 --harmonics 4 --base-frequency 0.1 --max-velocity 1.5 --format json");
  sub->add_option("config,--config", a->request.config, "Rigid-body arm config (YAML with arm.urdf or arm.dh)")
      ->required()
      ->check(kExistingFile);
  sub->add_option("--duration", a->request.duration_s, "Length [s], a whole number of periods (default 10), e.g. --duration 20");
  sub->add_option("--harmonics", a->request.options.harmonics, "Harmonics per joint (default 5), e.g. --harmonics 4")
      ->check(CLI::Range(2, 50));
  sub->add_option("--base-frequency", a->request.base_frequency_Hz,
                  "Fundamental [Hz] (default 1 / duration), e.g. --base-frequency 0.1")
      ->check(kPositive);
  sub->add_option("--max-velocity", a->request.options.max_velocity_rad_s, "Speed limit [rad/s], every joint (default 1), e.g. --max-velocity 1.5")
      ->check(kPositive);
  sub->add_option("--max-acceleration", a->request.options.max_acceleration_rad_s2,
                  "Acceleration limit [rad/s^2], every joint (default 3), e.g. --max-acceleration 5")
      ->check(kPositive);
  sub->add_option("--rate", a->request.rate_Hz, "CSV rows per second (default 1000), e.g. --rate 500")->check(kPositive);
  sub->add_option("--evals", a->request.options.max_evals, "Objective evaluations at most (default 1500), e.g. --evals 500")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--seed", a->request.options.seed, "Seed of the random start (default 1), e.g. --seed 7");
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}};
  sub->add_option("--format", a->format, "Report on stdout: table (default) or json")->transform(choice_of(fmts));
  sub->add_option("--out", a->out, "Write the trajectory as CSV, e.g. --out excite.csv");
  sub->callback([a, exit_code]() { *exit_code = run_excite(*a); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(52, add_excite_command);
}  // namespace jointdyn::cli
