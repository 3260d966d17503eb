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
#include "cli/fit_presentation.hpp"
#include "cli/units_option.hpp"
#include "core/display_units.hpp"
#include "core/error.hpp"
#include "identify/fit.hpp"
#include "identify/fit_request.hpp"
#include "identify/record_checks.hpp"
#include "io/experiment_config.hpp"
#include "io/fit_config.hpp"
#include "io/fit_writer.hpp"
#include "io/fit_units.hpp"
#include "io/measurement.hpp"
#include "io/output.hpp"
#include "io/plot.hpp"
#include "io/text.hpp"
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

struct FitArgs {
  std::string config;
  std::vector<std::string> data;
  std::vector<std::string> fix, initial, bound;
  Format format = Format::Table;
  std::string out, plot, report;
  bool print_config = false;
  bool untie_ke = false, estimate_x0 = false, estimate_offsets = false, remove_mean = false;
  bool coulomb = false, voltage_offset = false, dead_zone = false;
  int input_delay = -1, estimate_delay = -1;
  std::string loss;
  double loss_scale = -1;
  int starts = -1;
  long seed = -1;
  double gear_ratio = -1;
  bool quiet = false;
  std::string units;  //!< --units (table only)
  double cutoff_hz = -1;  //!< --cutoff-hz (rigid-body arm configs only)
  std::string arm_config;  //!< --arm-config FILE.yaml (rigid-body arm configs only)
};

//! The plot of the fit (empty script when there is no time record); data files by bare name.
//! Traces and residuals in shown's units (the axes say which).
io::PlotJob plot_job(const identify::FitSummary& s, const std::vector<identify::Measurement>& recs,
                     const units::DisplayUnits& shown) {
  io::PlotJob job;
  if (recs.empty() || s.records.empty()) return job;
  struct Ch {
    const identify::Measurement* m;
    const char* name;
    units::Quantity q;
    const std::vector<double>* y;
    const std::vector<double>* yh;
  };
  // Every record, every measured channel: a trace panel and a residual panel each.
  std::vector<Ch> chs;
  for (size_t r = 0; r < recs.size() && r < s.records.size(); ++r) {
    const auto& m = recs[r];
    const auto& rf = s.records[r];
    using units::Quantity;
    if (m.has_position()) chs.push_back({&m, "position", Quantity::Angle, &m.position_rad, &rf.position_rad});
    if (m.has_velocity())
      chs.push_back({&m, "velocity", Quantity::AngularVelocity, &m.velocity_rad_s, &rf.velocity_rad_s});
    if (m.has_current()) chs.push_back({&m, "current", Quantity::Current, &m.current_A, &rf.current_A});
  }
  const bool several = recs.size() > 1;
  std::string title = "jointdyn fit: " + recs[0].source + (several ? " and " + std::to_string(recs.size() - 1) + " more" : "");
  // The terminal is 900 x 640; past 3 channels, the panels would be too thin: grow the canvas.
  std::string body;
  if (chs.size() > 3) body += "set terminal svg size 900," + std::to_string(220 * chs.size()) + " dynamic noenhanced font 'Helvetica,12'\n";
  body += "set multiplot layout " + std::to_string(2 * chs.size()) + ",1 title '" + title + "'\nset grid\nset key top left\n";
  for (const auto& c : chs) {
    const std::string tmpl = "channel" + std::to_string(job.data.size()) + ".dat";
    std::ostringstream f;
    const auto& m = *c.m;
    const size_t step = std::max<size_t>(1, m.size() / 5000);
    const double u = shown.show(c.q, 1.0);  // plotted = SI * u
    const double ut = shown.show(units::Quantity::Time, 1.0);
    for (size_t k = 0; k < m.size(); k += step)
      f << ut * m.t_s[k] << " " << u * (*c.y)[k] << " " << u * (*c.yh)[k] << " " << u * ((*c.y)[k] - (*c.yh)[k]) << "\n";
    const std::string who = several ? " (" + m.source + ")" : "";
    const std::string unit = shown.label(c.q);
    body += "set ylabel '" + std::string(c.name) + " [" + unit + "]'\nunset xlabel\n";
    body += "plot '" + std::string(tmpl) + "' using 1:2 with lines lw 1 title 'measured" + who +
            "', '' using 1:3 with lines lw 2 title 'fitted'\n";
    body += "set ylabel 'residual [" + unit + "]'\nset xlabel 'time [" + shown.label(units::Quantity::Time) + "]'\n";
    body += "plot '" + std::string(tmpl) + "' using 1:4 with lines lw 1 notitle\n";
    job.data.emplace_back(tmpl, f.str());
  }
  job.script = body + "unset multiplot\n";
  return job;
}

// The flags of the voltage-driven path that mean nothing to IDIM-LS: refused, with the reason.
void refuse_inapplicable(const FitArgs& a, const io::ExperimentConfig& cfg) {
  struct Flag {
    const char* name;
    bool given;
    const char* why;
  };
  const Flag flags[] = {
      {"--initial", !a.initial.empty(),
       "IDIM-LS is linear least squares, solved in one step: it has no start value (hold a parameter at a value "
       "with --fix NAME=VALUE)"},
      {"--bound", !a.bound.empty(),
       "IDIM-LS is unconstrained linear least squares (hold a parameter at a value with --fix NAME=VALUE)"},
      {"--untie-ke", a.untie_ke,
       "the record carries no back-EMF: R, L and Ke never enter a current-, torque- or force-driven record"},
      {"--estimate-x0", a.estimate_x0,
       "IDIM-LS differentiates the measured position; it does not simulate from an initial state"},
      {"--estimate-offsets", a.estimate_offsets,
       "a constant force or torque is the model's offset term (experiment.friction.offset); a position offset "
       "does not enter the derivatives"},
      {"--remove-mean", a.remove_mean,
       "the record is used as logged: removing the mean would change the Coulomb friction and offset terms"},
      {"--starts", a.starts > 0, "linear least squares has one solution: there are no restarts"},
      {"--seed", a.seed >= 0, "linear least squares has no random restarts to seed"},
      {"--coulomb", a.coulomb,
       "Coulomb friction is a term of the IDIM-LS model already: experiment.friction.coulomb (true by default)"},
      {"--voltage-offset", a.voltage_offset,
       "the input is a current, torque or force command: its offset is the model's offset term "
       "(experiment.friction.offset)"},
      {"--dead-zone", a.dead_zone, "a dead zone acts on a voltage; the logged input here drives the force directly"},
      {"--input-delay", a.input_delay >= 0,
       "IDIM-LS differentiates the measured position and filters it with zero phase: a whole-sample delay of the "
       "input is not part of its model (the voltage-driven simulation has it)"},
      {"--estimate-delay", a.estimate_delay >= 0,
       "IDIM-LS differentiates the measured position and filters it with zero phase: a whole-sample delay of the "
       "input is not part of its model (the voltage-driven simulation has it)"},
      {"--gear-ratio", a.gear_ratio > 0,
       "the transmission is in experiment.drive_gain (force or torque per unit of the logged input), and J, B, Fc "
       "are those the input sees"},
  };
  for (const auto& f : flags)
    if (f.given)
      throw InputError("", std::string(f.name) + " does not apply to a " + io::to_string(cfg.input) +
                               "-driven (IDIM-LS) fit: " + f.why);
}

// --coulomb, --voltage-offset, --dead-zone, --input-delay, --estimate-delay over the config.
void apply_motor_flags(const FitArgs& a, identify::FitOptions* o, io::ConfigSources* src) {
  const std::pair<bool, int> terms[] = {{a.coulomb, identify::kFc}, {a.voltage_offset, identify::kOffset},
                                        {a.dead_zone, identify::kDeadzone}};
  const char* keys[] = {"coulomb", "voltage_offset", "dead_zone"};
  const char* flags[] = {"--coulomb", "--voltage-offset", "--dead-zone"};
  for (const auto& [on, t] : terms) {
    if (!on) continue;
    if (o->motor_terms_given[static_cast<size_t>(t)] != 0.0 && !o->estimate_motor_terms[static_cast<size_t>(t)])
      throw InputError(std::string(flags[t]), std::string("estimates ") + identify::motor_term_name(t) +
                                                  ", which --fix holds at a value: give one of the two");
    o->estimate_motor_terms[static_cast<size_t>(t)] = true;
    src->set(std::string("identify.") + keys[t], "true", std::string("cli (") + flags[t] + ")");
  }
  if (a.input_delay >= 0 && a.estimate_delay >= 0)
    throw InputError("--input-delay", "gives the delay and --estimate-delay estimates it: give one of the two");
  if (a.input_delay >= 0) {
    o->input_delay_samples = a.input_delay;
    o->max_input_delay_samples = -1;
    src->set("identify.input_delay_samples", std::to_string(a.input_delay), "cli (--input-delay)");
  }
  if (a.estimate_delay >= 0) {
    o->max_input_delay_samples = a.estimate_delay;
    o->input_delay_samples = 0;
    src->set("identify.max_input_delay_samples", std::to_string(a.estimate_delay), "cli (--estimate-delay)");
  }
}

identify::LossKind loss_of(const std::string& name) {
  return name == "huber" ? identify::LossKind::Huber
         : name == "cauchy" ? identify::LossKind::Cauchy
                            : identify::LossKind::Squared;
}

//! A request ready to run, what its reports need, and the settings with their origins.
struct PreparedFit {
  identify::FitRequest request;
  io::FitContext context;
  io::ConfigSources sources;
  std::string where;  //!< the config (or "command line") for errors about the request
};

// Voltage-driven: the config's data:/identify: sections, the flags over them, the records.
PreparedFit prepare_voltage(const FitArgs& a) {
  io::FitConfig cfg = io::load_fit_config(a.config);
  auto& o = cfg.options;
  for (const auto& f : a.fix) {
    int t = -1;
    double tv = 0;
    if (io::parse_motor_term_assignment(f, "--fix", &t, &tv)) {
      o.motor_terms_given[static_cast<size_t>(t)] = tv;
      o.estimate_motor_terms[static_cast<size_t>(t)] = false;
      cfg.sources.set(std::string("identify.fix.") + identify::motor_term_name(t), io::format_double(tv), "cli (--fix)");
      continue;
    }
    const auto [i, v] = io::parse_param_assignment(f, "--fix");
    o.fixed[static_cast<size_t>(i)] = v;
    cfg.sources.set(std::string("identify.fix.") + identify::param_name(i), io::format_double(v), "cli (--fix)");
  }
  for (const auto& f : a.initial) {
    const auto [i, v] = io::parse_param_assignment(f, "--initial");
    o.initial[static_cast<size_t>(i)] = v;
    cfg.sources.set(std::string("identify.initial.") + identify::param_name(i), io::format_double(v), "cli (--initial)");
  }
  for (const auto& b : a.bound) {
    io::parse_param_bound(b, "--bound", &o);
    cfg.sources.set("identify.bounds", b, "cli (--bound)");
  }
  if (a.untie_ke) o.tie_ke_to_kt = false, cfg.sources.set("identify.untie_ke", "true", "cli (--untie-ke)");
  if (a.estimate_x0) o.estimate_x0 = true, cfg.sources.set("identify.estimate_x0", "true", "cli (--estimate-x0)");
  if (a.estimate_offsets)
    o.estimate_offsets = true, cfg.sources.set("identify.estimate_offsets", "true", "cli (--estimate-offsets)");
  if (a.remove_mean) cfg.data.remove_mean = true, cfg.sources.set("data.remove_mean", "true", "cli (--remove-mean)");
  if (!a.loss.empty()) o.loss = loss_of(a.loss), cfg.sources.set("identify.loss", a.loss, "cli (--loss)");
  if (a.loss_scale > 0) {
    if (o.loss == identify::LossKind::Squared)
      throw InputError("", "--loss-scale applies to a robust loss: add --loss huber or --loss cauchy (the squared "
                           "loss has no scale)");
    o.loss_scale = a.loss_scale, cfg.sources.set("identify.loss_scale", io::format_double(a.loss_scale), "cli (--loss-scale)");
  }
  apply_motor_flags(a, &o, &cfg.sources);
  if (a.starts > 0) o.max_starts = a.starts, cfg.sources.set("identify.starts", std::to_string(a.starts), "cli (--starts)");
  if (a.seed >= 0) o.seed = static_cast<unsigned>(a.seed), cfg.sources.set("identify.seed", std::to_string(a.seed), "cli (--seed)");
  if (a.gear_ratio > 0) o.gear_ratio = a.gear_ratio, cfg.sources.set("identify.gear_ratio", io::format_double(a.gear_ratio), "cli (--gear-ratio)");
  const std::vector<std::string> files = a.data.empty() ? cfg.files : a.data;
  if (!a.data.empty()) {
    std::string t;
    for (const auto& f : a.data) t += (t.empty() ? "" : ", ") + f;
    cfg.sources.set("data.files", "[" + t + "]", "cli (--data)");
  }
  PreparedFit p;
  p.where = a.config.empty() ? "command line" : a.config;
  std::string err;
  if (!o.IsValid(&err)) throw InputError(p.where, err);
  o.verbose = !a.quiet;
  p.sources = cfg.sources;
  p.context.joint_name = cfg.joint_name;
  p.context.data_files = files;
  p.context.config = a.config;
  p.request.family = identify::ModelFamily::VoltageDriven;
  p.request.options = o;
  if (a.print_config) return p;
  if (files.empty())
    throw InputError(p.where, "no data: give --data FILE.csv (repeatable) or data.files in the config");
  io::LoadedData d = io::read_measurements(files, cfg.data);
  for (auto& m : d.time) {
    m.position_noise_rad = cfg.position_noise_rad;
    m.velocity_noise_rad_s = cfg.velocity_noise_rad_s;
    m.current_noise_A = cfg.current_noise_A;
  }
  // Channels that hold one value carry no information: dropped with a warning, or an error when
  // one was a record's only output (the same check and words as `jointdyn bench`).
  const identify::RecordScreen screen = identify::screen_records(d.time);
  if (!screen.ok()) throw InputError("", screen.error);
  p.context.warnings = screen.warnings();
  d.time = identify::apply_screen(std::move(d.time), screen);
  if (!a.quiet) {
    size_t n = 0;
    for (const auto& m : d.time) n += m.size();
    std::fprintf(stderr, "fit: %zu time record(s) (%zu samples), %zu frequency record(s)\n", d.time.size(), n,
                 d.frequency.size());
  }
  p.request.records = std::move(d.time);
  p.request.frequency_records = std::move(d.frequency);
  return p;
}

// Current-, torque- or force-driven (an experiment: section): IDIM-LS of one record.
PreparedFit prepare_mechanical(const FitArgs& a) {
  std::optional<io::ExperimentConfig> loaded = io::load_experiment_config(a.config);
  if (!loaded) throw InputError(a.config, "no current-, torque- or force-driven experiment: section");
  io::ExperimentConfig& cfg = *loaded;
  refuse_inapplicable(a, cfg);
  for (const auto& f : a.fix) {
    const auto [name, v] = io::parse_mechanical_assignment(f, "--fix", cfg.idim.terms);
    cfg.idim.fixed.push_back({name, v});
    cfg.sources.set("fix." + name, io::format_double(v), "cli (--fix)");
  }
  if (!a.loss.empty()) cfg.idim.loss = loss_of(a.loss), cfg.sources.set("loss", a.loss, "cli (--loss)");
  if (a.loss_scale > 0) {
    if (cfg.idim.loss == identify::LossKind::Squared)
      throw InputError("", "--loss-scale applies to a robust loss: add --loss huber or --loss cauchy (the squared "
                           "loss has no scale)");
    cfg.idim.loss_scale = a.loss_scale;
    cfg.sources.set("loss_scale", io::format_double(a.loss_scale), "cli (--loss-scale)");
  }
  PreparedFit p;
  p.where = a.config;
  p.sources = cfg.sources;
  p.context.config = a.config;
  p.context.data_files = a.data;
  p.context.method = "IDIM-LS";
  p.context.experiment = cfg;
  p.request.family = identify::ModelFamily::Mechanical;
  p.request.idim = cfg.idim;
  p.request.prismatic = cfg.prismatic;
  if (a.print_config) return p;
  if (a.data.empty())
    throw InputError(a.config, "no record given: pass --data REC.csv (e.g. --data "
                               "../shared/data/real/emps/emps_train.csv)");
  if (a.data.size() > 1)
    throw InputError("--data " + a.data[1], "the mechanical (IDIM-LS) fit takes one record; check the model on "
                                            "others with `jointdyn validate FIT.yaml --data OTHER.csv`");
  io::MechanicalData d = io::read_mechanical_data(cfg, a.data[0]);
  if (!a.quiet)
    std::fprintf(stderr, "fit: 1 %s-driven record (%zu samples), IDIM-LS, %s loss\n", io::to_string(cfg.input),
                 d.record.t_s.size(), identify::to_string(cfg.idim.loss));
  p.request.mechanical_records.push_back(std::move(d.record));
  return p;
}

// Draws --plot into *outputs; false (with the message printed) when it could not be drawn.
bool plot_result(const FitArgs& a, const identify::FitRequest& req, const identify::FitResult& r,
                 const io::FitContext& ctx, const units::DisplayUnits& shown, io::OutputSet* outputs) {
  std::string perr;
  if (r.family == identify::ModelFamily::Mechanical) {
    const auto& s = r.mechanical;
    if (plot_force(a.plot, "IDIM-LS fit: " + ctx.experiment->name + " on " + ctx.data_files[0],
                   ctx.experiment->force_si(), s.signals.t_s, s.signals.force, s.predicted, outputs, &perr))
      return true;
    std::cerr << "jointdyn fit: " << perr << "\n";
    return false;
  }
  const io::PlotJob job = plot_job(r.voltage, req.records, shown);
  if (job.script.empty()) {
    std::cerr << "fit: --plot draws time records only; nothing drawn\n";
    return true;
  }
  if (io::draw_plot(job, a.plot, outputs, &perr)) return true;
  std::cerr << "fit: " << perr << "\n";
  return false;
}

// A rigid-body arm config (arm.urdf or arm.dh): IDIM-WLS of its base parameters, the workflow
// in pipeline/arm_identify.hpp; the joint-model flags do not apply and are refused.
int run_arm_fit(const FitArgs& a) {
  const std::pair<const char*, bool> joint_only[] = {
      {"--fix", !a.fix.empty()}, {"--initial", !a.initial.empty()}, {"--bound", !a.bound.empty()},
      {"--untie-ke", a.untie_ke}, {"--estimate-x0", a.estimate_x0}, {"--estimate-offsets", a.estimate_offsets},
      {"--remove-mean", a.remove_mean}, {"--coulomb", a.coulomb}, {"--voltage-offset", a.voltage_offset},
      {"--dead-zone", a.dead_zone}, {"--input-delay", a.input_delay >= 0}, {"--estimate-delay", a.estimate_delay >= 0},
      {"--loss", !a.loss.empty()}, {"--loss-scale", a.loss_scale > 0}, {"--starts", a.starts > 0}, {"--seed", a.seed >= 0},
      {"--gear-ratio", a.gear_ratio > 0}, {"--plot", !a.plot.empty()}, {"--report", !a.report.empty()},
      {"--print-config", a.print_config}, {"--units", !a.units.empty()}, {"--format csv", a.format == Format::Csv}};
  for (const auto& f : joint_only)
    if (f.second) throw InputError(f.first, "does not apply to a rigid-body arm config (" + a.config + "); an arm fit takes --data, --cutoff-hz, --format table|json, --out, --arm-config");
  pipeline::ArmFitRequest req;
  req.config = a.config;
  req.data = a.data;
  if (a.cutoff_hz > 0) req.cutoff_Hz = a.cutoff_hz;
  const pipeline::ArmFitRun run = pipeline::fit_arm_config(req);
  const io::Json json = pipeline::arm_fit_json(run);
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, json.dump(2) + "\n");
  if (!a.arm_config.empty() && run.consistent.ok) {
    const pipeline::ArmConfigFiles files = pipeline::consistent_arm_config(run, a.arm_config);
    outputs.stage(files.urdf_path, files.urdf);
    outputs.stage(a.arm_config, files.yaml);
  }
  std::cout << (a.format == Format::Json ? json.dump(2) + "\n" : pipeline::arm_fit_text(run));
  outputs.commit();
  if (!a.out.empty() && !a.quiet)
    std::cerr << "jointdyn fit: wrote " << a.out << " (validate it with `jointdyn validate " << a.out << " --data OTHER.csv`)\n";
  if (!a.arm_config.empty() && !run.consistent.ok) std::cerr << "jointdyn fit: no consistent set, " << a.arm_config << " not written\n";
  else if (!a.arm_config.empty() && !a.quiet) std::cerr << "jointdyn fit: wrote " << a.arm_config << " and its URDF\n";
  return pipeline::exit_code(run);
}

int run_fit(FitArgs a) {
  if (!a.config.empty() && !looks_like_record(a.config) && io::is_rigid_body_arm_config(a.config)) return run_arm_fit(a);
  if (a.cutoff_hz > 0) throw InputError("--cutoff-hz", "applies to rigid-body arm configs (arm.urdf or arm.dh) only");
  if (!a.arm_config.empty()) throw InputError("--arm-config", "applies to rigid-body arm configs (arm.urdf or arm.dh) only");
  if (!a.config.empty() && looks_like_record(a.config)) {
    std::error_code ec;
    if (!std::filesystem::exists(a.config, ec))
      throw InputError("RECORD", "no such file: " + a.config +
                                     " (`jointdyn fit RECORD.csv` fits a record; a fit config is YAML)");
    a.data.insert(a.data.begin(), a.config);
    a.config.clear();
  }
  const bool mechanical = !a.config.empty() && io::is_mechanical_experiment(a.config);
  const PreparedFit p = mechanical ? prepare_mechanical(a) : prepare_voltage(a);
  const units::DisplayUnits shown = units::DisplayUnits::parse(a.units);
  if (a.print_config) {
    std::cout << p.sources.to_text();
    return 0;
  }
  std::string err;
  if (!p.request.IsValid(&err)) throw InputError(p.where, err);
  const identify::FitResult r = identify::run_fit(p.request);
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
  if (!failed && !a.plot.empty() && !plot_result(a, p.request, r, p.context, shown, &outputs)) {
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
  CLI::App* sub = app.add_subcommand("fit", "Identify J, B, R, L, Kt, Ke from step/PRBS/chirp or frequency-response data");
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
      "  jointdyn fit configs/puma560.yaml --data sim.csv --cutoff-hz 20 --out arm_fit.json --format json  # exit 1\n"
      "  jointdyn validate arm_fit.json --data sim.csv\n"
      "  jointdyn fit configs/puma560.yaml --data sim.csv --cutoff-hz 20 --arm-config puma_identified.yaml  # exit 1\n"
      "  jointdyn arm puma_identified.yaml --q 0,0.5,-1");
  sub->add_option("config,--config", a->config,
                  "Fit config (YAML with data:/identify: sections; optional), or a record CSV as --data takes it "
                  "(jointdyn fit RECORD.csv)")
      ->check(kConfigOrRecord);
  sub->add_option("--data", a->data, "Measurement CSV (repeatable: records are fitted jointly, shared parameters)")
      ->check(kExistingFile);
  sub->add_option("--fix", a->fix, "Hold a parameter at a value, NAME=VALUE (repeatable), e.g. --fix R=2.5");
  sub->add_option("--initial", a->initial, "Start value, NAME=VALUE (repeatable); default: derived from the data");
  sub->add_option("--bound", a->bound, "Bounds, NAME=LO:HI (repeatable; either side may be empty), e.g. B=1e-6:1");
  sub->add_flag("--untie-ke", a->untie_ke, "Fit Ke separately from Kt (default: Kt = Ke, SI units)");
  sub->add_flag("--estimate-x0", a->estimate_x0, "Also fit each record's initial speed and current (q0 always is)");
  sub->add_flag("--estimate-offsets", a->estimate_offsets, "Also fit a constant offset of the speed and current sensors");
  sub->add_flag("--coulomb", a->coulomb,
                "Fit Coulomb friction Fc [N m] (load torque Fc sign(q'), held per sample; default: none)");
  sub->add_flag("--voltage-offset", a->voltage_offset, "Fit a voltage offset [V] the motor adds to V (default: none)");
  sub->add_flag("--dead-zone", a->dead_zone,
                "Fit a voltage dead zone [V] (half width: |V| below it moves nothing; default: none)");
  sub->add_option("--input-delay", a->input_delay,
                  "Input delay in samples, given: the joint sees V[k - N] (default 0), e.g. --input-delay 2")
      ->check(CLI::Range(0, identify::kMaxInputDelaySamples));
  sub->add_option("--estimate-delay", a->estimate_delay,
                  "Estimate the input delay by fits at 0..MAX samples (e.g. --estimate-delay 5; MAX <= 50)")
      ->check(CLI::Range(0, identify::kMaxInputDelaySamples));
  sub->add_flag("--remove-mean", a->remove_mean, "Subtract the mean of voltage, speed and current (operating point)");
  sub->add_option("--loss", a->loss, "Residual loss: squared (default), huber or cauchy (robust to outliers)")
      ->check(CLI::IsMember({"squared", "huber", "cauchy"}));
  sub->add_option("--loss-scale", a->loss_scale, "Robust loss scale in noise sigmas (default 3)")->check(kPositive);
  sub->add_option("--starts", a->starts, "Local solves at most (default 8; the first from the data-derived start)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--seed", a->seed, "Seed of the random restarts (default 1)")->check(kNonNegative);
  sub->add_option("--gear-ratio", a->gear_ratio, "Gear ratio n (back-EMF on link speed is n Ke; default 1)")
      ->check(kPositive);
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}, {"csv", Format::Csv}};
  sub->add_option("--format", a->format, "Report format on stdout: table (default), json or csv")
      ->transform(choice_of(fmts));
  sub->add_option("--out", a->out, "Write the fitted model as FIT.yaml (a joint config margins/bode/sweep/design/simulate accept)");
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
