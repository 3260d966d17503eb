// jointdyn/cli/validate_command.cpp: `jointdyn validate FIT.yaml --data OTHER.csv` - how well a
// fitted model explains a record it was not fitted to. Mechanical (IDIM-LS) fits: the force the
// model predicts from the record's own motion (relative error, fit percent), and with a
// `controller:` and a reference column, the closed loop simulated from the reference (position,
// velocity and force errors), as the EMPS benchmark's cross validation does.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "core/error.hpp"
#include "analysis/simulate.hpp"
#include "identify/idim.hpp"
#include "identify/mechanical.hpp"
#include "io/experiment_config.hpp"
#include "io/fit_config.hpp"
#include "io/measurement.hpp"
#include "io/model_config.hpp"
#include "io/output.hpp"
#include "io/plot.hpp"
#include "io/text.hpp"

namespace jointdyn::cli {

// Shared with the mechanical fit (defined in mechanical_fit.cpp).
namespace mech {
std::string model_equation(const identify::MechanicalTerms& t);
io::Json params_json(const std::vector<std::string>& names, const std::vector<double>& values,
                     const std::vector<double>& stddev, bool prismatic, const std::vector<bool>& fixed);
std::vector<std::vector<std::string>> params_rows(const std::vector<std::string>& names,
                                                  const std::vector<double>& values,
                                                  const std::vector<double>& stddev, bool prismatic);
std::string processing_text(const io::ExperimentConfig& c);
io::Json processing_json(const io::ExperimentConfig& c);
bool plot_force(const std::string& svg, const std::string& title, const std::string& force_unit,
                const std::vector<double>& t, const std::vector<double>& measured,
                const std::vector<double>& predicted, io::OutputSet* outputs, std::string* error);
}  // namespace mech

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
};

struct RecordResult {
  std::string path;
  identify::IdimPrediction prediction;
  bool closed_loop = false;
  bool added_input = false;  //!< the record's added_input_column was fed to the loop
  double position_error_pct = NAN, velocity_error_pct = NAN, force_error_cl_pct = NAN, position_fit_pct = NAN;
  size_t samples = 0;
};

std::string plot_name(const std::string& svg, size_t i, size_t n) {
  if (n == 1) return svg;
  const auto dot = svg.rfind('.');
  const std::string stem = dot == std::string::npos ? svg : svg.substr(0, dot);
  return stem + "_" + std::to_string(i + 1) + (dot == std::string::npos ? ".svg" : svg.substr(dot));
}

int run_mechanical(const ValidateArgs& a, const io::MechanicalFit& fit) {
  const io::ExperimentConfig& cfg = fit.experiment;
  if (a.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  if (a.data.empty())
    throw InputError(a.fit, "no record given: pass --data OTHER.csv (e.g. --data "
                            "../shared/data/real/emps/emps_test_pulses.csv)");
  const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(fit.values.data(),
                                                                 static_cast<Eigen::Index>(fit.values.size()));
  std::vector<RecordResult> results;
  for (const auto& path : a.data) {
    const io::MechanicalData d = io::read_mechanical_data(cfg, path);
    RecordResult r;
    r.path = path;
    r.samples = d.record.t_s.size();
    r.prediction = identify::predict_idim(d.record, cfg.idim, theta);
    if (r.prediction.status != identify::IdimStatus::Solved) {
      std::cerr << "jointdyn validate: " << path << ": " << r.prediction.message << "\n";
      return 1;
    }
    if (cfg.controller && !d.reference.empty() && !a.no_closed_loop) {
      const identify::PositionLoop loop{cfg.controller->kp_1_s, cfg.controller->kv, cfg.controller->saturation};
      const auto sim = identify::simulate_closed_loop(cfg.idim.terms, theta, cfg.idim.input_gain, loop, d.record.t_s,
                                                      d.reference, d.record.position.front(), 10, d.added_input);
      r.added_input = !d.added_input.empty();
      std::vector<double> F(r.samples), Fs(r.samples), v_meas;
      for (size_t k = 0; k < r.samples; ++k) {
        F[k] = cfg.idim.input_gain * d.record.input[k];
        Fs[k] = cfg.idim.input_gain * sim.input[k];
      }
      // Measured speed for comparison: the same zero-phase filter and central differences as IDIM.
      const auto bw = identify::butterworth_lowpass(cfg.idim.filter_order, cfg.idim.cutoff_Hz,
                                                    r.prediction.signals.sample_rate_Hz);
      v_meas = identify::central_difference(identify::filtfilt(bw, d.record.position),
                                            1.0 / r.prediction.signals.sample_rate_Hz);
      r.closed_loop = true;
      r.position_error_pct = identify::relative_error_pct(d.record.position, sim.position);
      r.position_fit_pct = identify::fit_percent(d.record.position, sim.position);
      r.velocity_error_pct = identify::relative_error_pct(v_meas, sim.velocity);
      r.force_error_cl_pct = identify::relative_error_pct(F, Fs);
    }
    results.push_back(std::move(r));
  }
  const std::string fu = cfg.force_si(), pu = cfg.position_si();
  bool pass = true;
  for (const auto& r : results)
    if (a.max_error_pct >= 0.0 && !(r.prediction.relative_error_pct <= a.max_error_pct)) pass = false;
  std::string out;
  switch (a.format) {
    case Format::Json: {
      io::Json recs = io::Json::array();
      for (const auto& r : results) {
        io::Json j = {{"data", r.path},
                      {"samples", r.samples},
                      {"rows_used", r.prediction.predicted.size()},
                      {"force_relative_error_pct", io::json_number(r.prediction.relative_error_pct)},
                      {"force_fit_percent", io::json_number(r.prediction.fit_pct)}};
        if (r.closed_loop)
          j["closed_loop"] = {{"added_input", r.added_input},
                              {"position_relative_error_pct", io::json_number(r.position_error_pct)},
                              {"position_fit_percent", io::json_number(r.position_fit_pct)},
                              {"velocity_relative_error_pct", io::json_number(r.velocity_error_pct)},
                              {"force_relative_error_pct", io::json_number(r.force_error_cl_pct)}};
        else
          j["closed_loop"] = nullptr;
        recs.push_back(j);
      }
      io::Json j = {{"fit", a.fit},
                    {"fitted_on", fit.fitted_on},
                    {"method", fit.method},
                    {"model", mech::model_equation(cfg.idim.terms)},
                    {"params", mech::params_json(fit.names, fit.values, fit.stddev, cfg.prismatic, {})},
                    {"processing", mech::processing_json(cfg)},
                    {"records", recs},
                    {"max_error_pct", a.max_error_pct >= 0.0 ? io::json_number(a.max_error_pct) : io::Json(nullptr)},
                    {"pass", pass}};
      out = j.dump(2) + "\n";
      break;
    }
    case Format::Csv: {
      std::vector<std::vector<std::string>> rows{{"data", "force_relative_error_pct", "force_fit_percent",
                                                  "position_relative_error_pct", "velocity_relative_error_pct",
                                                  "closed_loop_force_relative_error_pct"}};
      for (const auto& r : results)
        rows.push_back({r.path, io::format_double(r.prediction.relative_error_pct),
                        io::format_double(r.prediction.fit_pct), io::format_double(r.position_error_pct),
                        io::format_double(r.velocity_error_pct), io::format_double(r.force_error_cl_pct)});
      out = io::format_csv(rows);
      break;
    }
    case Format::Table: {
      out = "jointdyn validate: " + a.fit + " (" + fit.method + ", fitted on " + fit.fitted_on + ")\n";
      out += "model: " + mech::model_equation(cfg.idim.terms) + "\n";
      out += io::format_table(mech::params_rows(fit.names, fit.values, fit.stddev, cfg.prismatic)) + "\n";
      std::vector<std::vector<std::string>> rows{{"record", "force rel. err %", "force fit %", "closed loop: q err %",
                                                  "q' err %", "force err %"}};
      for (const auto& r : results)
        rows.push_back({r.path, io::format_number(r.prediction.relative_error_pct, 4),
                        io::format_number(r.prediction.fit_pct, 4),
                        r.closed_loop ? io::format_number(r.position_error_pct, 3) : "-",
                        r.closed_loop ? io::format_number(r.velocity_error_pct, 3) : "-",
                        r.closed_loop ? io::format_number(r.force_error_cl_pct, 3) : "-"});
      out += io::format_table(rows);
      out += "force: the model's " + fu + " from the record's filtered motion (" + mech::processing_text(cfg) +
             ") vs gain * input; relative error 100 ||F - F_model|| / ||F||, fit 100 (1 - ||F - F_model|| / ||F - "
             "mean F||)\n";
      if (!results.empty() && results.front().closed_loop)
        out += "closed loop: the model driven by the record's reference through the controller (kp " +
               io::format_number(cfg.controller->kp_1_s, 5) + " 1/s, kv " + io::format_number(cfg.controller->kv, 5) +
               "), compared with the measured position [" + pu + "], speed and force\n";
      if (a.max_error_pct >= 0.0)
        out += std::string(pass ? "PASS" : "FAIL") + ": force relative error " + (pass ? "<=" : ">") + " " +
               io::format_number(a.max_error_pct, 4) + " %\n";
      break;
    }
  }
  // The report and every plot are committed together: a failed plot (exit 1) writes none.
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, out);
  if (!a.plot.empty()) {
    for (size_t i = 0; i < results.size(); ++i) {
      const auto& p = results[i].prediction;
      std::string err;
      const std::string svg = plot_name(a.plot, i, results.size());
      if (!mech::plot_force(svg, "validate " + fit.method + " model on " + results[i].path, fu, p.signals.t_s,
                            p.signals.force, p.predicted, &outputs, &err)) {
        std::cout << out;
        std::cerr << "jointdyn validate: " << err << "\njointdyn validate: no output file written\n";
        return 1;
      }
    }
  }
  outputs.commit();
  if (!a.plot.empty())
    for (size_t i = 0; i < results.size(); ++i)
      std::cerr << "jointdyn validate: wrote " << plot_name(a.plot, i, results.size()) << "\n";
  std::cout << out;
  std::cout.flush();
  return pass ? 0 : 1;
}

// A voltage-driven joint model (FIT.yaml from the voltage path, or any joint config): simulate it
// with the record's voltage (exact ZOH, from the first measured position/speed, zero current)
// and compare every measured channel.
struct ChannelResult {
  std::string name, unit;
  double fit_pct = NAN, rel_err_pct = NAN;
  std::vector<double> t, y, yhat;
};

int run_voltage(const ValidateArgs& a) {
  io::ModelConfig model;
  try {
    model = io::load_model_config(a.fit);
  } catch (const InputError& e) {
    throw InputError(e.where(), e.message() + " (validate needs a fit result: a mechanical FIT.yaml from an "
                                              "experiment: config such as configs/emps.yaml, or a joint model)");
  }
  if (model.joints.size() != 1) throw InputError(a.fit, "validate takes one joint; this config has an arm");
  io::DataMapping map;
  if (!a.config.empty()) map = io::load_fit_config(a.config).data;
  if (a.print_config) {
    std::cout << model.sources.to_text();
    return 0;
  }
  if (a.data.empty()) throw InputError(a.fit, "no record given: pass --data OTHER.csv");
  const io::LoadedData d = io::read_measurements(a.data, map);
  if (d.time.empty()) throw InputError(a.data.front(), "validate compares time-domain records; this is a frequency response");
  const model::Lumped<double> p = model::lump(model.joints[0]);
  io::Json recs = io::Json::array();
  std::vector<std::vector<std::string>> rows{{"record", "channel", "fit %", "rel. err %"}};
  std::vector<std::vector<std::string>> csv{{"data", "channel", "fit_percent", "relative_error_pct"}};
  std::vector<std::vector<ChannelResult>> all;
  for (const auto& m : d.time) {
    analysis::SimulateOptions so;
    so.q0_rad = m.has_position() ? m.position_rad.front() : 0.0;
    so.qd0_rad_s = m.has_velocity() ? m.velocity_rad_s.front() : 0.0;
    const analysis::Trajectory tr = analysis::simulate(p, m.t_s, m.voltage_V, so);
    std::vector<ChannelResult> ch;
    auto add = [&](const char* name, const char* unit, const std::vector<double>& y, const std::vector<double>& yh) {
      if (y.empty()) return;
      ChannelResult c{name, unit, identify::fit_percent(y, yh), identify::relative_error_pct(y, yh), m.t_s, y, yh};
      ch.push_back(c);
    };
    add("position", "rad", m.position_rad, tr.position_rad);
    add("velocity", "rad/s", m.velocity_rad_s, tr.velocity_rad_s);
    add("current", "A", m.current_A, tr.current_A);
    io::Json jc = io::Json::object();
    for (const auto& c : ch) {
      jc[c.name] = {{"fit_percent", io::json_number(c.fit_pct)}, {"relative_error_pct", io::json_number(c.rel_err_pct)},
                    {"unit", c.unit}};
      rows.push_back({m.source, c.name, io::format_number(c.fit_pct, 4), io::format_number(c.rel_err_pct, 4)});
      csv.push_back({m.source, c.name, io::format_double(c.fit_pct), io::format_double(c.rel_err_pct)});
    }
    recs.push_back({{"data", m.source}, {"samples", m.size()}, {"channels", jc}});
    all.push_back(ch);
  }
  bool pass = true;
  for (const auto& ch : all)
    for (const auto& c : ch)
      if (a.max_error_pct >= 0.0 && !(c.rel_err_pct <= a.max_error_pct)) pass = false;
  std::string out;
  switch (a.format) {
    case Format::Json:
      out = io::Json{{"fit", a.fit},
                     {"method", "simulation (exact ZOH) from the record's voltage"},
                     {"joint", model.joints[0].name},
                     {"records", recs},
                     {"max_error_pct", a.max_error_pct >= 0.0 ? io::json_number(a.max_error_pct) : io::Json(nullptr)},
                     {"pass", pass}}
                .dump(2) +
            "\n";
      break;
    case Format::Csv: out = io::format_csv(csv); break;
    case Format::Table:
      out = "jointdyn validate: " + a.fit + " (voltage-driven joint '" + model.joints[0].name +
            "', simulated with each record's voltage, exact ZOH)\n" + io::format_table(rows) +
            "fit 100 (1 - ||y - y_model|| / ||y - mean y||), relative error 100 ||y - y_model|| / ||y||\n";
      if (a.max_error_pct >= 0.0)
        out += std::string(pass ? "PASS" : "FAIL") + ": every channel's relative error " + (pass ? "<=" : "> ") + " " +
               io::format_number(a.max_error_pct, 4) + " %\n";
      break;
  }
  // The report and every plot are committed together: a failed plot (exit 1) writes none.
  io::OutputSet outputs;
  if (!a.out.empty()) outputs.stage(a.out, out);
  if (!a.plot.empty()) {
    for (size_t i = 0; i < all.size(); ++i) {
      io::PlotJob job;
      job.script = "set multiplot layout " + std::to_string(all[i].size()) + ",1 title 'validate " + a.fit + " on " +
                   d.time[i].source + "' noenhanced\nset grid\n";
      for (const auto& c : all[i]) {
        const std::string name = c.name + ".dat";
        std::ostringstream f;
        const size_t step = std::max<size_t>(1, c.t.size() / 5000);
        for (size_t k = 0; k < c.t.size(); k += step) f << c.t[k] << " " << c.y[k] << " " << c.yhat[k] << "\n";
        job.data.emplace_back(name, f.str());
        job.script += "set ylabel '" + c.name + " [" + c.unit + "]'\nset xlabel 'time [s]'\nplot '" + name +
                      "' using 1:2 with lines lw 1 title 'measured', '' using 1:3 with lines lw 2 dt 2 title 'model'\n";
      }
      job.script += "unset multiplot\n";
      std::string err;
      if (!io::draw_plot(job, plot_name(a.plot, i, all.size()), &outputs, &err)) {
        std::cout << out;
        std::cerr << "jointdyn validate: " << err << "\njointdyn validate: no output file written\n";
        return 1;
      }
    }
  }
  outputs.commit();
  if (!a.plot.empty())
    for (size_t i = 0; i < all.size(); ++i)
      std::cerr << "jointdyn validate: wrote " << plot_name(a.plot, i, all.size()) << "\n";
  std::cout << out;
  std::cout.flush();
  return pass ? 0 : 1;
}

int run_validate(const ValidateArgs& a) {
  const auto mfit = io::load_mechanical_fit(a.fit);
  if (mfit) {
    if (!a.config.empty())
      throw InputError("--config " + a.config, "a mechanical fit carries its own experiment: columns; drop --config");
    return run_mechanical(a, *mfit);
  }
  return run_voltage(a);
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
      "Exit codes: 0 ok, 1 a record exceeds --max-error (or cannot be processed), 2 bad input.\n"
      "Examples:\n"
      "  jointdyn fit configs/emps.yaml --data ../shared/data/real/emps/emps_train.csv --out emps_fit.yaml\n"
      "  jointdyn validate emps_fit.yaml --data ../shared/data/real/emps/emps_test_pulses.csv\n"
      "  jointdyn validate emps_fit.yaml --data ../shared/data/real/emps/emps_test_pulses.csv --format json \\\n"
      "      --max-error 6.5 --plot pulses.svg\n"
      "  jointdyn fit --data datasets/servo_prbs.csv --out servo_fit.yaml\n"
      "  jointdyn validate servo_fit.yaml --data datasets/servo_step.csv --plot servo_step.svg");
  sub->add_option("fit,--fit", args->fit, "Fit result (YAML) written by `jointdyn fit --out`")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--data", args->data, "Record(s) to validate on (CSV with the experiment's columns); repeatable")
      ->check(CLI::ExistingFile);
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}, {"csv", Format::Csv}};
  sub->add_option("--format", args->format, "Output format: table (default), json or csv")
      ->transform(CLI::CheckedTransformer(fmts, CLI::ignore_case));
  sub->add_option("--out", args->out, "Also write the report to this file (written whole or not at all)");
  sub->add_option("--plot", args->plot,
                  plot_option_help("measured vs model (force and error, or every channel)") +
                      "; one file per record, numbered when several");
  sub->add_flag("--print-config", args->print_config,
                "Print the fit's settings with where each came from and exit");
  sub->add_option("--max-error", args->max_error_pct,
                  "Fail (exit 1) when a record's force relative error exceeds this [%], e.g. 6.5")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-closed-loop", args->no_closed_loop, "Skip the closed-loop simulation");
  sub->add_option("--config", args->config,
                  "Voltage-driven models only: a fit config whose data: block maps the record's column names "
                  "and units (default: time_s, voltage_V, position_rad, velocity_rad_s, current_A)")
      ->check(CLI::ExistingFile);
  sub->callback([args, exit_code]() { *exit_code = run_validate(*args); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(60, add_validate_command);
}  // namespace jointdyn::cli
