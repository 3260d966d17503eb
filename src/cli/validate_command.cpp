// jointdyn/cli/validate_command.cpp: `jointdyn validate FIT.yaml --data OTHER.csv` - how well a
// fitted model explains a record it was not fitted to. Parses, calls pipeline::validate, prints
// (the computations: pipeline/validate.hpp; the report: pipeline/validate_report.hpp).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "cli/fit_presentation.hpp"
#include "cli/units_option.hpp"
#include "core/display_units.hpp"
#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "io/render/plot.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/arm_identify.hpp"
#include "pipeline/validate.hpp"
#include "pipeline/validate_report.hpp"

namespace jointdyn::cli {
namespace {

struct ValidateArgs {
  std::string fit;
  std::vector<std::string> data;
  Format format = Format::Table;
  std::string out;
  std::string plot;
  bool print_config = false;
  double max_error_pct = -1.0;  //!< --max-error: exit 1 when the force relative error exceeds it
  bool no_closed_loop = false;
  std::string config;  //!< --config: a fit config whose data: block maps the record's columns/units
  std::string units;   //!< --units (table only)
};

std::string plot_name(const std::string& svg, size_t i, size_t n) {
  if (n == 1) return svg;
  const auto dot = svg.rfind('.');
  const std::string stem = dot == std::string::npos ? svg : svg.substr(0, dot);
  return stem + "_" + std::to_string(i + 1) + (dot == std::string::npos ? ".svg" : svg.substr(dot));
}

// Every picture is staged in *outputs; false (message printed) when one could not be drawn.
bool plot_mechanical(const std::string& svg_base, const pipeline::ValidationModel& model,
                     const pipeline::ValidateSummary& s, io::OutputSet* outputs) {
  const auto& recs = s.mechanical_records;
  for (size_t i = 0; i < recs.size(); ++i) {
    const auto& p = recs[i].prediction;
    std::string err;
    const std::string svg = plot_name(svg_base, i, recs.size());
    if (!plot_force(svg, "validate " + model.mechanical->method + " model on " + recs[i].path,
                    model.mechanical->experiment.force_si(), p.signals.t_s, p.signals.force, p.predicted, outputs,
                    &err)) {
      std::cerr << "jointdyn validate: " << err << "\n";
      return false;
    }
  }
  return true;
}

bool plot_voltage(const std::string& svg_base, const pipeline::ValidationModel& model,
                  const pipeline::ValidateSummary& s, io::OutputSet* outputs) {
  const auto& recs = s.voltage_records;
  for (size_t i = 0; i < recs.size(); ++i) {
    std::vector<io::ChartPanel> panels;
    for (auto& c : pipeline::validation_charts(recs[i])) panels.emplace_back(std::move(c));
    const io::PlotJob job = io::gnuplot_job(panels, "validate " + model.path + " on " + recs[i].source);
    std::string err;
    if (!io::draw_plot(job, plot_name(svg_base, i, recs.size()), outputs, &err)) {
      std::cerr << "jointdyn validate: " << err << "\n";
      return false;
    }
  }
  return true;
}

// An arm identification (`jointdyn fit ARM_CONFIG --out FILE`): torque predicted per joint.
int run_arm_validate(const ValidateArgs& a) {
  const std::pair<const char*, bool> joint_only[] = {{"--plot", !a.plot.empty()}, {"--print-config", a.print_config},
                                                     {"--max-error", a.max_error_pct >= 0}, {"--no-closed-loop", a.no_closed_loop},
                                                     {"--config", !a.config.empty()}, {"--units", !a.units.empty()},
                                                     {"--format csv", a.format == Format::Csv}};
  for (const auto& f : joint_only)
    if (f.second) throw InputError(f.first, "does not apply to an arm identification (" + a.fit + "); it takes --data, --format table|json, --out");
  const pipeline::ArmValidateRun run = pipeline::validate_arm_identification(a.fit, a.data);
  io::Json json;
  if (a.format == Format::Json) {
    json = pipeline::arm_validate_json(run);
    if (!json.contains("warnings")) json["warnings"] = io::Json::array();  // it prints none
  }
  const std::string out = a.format == Format::Json ? io::dump_json(json) + "\n" : pipeline::arm_validate_text(run);
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, out);
  std::cout << out;
  outputs.commit();
  for (const auto& p : run.predictions)
    if (!p.ok) return 1;
  return 0;
}

int run_validate(const ValidateArgs& a) {
  if (pipeline::is_arm_identification(a.fit)) return run_arm_validate(a);
  const pipeline::ValidationModel model = pipeline::load_validation_model(a.fit, a.config);
  const units::DisplayUnits shown = units::DisplayUnits::parse(a.units);
  if (model.mechanical && !shown.is_si())
    throw InputError("--units " + a.units, "a mechanical (current/force-driven) model's table prints percentages "
                                           "only; --units applies to voltage-driven models");
  if (a.print_config) {
    std::cout << model.sources().to_text();
    return 0;
  }
  pipeline::ValidateOptions o;
  o.max_error_pct = a.max_error_pct;
  o.closed_loop = !a.no_closed_loop;
  const pipeline::ValidateSummary s = pipeline::validate(model, a.data, o);
  if (!s.failure.empty()) {
    std::cerr << "jointdyn validate: " << s.failure << "\n";
    return 1;
  }
  std::string out;
  switch (a.format) {
    case Format::Json: {
      io::Json j = pipeline::validate_json(model, s);
      if (!j.contains("warnings")) j["warnings"] = io::Json::array();  // it prints none
      out = io::dump_json(j) + "\n";
      break;
    }
    case Format::Csv: out = pipeline::validate_csv(model, s); break;
    case Format::Table: out = pipeline::validate_text(model, s, shown); break;
  }
  // The report and every plot are committed together: a failed plot (exit 1) writes none.
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, out);
  if (!a.plot.empty()) {
    const bool ok = s.mechanical ? plot_mechanical(a.plot, model, s, &outputs) : plot_voltage(a.plot, model, s, &outputs);
    if (!ok) {
      std::cout << out;
      std::cerr << "jointdyn validate: no output file written\n";
      return 1;
    }
  }
  outputs.commit();
  if (!a.plot.empty()) {
    const size_t n = s.mechanical ? s.mechanical_records.size() : s.voltage_records.size();
    for (size_t i = 0; i < n; ++i) std::cerr << "jointdyn validate: wrote " << plot_name(a.plot, i, n) << "\n";
  }
  std::cout << out;
  std::cout.flush();
  return s.pass ? 0 : 1;
}

void add_validate_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* sub = app.add_subcommand("validate", "Check a fitted model on a record it was not fitted to");
  sub->footer(
      "Voltage-driven models (FIT.yaml from a voltage fit, or any joint config) are simulated with each\n"
      "record's voltage (exact ZOH) and every measured channel is compared (fit % and relative error).\n"
      "Mechanical fits (current/torque/force-driven, IDIM-LS): the relative error\n"
      "100 ||F - F_model|| / ||F|| and fit percent 100 (1 - ||F - F_model|| / ||F - mean F||) of the force (or\n"
      "torque) the model predicts from each record's motion, processed exactly as in the fit. When the\n"
      "experiment has a controller: section and a reference column, the closed loop is also simulated\n"
      "from the reference and compared with the measured position, speed and force.\n"
      "An arm identification (`jointdyn fit ARM_CONFIG --data LOG.csv --out arm_fit.json`): per joint the fit %,\n"
      "rms and largest error of the torque it predicts on each record (JSON joints[]: name, fit_pct, rms_error_Nm,\n"
      "max_error_Nm), processed as in the fit.\n"
      "Exit codes: 0 ok, 1 a record exceeds --max-error (or cannot be processed), 2 bad input.\n"
      "Examples:\n"
      "  jointdyn fit configs/emps.yaml --data ../shared/data/real/emps/emps_train.csv --out emps_fit.yaml\n"
      "  jointdyn validate emps_fit.yaml --data ../shared/data/real/emps/emps_test_pulses.csv\n"
      "  jointdyn validate emps_fit.yaml --data ../shared/data/real/emps/emps_test_pulses.csv --format json \\\n"
      "      --max-error 6.5 --plot pulses.svg\n"
      "  jointdyn fit --data datasets/servo_prbs.csv --out servo_fit.yaml\n"
      "  jointdyn validate servo_fit.yaml --data datasets/servo_step.csv --plot servo_step.svg\n"
      "  jointdyn validate servo_fit.yaml --data datasets/servo_step.csv --units deg,rpm,mA   # rms errors in deg, rpm, mA\n"
      "  jointdyn arm configs/puma560.yaml --simulate --step joint2=0.5 --duration 4 --loop-gain 250 --sample-rate 1000 --out sim.csv\n"
      "  jointdyn fit configs/puma560.yaml --data sim.csv --cutoff-hz 20 --out arm_fit.json  # exit 1\n"
      "  jointdyn validate arm_fit.json --data sim.csv --format json");
  sub->add_option("fit,--fit", args->fit, "Fit result (YAML) written by `jointdyn fit --out`")
      ->required()
      ->check(kExistingFile);
  sub->add_option("--data", args->data, "Record(s) to validate on (CSV with the experiment's columns); repeatable")
      ->check(kExistingFile);
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}, {"csv", Format::Csv}};
  sub->add_option("--format", args->format, "Output format: table (default), json or csv")
      ->transform(choice_of(fmts));
  sub->add_option("--out", args->out, "Also write the report to this file (written whole or not at all)");
  sub->add_option("--plot", args->plot,
                  plot_option_help("measured vs model (force and error, or every channel)") +
                      "; one file per record, numbered when several");
  sub->add_flag("--print-config", args->print_config,
                "Print the fit's settings with where each came from and exit");
  sub->add_option("--max-error", args->max_error_pct,
                  "Fail (exit 1) when a record's force relative error exceeds this [%], e.g. 6.5")
      ->check(kNonNegative);
  add_units_option(sub, &args->units);
  sub->add_flag("--no-closed-loop", args->no_closed_loop, "Skip the closed-loop simulation");
  sub->add_option("--config", args->config,
                  "Voltage-driven models only: a fit config whose data: block maps the record's column names "
                  "and units (default: time_s, voltage_V, position_rad, velocity_rad_s, current_A)")
      ->check(kExistingFile);
  sub->callback([args, exit_code]() { *exit_code = run_validate(*args); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(60, add_validate_command);
}  // namespace jointdyn::cli
