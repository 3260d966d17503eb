// jointdyn/cli/fit_command.cpp: `jointdyn fit` - identify J, B, R, L, Kt, Ke from recorded data.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "cli/fit_arm.hpp"
#include "cli/fit_presentation.hpp"
#include "cli/units_option.hpp"
#include "core/display_units.hpp"
#include "core/error.hpp"
#include "identify/fit.hpp"
#include "identify/fit_request.hpp"
#include "io/config/experiment_config.hpp"
#include "io/config/fit_config.hpp"
#include "io/writers/fit_writer.hpp"
#include "io/writers/fit_units.hpp"
#include "io/data/measurement.hpp"
#include "io/writers/output.hpp"
#include "io/writers/output_lock.hpp"
#include "io/render/plot.hpp"
#include "io/text/text.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/fit_prep.hpp"
#include "pipeline/arm_identify.hpp"

namespace jointdyn::cli {
namespace {

// The positional of fit stands for a config or a record: a missing *.csv (.tsv, .txt) is a missing
// RECORD (run_fit says so), not CLI11's "CONFIG: no such file"; anything else is checked as a file.
const CLI::Validator kConfigOrRecord = CLI::Validator(
    [](std::string& s) -> std::string {
      std::error_code ec;
      if (!std::filesystem::exists(s, ec) && looks_like_record(s)) return std::string();
      return kExistingFile(s);
    },
    "FILE");

//! The fit settings (pipeline::FitSettings, bound to the flags) and what only the CLI has.
struct FitArgs {
  pipeline::FitSettings fit;
  Format format = Format::Table;
  std::string out, plot, report;
  bool print_config = false;
  bool quiet = false;
  std::string units;  //!< --units (table only)
  double cutoff_hz = -1;  //!< --cutoff-hz (rigid-body arm configs only)
  std::string arm_config;  //!< --arm-config FILE.yaml (rigid-body arm configs only)
};

// A rigid-body arm config (arm.urdf or arm.dh): IDIM-WLS of its base parameters (cli/fit_arm.cpp);
// the joint-model flags and the CLI-only ones that do not apply are named for its refusal.
int run_arm_fit(const FitArgs& a) {
  std::vector<std::string> given = pipeline::given_joint_settings(a.fit);
  const std::pair<const char*, bool> cli_only[] = {{"--plot", !a.plot.empty()}, {"--report", !a.report.empty()},
                                                   {"--print-config", a.print_config}, {"--units", !a.units.empty()},
                                                   {"--format csv", a.format == Format::Csv}};
  for (const auto& [name, on] : cli_only)
    if (on) given.push_back(name);
  ArmFitArgs f;
  f.config = a.fit.config;
  f.data = a.fit.data;
  f.out = a.out;
  f.arm_config = a.arm_config;
  f.json = a.format == Format::Json;
  f.quiet = a.quiet;
  f.cutoff_hz = a.cutoff_hz;
  return run_arm_fit(f, given);
}

int run_fit(FitArgs a) {
  pipeline::FitSettings& f = a.fit;
  if (!f.config.empty() && !looks_like_record(f.config) && io::is_rigid_body_arm_config(f.config)) return run_arm_fit(a);
  if (a.cutoff_hz > 0) throw InputError("--cutoff-hz", "applies to rigid-body arm configs (arm.urdf or arm.dh) only");
  if (!a.arm_config.empty()) throw InputError("--arm-config", "applies to rigid-body arm configs (arm.urdf or arm.dh) only");
  if (!f.config.empty() && looks_like_record(f.config)) {
    std::error_code ec;
    if (!std::filesystem::exists(f.config, ec))
      throw InputError("RECORD", "no such file: " + f.config +
                                     " (`jointdyn fit RECORD.csv` fits a record; a fit config is YAML)");
    f.data.insert(f.data.begin(), f.config);
    f.config.clear();
  }
  f.verbose = !a.quiet;
  // Every output path checked before the fit (issue 26): an unwritable one fails now, not after it.
  if (!a.print_config)
    for (const std::string* o : {&a.out, &a.report, &a.plot})
      if (!o->empty()) io::check_output_path(*o);
  const pipeline::PreparedFit p = pipeline::prepare_fit(
      f, a.print_config, a.quiet ? pipeline::FitNoteFn() : [](const std::string& n) { std::cerr << n << "\n"; });
  const bool mechanical = p.mechanical();
  const units::DisplayUnits shown = units::DisplayUnits::parse(a.units);
  if (a.print_config) {
    std::cout << p.sources.to_text();
    return 0;
  }
  const identify::FitResult r = pipeline::run_fit(p);
  // Warnings are part of the report (JSON "warnings", the table's first lines); with another
  // format on stdout they are also on stderr (-q too: they are not progress). They never change
  // the exit code.
  if (a.format != Format::Table)
    for (const auto& w : io::fit_warnings(r, p.context)) std::fprintf(stderr, "fit: warning: %s\n", w.c_str());
  const bool failed = r.outcome == identify::FitOutcome::Failed;
  const io::ReportFormat fmt = a.format == Format::Json  ? io::ReportFormat::Json
                               : a.format == Format::Csv ? io::ReportFormat::Csv
                                                         : io::ReportFormat::Table;
  std::string text = io::fit_report(r, p.context, fmt);
  if (fmt == io::ReportFormat::Table && r.family == identify::ModelFamily::VoltageDriven)
    text = io::with_channel_units(text, r.voltage.totals, shown);
  // All files of the run are committed together: an unwritable path (exit 2) or a failed plot
  // (exit 1) leaves none of them.
  io::OutputSet outputs;
  if (!failed && !a.out.empty()) outputs.stage(a.out, io::fit_result_yaml(r, p.context));
  if (!a.report.empty()) outputs.stage(a.report, text);
  std::cout << text;
  std::cout.flush();
  if (!failed && !a.plot.empty() && !plot_fit(a.plot, p.request, r, p.context, shown, &outputs)) {
    std::cerr << "fit: no output file written\n";
    return 1;
  }
  outputs.commit();
  if (!failed && !a.out.empty() && mechanical && !a.quiet)
    std::cerr << "jointdyn fit: wrote " << a.out << " (validate it with `jointdyn validate " << a.out
              << " --data OTHER.csv`)\n";
  if (!failed && !a.plot.empty() && mechanical && !a.quiet) std::cerr << "jointdyn fit: wrote " << a.plot << "\n";
  if (failed && mechanical) std::cerr << "jointdyn fit: " << r.BriefReport() << "\n";
  else if (failed) std::cerr << "fit: " << r.message << "\n";
  return (failed || r.outcome == identify::FitOutcome::NotConverged) ? 1 : 0;
}

void add_fit_command(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* sub = app.add_subcommand("fit", "Identify a joint (J, B, R, L, Kt, Ke) from step/PRBS/chirp or frequency data, or an arm's base parameters from logs");
  sub->footer(
      "Identify a voltage-driven joint (J, B, R, L, Kt, Ke) from recorded data, with standard deviations\n"
      "and an identifiability verdict. Output error with the exact zero-order-hold model (the input is held\n"
      "between samples), parameters in log space, derivatives by automatic differentiation, residuals\n"
      "divided by each channel's noise level (estimated from the data), standard deviations from\n"
      "ceres::Covariance scaled by the residual variance. No guess needed: the start comes from the data\n"
      "(integrated equation-error least squares), with further starts when a solve is poor; records above\n"
      "30 000 samples start from a fit of their first tenth (JSON solver.coarse_stages), so time is linear in\n"
      "the samples. Frequency data without a weight column: magnitude and phase each weighed by its own noise.\n"
      "Position alone determines only b0 = Kt/(J L), a1 = R/L + B/J, a0 = (B R + n Ke Kt)/(J L): the fit\n"
      "says so and names what would fix it (add current, --fix R=..., ...). Undetermined parameters are\n"
      "never printed as numbers (table: in parentheses; JSON: value null).\n"
      "CSV columns: time_s, voltage_V and any of position_rad, velocity_rad_s, current_A (or a data: block\n"
      "mapping other names and units); frequency data: frequency_hz|omega_rad_s, magnitude_db|magnitude,\n"
      "phase_deg. Keys: datasets/README.md. A CSV may stand where the config does: jointdyn fit RECORD.csv.\n"
      "Noise: each channel's level comes from its own residuals after a first solve (outliers left out) and\n"
      "the fit is solved again with it; never below D/sqrt(12) for a channel on a lattice of step D (encoder\n"
      "counts, ADC steps: found in the data); data.noise gives a level instead. JSON noise.CHANNEL says how\n"
      "(given, residual, quantization floor) and the lattice step. Samples beyond 6 sigma of the residuals are\n"
      "outliers, named in the warnings (times, file lines); isolated ones (at most 1 % of a channel) make the\n"
      "fit refine itself with a Cauchy loss. Warnings (JSON warnings, always present; the table's first\n"
      "lines) also doubt the units (time in ms? current in mA?), parameters no DC motor has and records too\n"
      "short for the slow pole; they never change the exit code.\n"
      "Current-, torque- or force-driven records (a config with an experiment: section, such as\n"
      "configs/emps.yaml): IDIM-LS of gain * u = J q'' + B q' + Fc sign(q') + offset on one record; --fix,\n"
      "--loss/--loss-scale (huber or cauchy by iteratively reweighted least squares), --format, --out,\n"
      "--report, --plot and -q apply there, the other identify flags are refused (exit 2). Keys: configs/README.md.\n"
      "Motors as they are (voltage-driven, each off by default): --coulomb fits Fc [N m] of a load torque\n"
      "Fc sign(q') held over each sample (the ZOH stays exact; a joint the held friction can stop within one\n"
      "sample sticks); --voltage-offset fits offset [V] and --dead-zone fits deadzone [V] of the voltage the\n"
      "motor sees, dz(V + offset); --fix Fc=0.02 (or offset=, deadzone=) holds one at a value instead.\n"
      "--input-delay N: the joint sees V[k - N] (whole samples, PWM and bus latency); --estimate-delay MAX\n"
      "fits at every delay 0..MAX samples and keeps the likeliest (JSON input_delay: samples, std_samples\n"
      "from the likelihood profile, identifiable). Each term has a std and an identifiability verdict.\n"
      "Rigid-body arm configs (arm.urdf or arm.dh, configs/puma560.yaml): IDIM-WLS of the arm's base parameters\n"
      "(identifiable combinations of each link's mass, first moments and inertia about its frame origin, and per\n"
      "joint armature, viscous, Coulomb and offset torques) from logs (--data, repeatable) with time_s and per joint\n"
      "<joint>_position_rad, optionally <joint>_velocity_rad_s, and <joint>_torque_Nm or <joint>_current_A (n Kt i).\n"
      "Exit 1 when the log excites too little (the JSON names the combinations it does determine). --cutoff-hz\n"
      "applies there only. README \"Identifying the arm\".\n"
      "Examples:\n"
      "  jointdyn fit datasets/paper_joint1_step.csv\n"
      "  jointdyn fit --data datasets/paper_joint1_prbs.csv --data datasets/paper_joint1_chirp.csv --format json\n"
      "  jointdyn fit --data datasets/heavy_position_only_prbs.csv --fix R=1.2 --fix L=0.01\n"
      "  jointdyn fit configs/undcmotor_prbs.yaml --out FIT.yaml --plot FIT.svg\n"
      "  jointdyn fit datasets/friction_delay_prbs.yaml --coulomb --voltage-offset --estimate-delay 5\n"
      "  jointdyn fit configs/emps.yaml --data ../shared/data/real/emps/emps_train.csv --out emps_fit.yaml\n"
      "  jointdyn margins FIT.yaml\n"
      "  jointdyn arm configs/puma560.yaml --simulate --step joint2=0.5 --step joint3=-0.5 --duration 4 --loop-gain 250 --sample-rate 1000 --out sim.csv\n"
      "  jointdyn fit configs/puma560.yaml --data sim.csv --cutoff-hz 20 --out arm_fit.json --format json  # exit 1: two steps excite too little\n"
      "  jointdyn validate arm_fit.json --data sim.csv\n"
      "  jointdyn fit configs/puma560.yaml --data sim.csv --cutoff-hz 20 --arm-config puma_identified.yaml  # exit 1\n"
      "  jointdyn arm puma_identified.yaml --q 0,0.5,-1\n"
      "  # an arm log that excites every base parameter: an exciting trajectory, played by the coupled simulation\n"
      "  jointdyn excite configs/puma560_re40.yaml --duration 10 --harmonics 5 --base-frequency 0.1 --out excite.csv\n"
      "  jointdyn arm configs/puma560_re40.yaml --simulate --trajectory excite.csv --duration 10 --sample-rate 1000 --out log.csv\n"
      "  jointdyn fit configs/puma560_re40.yaml --data log.csv --out re40_fit.json --arm-config re40_identified.yaml  # exit 0");
  sub->add_option("config,--config", a->fit.config,
                  "Fit config (YAML with data:/identify: sections; optional), or a record CSV as --data takes it "
                  "(jointdyn fit RECORD.csv)")
      ->check(kConfigOrRecord);
  sub->add_option("--data", a->fit.data, "Measurement CSV (repeatable: records are fitted jointly, shared parameters)")
      ->check(kExistingFile);
  sub->add_option("--fix", a->fit.fix, "Hold a parameter at a value, NAME=VALUE (repeatable), e.g. --fix R=2.5");
  sub->add_option("--initial", a->fit.initial, "Start value, NAME=VALUE (repeatable); default: derived from the data");
  sub->add_option("--bound", a->fit.bound, "Bounds, NAME=LO:HI (repeatable; either side may be empty), e.g. B=1e-6:1");
  sub->add_flag("--untie-ke", a->fit.untie_ke, "Fit Ke separately from Kt (default: Kt = Ke, SI units)");
  sub->add_flag("--estimate-x0", a->fit.estimate_x0, "Also fit each record's initial speed and current (q0 always is)");
  sub->add_flag("--estimate-offsets", a->fit.estimate_offsets, "Also fit a constant offset of the speed and current sensors");
  sub->add_flag("--coulomb", a->fit.coulomb,
                "Fit Coulomb friction Fc [N m] (load torque Fc sign(q'), held per sample; default: none)");
  sub->add_flag("--voltage-offset", a->fit.voltage_offset, "Fit a voltage offset [V] the motor adds to V (default: none)");
  sub->add_flag("--dead-zone", a->fit.dead_zone,
                "Fit a voltage dead zone [V] (half width: |V| below it moves nothing; default: none)");
  sub->add_option("--input-delay", a->fit.input_delay,
                  "Input delay in samples, given: the joint sees V[k - N] (default 0), e.g. --input-delay 2")
      ->check(CLI::Range(0, identify::kMaxInputDelaySamples));
  sub->add_option("--estimate-delay", a->fit.estimate_delay,
                  "Estimate the input delay by fits at 0..MAX samples (e.g. --estimate-delay 5; MAX <= 50)")
      ->check(CLI::Range(0, identify::kMaxInputDelaySamples));
  sub->add_flag("--remove-mean", a->fit.remove_mean, "Subtract the mean of voltage, speed and current (operating point)");
  sub->add_option("--loss", a->fit.loss, "Residual loss: squared (default), huber or cauchy (robust to outliers)")
      ->check(CLI::IsMember(identify::loss_names()));
  sub->add_option("--loss-scale", a->fit.loss_scale, "Robust loss scale in noise sigmas (default 3)")->check(kPositive);
  sub->add_option("--starts", a->fit.starts, "Local solves at most (default 8; the first from the data-derived start)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--seed", a->fit.seed, "Seed of the random restarts (default 1)")->check(kNonNegative);
  sub->add_option("--gear-ratio", a->fit.gear_ratio, "Gear ratio n (back-EMF on link speed is n Ke; default 1)")
      ->check(kPositive);
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}, {"csv", Format::Csv}};
  sub->add_option("--format", a->format, "Report format on stdout: table (default), json or csv")
      ->transform(choice_of(fmts));
  sub->add_option("--out", a->out, "Write the fit: for a joint FIT.yaml (a joint config margins/bode/sweep/design/simulate accept); for a "
                  "rigid-body arm JSON (the --format json report; --arm-config writes the identified arm config), e.g. "
                  "--out FIT.yaml, --out arm_fit.json");
  sub->add_option("--report", a->report, "Also write the report (in --format) to this file");
  add_units_option(sub, &a->units);
  sub->add_option("--plot", a->plot, plot_option_help("measured and fitted traces with residuals"));
  sub->add_option("--cutoff-hz", a->cutoff_hz,
                  "Rigid-body arm configs: low-pass cut-off of the positions [Hz] (default: 5 x the motion bandwidth), "
                  "e.g. --cutoff-hz 20")
      ->check(kPositive);
  sub->add_option("--arm-config", a->arm_config,
                  "Rigid-body arm configs: write the physically consistent identified set as an arm config and its "
                  "URDF beside it, e.g. --arm-config puma_identified.yaml (+ puma_identified.urdf)");
  sub->add_flag("--print-config", a->print_config, "Print the effective settings with their origins and exit");
  sub->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  sub->callback([a, exit_code]() { *exit_code = run_fit(*a); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(50, add_fit_command);
}  // namespace jointdyn::cli
