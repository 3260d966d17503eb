// jointdyn/cli/simulate_command.cpp: `jointdyn simulate` - synthetic measurement CSVs (exact ZOH,
// seeded sensor noise, encoder quantisation) with a truth file, or a frequency-response CSV.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <sstream>

#include "analysis/frequency_response.hpp"
#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "identify/excitation.hpp"
#include "io/csv_table.hpp"
#include "io/joint_writer.hpp"
#include "io/output.hpp"
#include "io/text.hpp"

namespace jointdyn::cli {
namespace {

struct SimulateArgs {
  CommonArgs common;  // config, --set, --print-config (--format/--out unused: --out is the CSV)
  std::string joint;
  std::string input = "step";
  double duration_s = 1.0, dt_s = 1e-4, amplitude_V = 1.0, offset_V = 0.0, step_time_s = 0.0;
  double bit_s = 0.01;
  int order = 10;
  double f0_hz = 0.1, f1_hz = 50.0;
  int points = 60;
  double noise_position = 0, noise_velocity = 0, noise_current = 0;
  double noise_db = 0, noise_phase_deg = 0;
  int quantize = 0;
  long seed = 1;
  std::string channels = "position,current";
  std::string frf_output = "position";
  std::string truth;
};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string truth_yaml(const model::JointParams& p, const SimulateArgs& a, const std::string& csv) {
  std::ostringstream o;
  o << "# Truth of " << csv << ", written by `jointdyn simulate` (a joint config: margins/fit compare)\n";
  // The link-side totals J and B, as a fit states them, with every other field and the convention.
  o << "joint:\n" << io::joint_yaml(model::link_side_totals(p));
  o << "meta:\n  data: " << io::yaml_quoted(csv) << "\n  model_config: " << io::yaml_quoted(a.common.config)
    << "\n  input: " << a.input << "\n";
  if (a.input == "frf") {
    o << "  output: " << a.frf_output << "\n  f0_hz: " << num(a.f0_hz) << "\n  f1_hz: " << num(a.f1_hz)
      << "\n  points: " << a.points << "\n  noise_db: " << num(a.noise_db) << "\n  noise_phase_deg: " << num(a.noise_phase_deg) << "\n";
  } else {
    o << "  duration_s: " << num(a.duration_s) << "\n  dt_s: " << num(a.dt_s) << "\n  amplitude_V: " << num(a.amplitude_V)
      << "\n  offset_V: " << num(a.offset_V) << "\n  channels: [" << a.channels << "]\n  noise_position_rad: "
      << num(a.noise_position) << "\n  noise_velocity_rad_s: " << num(a.noise_velocity) << "\n  noise_current_A: "
      << num(a.noise_current) << "\n  quantize_counts_per_rev: " << a.quantize << "\n";
    if (a.input == "prbs") o << "  prbs_bit_s: " << num(a.bit_s) << "\n  prbs_order: " << a.order << "\n";
    if (a.input == "chirp") o << "  chirp_f0_hz: " << num(a.f0_hz) << "\n  chirp_f1_hz: " << num(a.f1_hz) << "\n";
  }
  o << "  seed: " << a.seed << "\n";
  return o.str();
}

int run_simulate(const SimulateArgs& a) {
  if (a.common.config.empty())
    throw InputError("", "simulate needs a model: a joint config or a FIT.yaml (e.g. configs/paper_joint1.yaml)");
  io::ModelConfig cfg = load_with_overrides(a.common);
  const size_t j = a.joint.empty() ? 0 : cfg.joint_index(a.joint);
  if (a.joint.empty() && cfg.joints.size() > 1)
    throw InputError(a.common.config, "an arm has several joints; pick one with --joint (" + cfg.joints[0].name + ", ...)");
  const model::JointParams p = cfg.joints[j];
  if (a.common.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  std::vector<std::vector<std::string>> rows;
  if (a.input == "frf") {
    if (!(a.f0_hz > 0 && a.f1_hz > a.f0_hz)) throw InputError("--f0/--f1", "need 0 < f0 < f1 (Hz)");
    if (a.points < 3) throw InputError("--points", "need at least 3 frequencies");
    const model::Lumped<double> m = model::lump(p);
    const model::TransferFunction g = a.frf_output == "velocity" ? model::voltage_to_velocity(m)
                                      : a.frf_output == "current" ? model::voltage_to_current(m)
                                                                  : model::voltage_to_position(m);
    const auto w = analysis::log_grid(a.f0_hz * units::kRadPerSecPerHz, a.f1_hz * units::kRadPerSecPerHz, a.points);
    const auto fr = analysis::frequency_response(g, w);
    std::mt19937_64 rng(static_cast<uint64_t>(a.seed));
    std::normal_distribution<double> gn(0.0, 1.0);
    rows.push_back({"frequency_hz", "magnitude_db", "phase_deg"});
    for (const auto& pt : fr)
      rows.push_back({num(pt.w_rad_s / units::kRadPerSecPerHz), num(pt.magnitude_dB + a.noise_db * gn(rng)),
                      num(pt.phase_deg + a.noise_phase_deg * gn(rng))});
  } else {
    std::vector<double> t, V;
    identify::ExcitationOptions e;
    if (a.input == "step" || a.input == "prbs" || a.input == "chirp") {
      e.kind = a.input == "step" ? identify::InputKind::Step : a.input == "prbs" ? identify::InputKind::Prbs
                                                                                 : identify::InputKind::Chirp;
      e.duration_s = a.duration_s;
      e.dt_s = a.dt_s;
      e.amplitude_V = a.amplitude_V;
      e.offset_V = a.offset_V;
      e.step_time_s = a.step_time_s;
      e.prbs_bit_s = a.bit_s;
      e.prbs_order = a.order;
      e.chirp_f0_hz = a.f0_hz;
      e.chirp_f1_hz = a.f1_hz;
      std::string err;
      if (!e.IsValid(&err)) throw InputError("--input " + a.input, err);
      t = identify::time_grid(e.duration_s, e.dt_s);
      V = identify::excitation(t, e);
    } else {
      const io::CsvTable tab = io::read_csv(a.input);
      int ct = tab.find("time_s"), cv = tab.find("voltage_V");
      if (ct < 0) ct = tab.find("time");
      if (cv < 0) cv = tab.find("voltage");
      if (ct < 0 || cv < 0)
        throw InputError(location(a.input, 1), "an input file needs columns time_s and voltage_V");
      t = tab.columns[static_cast<size_t>(ct)];
      V = tab.columns[static_cast<size_t>(cv)];
      if (t.size() < 2) throw InputError(tab.where(0), "an input file needs at least 2 rows");
      for (size_t k = 1; k < t.size(); ++k)
        if (!(t[k] > t[k - 1])) throw InputError(tab.where(k), "column 'time_s': time must be strictly increasing");
    }
    identify::SensorOptions s;
    s.position_noise_rad = a.noise_position;
    s.velocity_noise_rad_s = a.noise_velocity;
    s.current_noise_A = a.noise_current;
    s.counts_per_rev = a.quantize;
    s.seed = static_cast<unsigned>(a.seed);
    s.position = s.velocity = s.current = false;
    for (const auto& ch : io::split(a.channels, ',')) {
      if (ch == "position") s.position = true;
      else if (ch == "velocity") s.velocity = true;
      else if (ch == "current") s.current = true;
      else throw InputError("--channels " + a.channels, "unknown channel '" + ch + "'; use position, velocity, current");
    }
    if (!s.position && !s.velocity && !s.current) throw InputError("--channels", "give at least one channel");
    const identify::Measurement m = identify::synthesize(p, t, V, s);
    std::vector<std::string> hdr{"time_s", "voltage_V"};
    if (s.position) hdr.push_back("position_rad");
    if (s.velocity) hdr.push_back("velocity_rad_s");
    if (s.current) hdr.push_back("current_A");
    rows.push_back(hdr);
    for (size_t k = 0; k < t.size(); ++k) {
      std::vector<std::string> r{num(t[k]), num(V[k])};
      if (s.position) r.push_back(num(m.position_rad[k]));
      if (s.velocity) r.push_back(num(m.velocity_rad_s[k]));
      if (s.current) r.push_back(num(m.current_A[k]));
      rows.push_back(r);
    }
  }
  std::string csv;
  for (const auto& r : rows) {
    for (size_t c = 0; c < r.size(); ++c) csv += (c ? "," : "") + r[c];
    csv += "\n";
  }
  if (a.common.out.empty()) {
    std::cout << csv;
    return 0;
  }
  std::string truth = a.truth;
  if (truth.empty()) {
    truth = a.common.out;
    if (truth.size() > 4 && truth.substr(truth.size() - 4) == ".csv") truth = truth.substr(0, truth.size() - 4);
    truth += ".truth.yaml";
  }
  std::string base = a.common.out;
  const auto slash = base.find_last_of('/');
  if (slash != std::string::npos) base = base.substr(slash + 1);
  // The CSV and its truth file are committed together or not at all.
  io::OutputSet outputs;
  outputs.stage(a.common.out, csv);
  outputs.stage(truth, truth_yaml(p, a, base));
  outputs.commit();
  std::cerr << "simulate: wrote " << a.common.out << " (" << rows.size() - 1 << " rows) and " << truth << "\n";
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
      "Examples:\n"
      "  jointdyn simulate configs/paper_joint1.yaml --input step --amplitude 12 --duration 1 --dt 1e-4 --out step.csv\n"
      "  jointdyn simulate configs/paper_joint2.yaml --input prbs --bit 0.01 --noise-position 1e-4 --noise-current 1e-3 --seed 3 --out prbs.csv\n"
      "  jointdyn fit --data datasets/servo_prbs.csv --out FIT.yaml\n"
      "  jointdyn simulate FIT.yaml --input chirp --f0 0.5 --f1 100 --quantize 4096 --out chirp.csv\n"
      "  jointdyn simulate configs/paper_joint1.yaml --input frf --f0 0.1 --f1 500 --points 80 --out frf.csv");
  sub->add_option("config,--config", a->common.config, "Joint config or FIT.yaml")->check(CLI::ExistingFile);
  sub->add_option("--set", a->common.set, "Override a joint parameter, KEY=VALUE (repeatable)");
  sub->add_flag("--print-config", a->common.print_config, "Print the effective model with origins and exit");
  sub->add_option("--joint", a->joint, "Joint of an arm config");
  sub->add_option("--input", a->input, "step, prbs, chirp, frf, or a CSV with time_s and voltage_V columns");
  sub->add_option("--duration", a->duration_s, "Record length [s] (default 1)")->check(CLI::PositiveNumber);
  sub->add_option("--dt", a->dt_s, "Sample period [s] (default 1e-4)")->check(CLI::PositiveNumber);
  sub->add_option("--amplitude", a->amplitude_V, "Step height / PRBS +-level / chirp amplitude [V] (default 1)");
  sub->add_option("--offset", a->offset_V, "Added to the input [V] (default 0)");
  sub->add_option("--step-time", a->step_time_s, "Step instant [s] (default 0)")->check(CLI::NonNegativeNumber);
  sub->add_option("--bit", a->bit_s, "PRBS bit duration [s] (default 0.01)")->check(CLI::PositiveNumber);
  sub->add_option("--order", a->order, "PRBS LFSR order, period 2^order - 1 bits (default 10)")->check(CLI::Range(2, 16));
  sub->add_option("--f0", a->f0_hz, "Chirp / FRF start frequency [Hz] (default 0.1)")->check(CLI::PositiveNumber);
  sub->add_option("--f1", a->f1_hz, "Chirp / FRF end frequency [Hz] (default 50)")->check(CLI::PositiveNumber);
  sub->add_option("--points", a->points, "FRF points, log-spaced (default 60)");
  sub->add_option("--frf-output", a->frf_output, "FRF output: position (default), velocity, current")
      ->check(CLI::IsMember({"position", "velocity", "current"}));
  sub->add_option("--noise-position", a->noise_position, "Position noise std [rad]")->check(CLI::NonNegativeNumber);
  sub->add_option("--noise-velocity", a->noise_velocity, "Velocity noise std [rad/s]")->check(CLI::NonNegativeNumber);
  sub->add_option("--noise-current", a->noise_current, "Current noise std [A]")->check(CLI::NonNegativeNumber);
  sub->add_option("--noise-db", a->noise_db, "FRF magnitude noise std [dB]")->check(CLI::NonNegativeNumber);
  sub->add_option("--noise-phase", a->noise_phase_deg, "FRF phase noise std [deg]")->check(CLI::NonNegativeNumber);
  sub->add_option("--quantize", a->quantize, "Encoder counts per revolution (position quantised to 2 pi / counts)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--seed", a->seed, "Noise seed (default 1)")->check(CLI::NonNegativeNumber);
  sub->add_option("--channels", a->channels, "Channels written, comma-separated (default position,current)");
  sub->add_option("--out", a->common.out, "Write the CSV here (and the truth next to it); default: CSV to stdout");
  sub->add_option("--truth", a->truth, "Truth file (default: <out without .csv>.truth.yaml)");
  sub->callback([a, exit_code]() { *exit_code = run_simulate(*a); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(55, add_simulate_command);
}  // namespace jointdyn::cli
