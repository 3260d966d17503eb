// jointdyn/cli/fit_command.cpp: `jointdyn fit` - identify J, B, R, L, Kt, Ke from recorded data.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "cli/fit_hooks.hpp"
#include "core/error.hpp"
#include "identify/fit.hpp"
#include "io/fit_config.hpp"
#include "io/fit_writer.hpp"
#include "io/measurement.hpp"
#include "io/output.hpp"
#include "io/plot.hpp"
#include "io/text.hpp"

namespace jointdyn::cli {
namespace {

struct FitArgs {
  std::string config;
  std::vector<std::string> data;
  std::vector<std::string> fix, initial, bound;
  Format format = Format::Table;
  std::string out, plot, report;
  bool print_config = false;
  bool untie_ke = false, estimate_x0 = false, estimate_offsets = false, remove_mean = false;
  std::string loss;
  double loss_scale = -1;
  int starts = -1;
  long seed = -1;
  double gear_ratio = -1;
  bool quiet = false;
};

//! The plot of the fit (empty script when there is no time record); data files by bare name.
io::PlotJob plot_job(const identify::FitSummary& s, const std::vector<identify::Measurement>& recs) {
  io::PlotJob job;
  if (recs.empty() || s.records.empty()) return job;
  struct Ch {
    const identify::Measurement* m;
    const char* name;
    const char* unit;
    const std::vector<double>* y;
    const std::vector<double>* yh;
  };
  // Every record, every measured channel: a trace panel and a residual panel each.
  std::vector<Ch> chs;
  for (size_t r = 0; r < recs.size() && r < s.records.size(); ++r) {
    const auto& m = recs[r];
    const auto& rf = s.records[r];
    if (m.has_position()) chs.push_back({&m, "position", "rad", &m.position_rad, &rf.position_rad});
    if (m.has_velocity()) chs.push_back({&m, "velocity", "rad/s", &m.velocity_rad_s, &rf.velocity_rad_s});
    if (m.has_current()) chs.push_back({&m, "current", "A", &m.current_A, &rf.current_A});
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
    for (size_t k = 0; k < m.size(); k += step)
      f << m.t_s[k] << " " << (*c.y)[k] << " " << (*c.yh)[k] << " " << (*c.y)[k] - (*c.yh)[k] << "\n";
    const std::string who = several ? " (" + m.source + ")" : "";
    body += "set ylabel '" + std::string(c.name) + " [" + c.unit + "]'\nunset xlabel\n";
    body += "plot '" + std::string(tmpl) + "' using 1:2 with lines lw 1 title 'measured" + who +
            "', '' using 1:3 with lines lw 2 title 'fitted'\n";
    body += "set ylabel 'residual [" + std::string(c.unit) + "]'\nset xlabel 'time [s]'\n";
    body += "plot '" + std::string(tmpl) + "' using 1:4 with lines lw 1 notitle\n";
    job.data.emplace_back(tmpl, f.str());
  }
  job.script = body + "unset multiplot\n";
  return job;
}

int run_fit(const FitArgs& a) {
  FitRequestView view;
  view.config = a.config;
  view.data = a.data;
  view.format = a.format;
  view.out = a.out;
  view.plot = a.plot;
  view.fix = a.fix;
  view.print_config = a.print_config;
  int rc = 0;
  if (run_mechanical_fit(view, &rc)) return rc;

  io::FitConfig cfg = io::load_fit_config(a.config);
  auto& o = cfg.options;
  for (const auto& f : a.fix) {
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
  if (!a.loss.empty()) {
    o.loss = a.loss == "huber" ? identify::LossKind::Huber : a.loss == "cauchy" ? identify::LossKind::Cauchy
                                                                                : identify::LossKind::Squared;
    cfg.sources.set("identify.loss", a.loss, "cli (--loss)");
  }
  if (a.loss_scale > 0) o.loss_scale = a.loss_scale, cfg.sources.set("identify.loss_scale", io::format_double(a.loss_scale), "cli (--loss-scale)");
  if (a.starts > 0) o.max_starts = a.starts, cfg.sources.set("identify.starts", std::to_string(a.starts), "cli (--starts)");
  if (a.seed >= 0) o.seed = static_cast<unsigned>(a.seed), cfg.sources.set("identify.seed", std::to_string(a.seed), "cli (--seed)");
  if (a.gear_ratio > 0) o.gear_ratio = a.gear_ratio, cfg.sources.set("identify.gear_ratio", io::format_double(a.gear_ratio), "cli (--gear-ratio)");
  std::vector<std::string> files = a.data.empty() ? cfg.files : a.data;
  if (!a.data.empty()) {
    std::string t;
    for (const auto& f : a.data) t += (t.empty() ? "" : ", ") + f;
    cfg.sources.set("data.files", "[" + t + "]", "cli (--data)");
  }
  std::string err;
  if (!o.IsValid(&err)) throw InputError(a.config.empty() ? "command line" : a.config, err);
  if (a.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  if (files.empty())
    throw InputError(a.config.empty() ? "command line" : a.config,
                     "no data: give --data FILE.csv (repeatable) or data.files in the config");
  io::LoadedData d = io::read_measurements(files, cfg.data);
  for (auto& m : d.time) {
    m.position_noise_rad = cfg.position_noise_rad;
    m.velocity_noise_rad_s = cfg.velocity_noise_rad_s;
    m.current_noise_A = cfg.current_noise_A;
  }
  o.verbose = !a.quiet;
  if (!a.quiet) {
    size_t n = 0;
    for (const auto& m : d.time) n += m.size();
    std::fprintf(stderr, "fit: %zu time record(s) (%zu samples), %zu frequency record(s)\n", d.time.size(), n,
                 d.frequency.size());
  }
  const identify::FitSummary s = identify::fit(d.time, d.frequency, o);
  io::FitContext ctx;
  ctx.joint_name = cfg.joint_name;
  ctx.data_files = files;
  ctx.config = a.config;
  const bool failed = s.status == identify::FitStatus::NumericalFailure;
  std::string text;
  switch (a.format) {
    case Format::Json: text = io::fit_json(s, ctx).dump(2) + "\n"; break;
    case Format::Csv: text = io::fit_csv(s); break;
    case Format::Table: text = io::fit_text(s, ctx); break;
  }
  // All files of the run are committed together: an unwritable path (exit 2) or a failed plot
  // (exit 1) leaves none of them.
  io::OutputSet outputs;
  if (!failed && !a.out.empty()) outputs.stage(a.out, io::fit_yaml(s, ctx));
  if (!a.report.empty()) outputs.stage(a.report, text);
  std::cout << text;
  std::cout.flush();
  if (!failed && !a.plot.empty()) {
    const io::PlotJob job = plot_job(s, d.time);
    std::string perr;
    if (job.script.empty()) std::cerr << "fit: --plot draws time records only; nothing drawn\n";
    else if (!io::draw_plot(job, a.plot, &outputs, &perr)) {
      std::cerr << "fit: " << perr << "\nfit: no output file written\n";
      return 1;
    }
  }
  outputs.commit();
  if (failed) std::cerr << "fit: " << s.message << "\n";
  return (failed || s.status == identify::FitStatus::NoConvergence) ? 1 : 0;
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
      "phase_deg. Keys: datasets/README.md.\n"
      "Examples:\n"
      "  jointdyn fit --data datasets/paper_joint1_step.csv\n"
      "  jointdyn fit --data datasets/paper_joint1_prbs.csv --data datasets/paper_joint1_chirp.csv --format json\n"
      "  jointdyn fit --data datasets/heavy_position_only_prbs.csv --fix R=1.2 --fix L=0.01\n"
      "  jointdyn fit configs/undcmotor_prbs.yaml --out FIT.yaml --plot FIT.svg\n"
      "  jointdyn margins FIT.yaml");
  sub->add_option("config,--config", a->config, "Fit config (YAML with data:/identify: sections; optional)")
      ->check(CLI::ExistingFile);
  sub->add_option("--data", a->data, "Measurement CSV (repeatable: records are fitted jointly, shared parameters)")
      ->check(CLI::ExistingFile);
  sub->add_option("--fix", a->fix, "Hold a parameter at a value, NAME=VALUE (repeatable), e.g. --fix R=2.5");
  sub->add_option("--initial", a->initial, "Start value, NAME=VALUE (repeatable); default: derived from the data");
  sub->add_option("--bound", a->bound, "Bounds, NAME=LO:HI (repeatable; either side may be empty), e.g. B=1e-6:1");
  sub->add_flag("--untie-ke", a->untie_ke, "Fit Ke separately from Kt (default: Kt = Ke, SI units)");
  sub->add_flag("--estimate-x0", a->estimate_x0, "Also fit each record's initial speed and current (q0 always is)");
  sub->add_flag("--estimate-offsets", a->estimate_offsets, "Also fit a constant offset of the speed and current sensors");
  sub->add_flag("--remove-mean", a->remove_mean, "Subtract the mean of voltage, speed and current (operating point)");
  sub->add_option("--loss", a->loss, "Residual loss: squared (default), huber or cauchy (robust to outliers)")
      ->check(CLI::IsMember({"squared", "huber", "cauchy"}));
  sub->add_option("--loss-scale", a->loss_scale, "Robust loss scale in noise sigmas (default 3)")->check(CLI::PositiveNumber);
  sub->add_option("--starts", a->starts, "Local solves at most (default 8; the first from the data-derived start)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--seed", a->seed, "Seed of the random restarts (default 1)")->check(CLI::NonNegativeNumber);
  sub->add_option("--gear-ratio", a->gear_ratio, "Gear ratio n (back-EMF on link speed is n Ke; default 1)")
      ->check(CLI::PositiveNumber);
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}, {"csv", Format::Csv}};
  sub->add_option("--format", a->format, "Report format on stdout: table (default), json or csv")
      ->transform(CLI::CheckedTransformer(fmts, CLI::ignore_case));
  sub->add_option("--out", a->out, "Write the fitted model as FIT.yaml (a joint config margins/bode/sweep/design/simulate accept)");
  sub->add_option("--report", a->report, "Also write the report (in --format) to this file");
  sub->add_option("--plot", a->plot, plot_option_help("measured and fitted traces with residuals"));
  sub->add_flag("--print-config", a->print_config, "Print the effective settings with their origins and exit");
  sub->add_flag("-q,--quiet", a->quiet, "No progress on stderr");
  sub->callback([a, exit_code]() { *exit_code = run_fit(*a); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(50, add_fit_command);
}  // namespace jointdyn::cli
