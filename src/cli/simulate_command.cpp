// jointdyn/cli/simulate_command.cpp: `jointdyn simulate` - synthetic measurement CSVs (exact ZOH,
// seeded sensor noise, encoder quantisation) with a truth file, or a frequency-response CSV.
#include <iostream>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "io/data/simulation_files.hpp"
#include "pipeline/simulate.hpp"

namespace jointdyn::cli {
namespace {

struct SimulateArgs {
  CommonArgs common;  // config, --set, --print-config (--format/--out unused: --out is the CSV)
  std::string joint;
  pipeline::SimulateRequest request;  // every other flag
  std::string truth;
};

// The truth file's path: --truth, or <out without .csv>.truth.yaml.
std::string truth_path(const SimulateArgs& a) {
  if (!a.truth.empty()) return a.truth;
  std::string truth = a.common.out;
  if (truth.size() > 4 && truth.substr(truth.size() - 4) == ".csv") truth = truth.substr(0, truth.size() - 4);
  return truth + ".truth.yaml";
}

int run_simulate(const SimulateArgs& a) {
  if (a.common.config.empty())
    throw InputError("", "simulate needs a model: a joint config or a FIT.yaml (e.g. configs/paper_joint1.yaml)");
  io::ModelConfig cfg = load_with_overrides(a.common);
  const size_t j = a.joint.empty() ? 0 : cfg.joint_index(a.joint);
  if (a.joint.empty() && cfg.joints.size() > 1)
    throw InputError(a.common.config, "an arm has several joints; pick one with --joint (" + cfg.joints[0].name + ", ...)");
  if (a.common.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  const pipeline::SimulateResult r = pipeline::simulate(cfg.joints[j], a.request);
  const std::string csv = io::simulation_csv(r.header, r.columns);
  if (a.common.out.empty()) {
    std::cout << csv;
    return 0;
  }
  const std::string truth = truth_path(a);
  std::string base = a.common.out;
  const auto slash = base.find_last_of('/');
  if (slash != std::string::npos) base = base.substr(slash + 1);
  // The CSV and its truth file are committed together or not at all.
  io::OutputSet outputs;
  outputs.stage(a.common.out, csv);
  outputs.stage(truth, io::simulation_truth_yaml(r.truth, base, a.common.config, r.meta));
  outputs.commit();
  std::cerr << "simulate: wrote " << a.common.out << " (" << r.rows() << " rows) and " << truth << "\n";
  return 0;
}

void add_simulate_command(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "Synthetic measurement CSV (exact ZOH, sensor noise) with its truth file");
  sub->footer(
      "Simulate a joint (a config or a FIT.yaml) with the exact zero-order-hold model and write a measurement\n"
      "CSV (time_s, voltage_V, position_rad, velocity_rad_s, current_A) plus its truth file (a joint config\n"
      "next to it, <out>.truth.yaml). Optional seeded white sensor noise and encoder quantisation.\n"
      "--input frf writes a frequency-response CSV (frequency_hz, magnitude_db, phase_deg) instead.\n"
      "Real sensors and motors: --rest S (0 V at each end), --quantize-current A (ADC steps), --spikes N\n"
      "(glitches of --spike-size noise stds), --coulomb FC [N m], --voltage-offset V, --dead-zone V and\n"
      "--input-delay N [samples], the same terms `jointdyn fit --coulomb --voltage-offset --dead-zone\n"
      "--estimate-delay` fits (the truth file's meta: states them).\n"
      "Examples:\n"
      "  jointdyn simulate configs/paper_joint1.yaml --input step --amplitude 12 --duration 1 --dt 1e-4 --out step.csv\n"
      "  jointdyn simulate configs/paper_joint2.yaml --input prbs --bit 0.01 --noise-position 1e-4 --noise-current 1e-3 --seed 3 --out prbs.csv\n"
      "  jointdyn fit --data datasets/servo_prbs.csv --out FIT.yaml\n"
      "  jointdyn simulate FIT.yaml --input chirp --f0 0.5 --f1 100 --quantize 4096 --out chirp.csv\n"
      "  jointdyn simulate configs/paper_joint1.yaml --input frf --f0 0.1 --f1 500 --points 80 --out frf.csv");
  sub->add_option("config,--config", a->common.config, "Joint config or FIT.yaml")->check(kExistingFile);
  sub->add_option("--set", a->common.set, "Override a joint parameter, KEY=VALUE (repeatable)");
  sub->add_flag("--print-config", a->common.print_config, "Print the effective model with origins and exit");
  sub->add_option("--joint", a->joint, "Joint of an arm config");
  sub->add_option("--input", a->request.input, "step, prbs, chirp, frf, or a CSV with time_s and voltage_V columns");
  sub->add_option("--duration", a->request.duration_s, "Record length [s] (default 1)")->check(kPositive);
  sub->add_option("--dt", a->request.dt_s, "Sample period [s] (default 1e-4)")->check(kPositive);
  sub->add_option("--amplitude", a->request.amplitude_V, "Step height / PRBS +-level / chirp amplitude [V] (default 1)");
  sub->add_option("--offset", a->request.offset_V, "Added to the input [V] (default 0)");
  sub->add_option("--step-time", a->request.step_time_s, "Step instant [s] (default 0)")->check(kNonNegative);
  sub->add_option("--bit", a->request.prbs_bit_s, "PRBS bit duration [s] (default 0.01)")->check(kPositive);
  sub->add_option("--order", a->request.prbs_order, "PRBS LFSR order, period 2^order - 1 bits (default 10)")->check(CLI::Range(2, 16));
  sub->add_option("--f0", a->request.f0_hz, "Chirp / FRF start frequency [Hz] (default 0.1)")->check(kPositive);
  sub->add_option("--f1", a->request.f1_hz, "Chirp / FRF end frequency [Hz] (default 50)")->check(kPositive);
  std::vector<CLI::Option*> frf_only;  // refused unless --input frf: they would change nothing
  frf_only.push_back(sub->add_option("--points", a->request.frf_points, "FRF points, log-spaced (default 60)"));
  frf_only.push_back(sub->add_option("--frf-output", a->request.frf_output, "FRF output: position (default), velocity, current")
      ->check(CLI::IsMember({"position", "velocity", "current"})));
  sub->add_option("--noise-position", a->request.noise_position_rad, "Position noise std [rad]")->check(kNonNegative);
  sub->add_option("--noise-velocity", a->request.noise_velocity_rad_s, "Velocity noise std [rad/s]")->check(kNonNegative);
  sub->add_option("--noise-current", a->request.noise_current_A, "Current noise std [A]")->check(kNonNegative);
  frf_only.push_back(sub->add_option("--noise-db", a->request.noise_magnitude_dB, "FRF magnitude noise std [dB]")->check(kNonNegative));
  frf_only.push_back(sub->add_option("--noise-phase", a->request.noise_phase_deg, "FRF phase noise std [deg]")->check(kNonNegative));
  sub->add_option("--quantize", a->request.counts_per_rev, "Encoder counts per revolution (position quantised to 2 pi / counts)")
      ->check(kNonNegative);
  sub->add_option("--seed", a->request.seed, "Noise seed (default 1)")->check(kNonNegative);
  sub->add_option("--rest", a->request.rest_s, "Input 0 V for this long at each end of the record [s] (default 0)");
  sub->add_option("--quantize-current", a->request.current_step_A, "Current in ADC steps of this size [A], e.g. 0.01 (default: none)");
  sub->add_option("--spikes", a->request.spikes, "Glitches: this many samples get +-(spike size) (default 0)");
  sub->add_option("--spike-size", a->request.spike_sigmas, "Glitch size in noise stds or quantization steps (default 20)");
  sub->add_option("--coulomb", a->request.coulomb_Nm, "Coulomb friction Fc [N m]: load torque Fc sign(q') held per sample, sticks below Fc (default 0)");
  sub->add_option("--voltage-offset", a->request.voltage_offset_V, "Voltage the drive adds to the logged input [V] (default 0)");
  sub->add_option("--dead-zone", a->request.deadzone_V, "Voltage dead zone half width [V] (default 0)");
  sub->add_option("--input-delay", a->request.input_delay_samples, "Input delay [samples]: the joint sees V[k - N] (default 0)");
  sub->add_option("--channels", a->request.channels, "Channels written, comma-separated (default position,current)");
  sub->add_option("--out", a->common.out, "Write the CSV here (and the truth next to it); default: CSV to stdout");
  sub->add_option("--truth", a->truth, "Truth file (default: <out without .csv>.truth.yaml)");
  sub->callback([a, exit_code, frf_only]() {
    for (const CLI::Option* o : frf_only)
      if (o->count() > 0 && !a->request.is_frequency_response())
        throw InputError(o->get_name(), "applies to --input frf only (a frequency-response record); the time "
                                        "record of --input " + a->request.input + " has no use for it");
    *exit_code = run_simulate(*a);
  });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(55, add_simulate_command);
}  // namespace jointdyn::cli
