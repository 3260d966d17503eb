// jointdyn/cli/mechanical_fit.cpp: `jointdyn fit` for current-, torque- or force-driven records
// (an `experiment:` section with input: current|torque|force): IDIM-LS of
// gain * u = J q'' + B q' + Fc sign(q') + offset (identify/mechanical.hpp). Also the report and
// plot helpers `jointdyn validate` shares (declared again in validate_command.cpp).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/fit_hooks.hpp"
#include "core/error.hpp"
#include "identify/mechanical.hpp"
#include "io/experiment_config.hpp"
#include "io/output.hpp"
#include "io/plot.hpp"
#include "io/text.hpp"

namespace jointdyn::cli {
namespace mech {

//! "gain * u = J q'' + B q' + Fc sign(q') + offset" for the configured terms.
std::string model_equation(const identify::MechanicalTerms& t) {
  std::string s = "gain * u = J q''";
  if (!t.asymmetric) {
    if (t.viscous) s += " + B q'";
    if (t.coulomb) s += " + Fc sign(q')";
  } else {
    if (t.viscous) s += " + B_pos q' [q'>0] + B_neg q' [q'<0]";
    if (t.coulomb) s += " + Fc_pos [q'>0] - Fc_neg [q'<0]";
  }
  if (t.offset) s += " + offset";
  return s;
}

std::string param_meaning(const std::string& name, bool prismatic) {
  if (name == "J") return prismatic ? "mass (inertia) M" : "inertia";
  if (name == "B") return "viscous friction";
  if (name == "Fc") return "Coulomb friction";
  if (name == "B_pos") return "viscous friction, q' > 0";
  if (name == "B_neg") return "viscous friction, q' < 0";
  if (name == "Fc_pos") return "Coulomb friction, q' > 0";
  if (name == "Fc_neg") return "Coulomb friction, q' < 0";
  if (name == "offset") return prismatic ? "constant force" : "constant torque";
  return "";
}

//! Why R, L and Ke are absent, and what Kt is, for this kind of input.
io::Json not_identifiable_json(const io::ExperimentConfig& c) {
  const std::string why = std::string("the record is ") + io::to_string(c.input) +
                          "-driven: the amplifier imposes the " +
                          (c.input == io::InputKind::Current ? "current" : "drive") +
                          ", so the armature voltage equation (R, L, back-EMF) never enters the data";
  io::Json j = io::Json::object();
  for (const char* p : {"R", "L", "Ke"}) j[p] = why;
  if (c.input == io::InputKind::Current)
    j["Kt"] = "not identified: given as drive_gain (" + io::format_double(c.idim.input_gain) +
              "); only the products J/Kt, B/Kt, ... are determined by a current-driven record";
  return j;
}

//! Measured vs predicted force (or torque) and the error over time, as an SVG (gnuplot), staged
//! as `svg` in *outputs. Returns false with *error set when gnuplot is missing or fails.
bool plot_force(const std::string& svg, const std::string& title, const std::string& force_unit,
                const std::vector<double>& t, const std::vector<double>& measured,
                const std::vector<double>& predicted, io::OutputSet* outputs, std::string* error) {
  std::ostringstream f;
  f.precision(10);
  f << "# t_s measured predicted error\n";
  for (size_t k = 0; k < t.size(); ++k)
    f << t[k] << " " << measured[k] << " " << predicted[k] << " " << measured[k] - predicted[k] << "\n";
  const std::string data = "force.dat";
  const std::string body = "set title '" + title + "' noenhanced\nset xlabel 'time [s]'\nset ylabel 'force [" +
                           force_unit + "]'\nset grid\nset key top left\nplot '" + data +
                           "' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'measured (gain * u)', '" + data +
                           "' using 1:3 with lines lw 1.5 dt 2 lc rgb '#d62728' title 'model', '" + data +
                           "' using 1:4 with lines lw 1 lc rgb '#444444' title 'error'";
  return io::draw_plot({body, {{data, f.str()}}}, svg, outputs, error);
}

io::Json params_json(const std::vector<std::string>& names, const std::vector<double>& values,
                     const std::vector<double>& stddev, bool prismatic, const std::vector<bool>& fixed) {
  io::Json p = io::Json::object();
  for (size_t i = 0; i < names.size(); ++i) {
    io::Json e = {{"value", io::json_number(values[i])},
                  {"std", io::json_number(stddev[i])},
                  {"relative_std_pct", io::json_number(100.0 * stddev[i] / std::abs(values[i]))},
                  {"unit", identify::mechanical_param_unit(names[i], prismatic)},
                  {"meaning", param_meaning(names[i], prismatic)}};
    if (i < fixed.size() && fixed[i]) e["fixed"] = true;
    p[names[i]] = e;
  }
  return p;
}

std::vector<std::vector<std::string>> params_rows(const std::vector<std::string>& names,
                                                  const std::vector<double>& values,
                                                  const std::vector<double>& stddev, bool prismatic) {
  std::vector<std::vector<std::string>> rows{{"param", "value", "std", "rel. std %", "unit", "meaning"}};
  for (size_t i = 0; i < names.size(); ++i)
    rows.push_back({names[i], io::format_number(values[i], 6),
                    std::isnan(stddev[i]) ? std::string("fixed") : io::format_number(stddev[i], 4),
                    std::isnan(stddev[i]) ? std::string("-") : io::format_number(100.0 * stddev[i] / std::abs(values[i]), 3),
                    identify::mechanical_param_unit(names[i], prismatic), param_meaning(names[i], prismatic)});
  return rows;
}

std::string processing_text(const io::ExperimentConfig& c) {
  return "Butterworth order " + std::to_string(c.idim.filter_order) + " at " + io::format_number(c.idim.cutoff_Hz, 4) +
         " Hz (filtfilt), central differences, " + std::to_string(c.idim.edge_samples) +
         " edge samples dropped, decimation x" + std::to_string(c.idim.decimation);
}

io::Json processing_json(const io::ExperimentConfig& c) {
  return {{"filter", "butterworth"},
          {"filter_order", c.idim.filter_order},
          {"cutoff_Hz", c.idim.cutoff_Hz},
          {"zero_phase", true},
          {"derivatives", "central differences"},
          {"edge_samples", c.idim.edge_samples},
          {"decimation", c.idim.decimation}};
}

}  // namespace mech

namespace {

int run(const FitRequestView& req, const io::ExperimentConfig& cfg_in) {
  io::ExperimentConfig cfg = cfg_in;
  for (const auto& f : req.fix) {
    const auto eq = f.find('=');
    double v;
    if (eq == std::string::npos || !io::parse_double(f.substr(eq + 1), &v) || !std::isfinite(v))
      throw InputError("--fix " + f, "expected NAME=NUMBER, e.g. --fix J=95");
    const std::string name = io::trim(f.substr(0, eq));
    const auto names = identify::mechanical_param_names(cfg.idim.terms);
    bool known = false;
    for (const auto& n : names) known = known || n == name;
    if (!known) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      const std::string hint = io::closest_match(name, names);
      throw InputError("--fix " + f, "'" + name + "' is not a parameter of this mechanical model (" + list + ")" +
                                         (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
    }
    cfg.idim.fixed.push_back({name, v});
    cfg.sources.set("fix." + name, io::format_double(v), "cli (--fix)");
  }
  if (req.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  if (req.data.empty())
    throw InputError(req.config, "no record given: pass --data REC.csv (e.g. --data "
                                 "../shared/data/real/emps/emps_train.csv)");
  if (req.data.size() > 1)
    throw InputError("--data " + req.data[1], "the mechanical (IDIM-LS) fit takes one record; check the model on "
                                              "others with `jointdyn validate FIT.yaml --data OTHER.csv`");
  const io::MechanicalData data = io::read_mechanical_data(cfg, req.data[0]);
  const identify::IdimSummary s = identify::fit_idim(data.record, cfg.idim);
  if (s.status != identify::IdimStatus::Solved) {
    std::cerr << "jointdyn fit: " << s.BriefReport() << "\n";
    if (req.format == Format::Json) {
      io::Json j = {{"source", req.config},        {"data", req.data},          {"method", s.method},
                    {"status", to_string(s.status)}, {"message", s.message},      {"not_determined", s.weak}};
      std::cout << j.dump(2) << "\n";
    }
    return 1;
  }
  std::vector<double> values(s.theta.data(), s.theta.data() + s.theta.size());
  std::vector<double> stds(s.stddev.data(), s.stddev.data() + s.stddev.size());
  io::MechanicalFit fit;
  fit.experiment = cfg;
  fit.method = s.method;
  fit.names = s.names;
  fit.values = values;
  fit.stddev = stds;
  for (const auto& n : s.names) fit.units.push_back(identify::mechanical_param_unit(n, cfg.prismatic));
  fit.fitted_on = req.data[0];

  std::string out;
  const std::string force_unit = cfg.force_si();
  switch (req.format) {
    case Format::Json: {
      io::Json j = {{"source", req.config},
                    {"data", req.data},
                    {"experiment", cfg.name},
                    {"method", s.method},
                    {"model", mech::model_equation(cfg.idim.terms)},
                    {"input", io::to_string(cfg.input)},
                    {"joint_type", cfg.prismatic ? "prismatic" : "revolute"},
                    {"drive_gain", cfg.idim.input_gain},
                    {"status", to_string(s.status)},
                    {"params", mech::params_json(s.names, values, stds, cfg.prismatic, s.is_fixed)},
                    {"not_identifiable", mech::not_identifiable_json(cfg)},
                    {"relative_error_pct", io::json_number(s.relative_error_pct)},
                    {"fit_percent", io::json_number(s.fit_pct)},
                    {"condition_number", io::json_number(s.condition_number)},
                    {"residual_std", io::json_number(s.sigma)},
                    {"residual_unit", force_unit},
                    {"rows_used", s.rows_used},
                    {"samples", data.record.t_s.size()},
                    {"sample_rate_Hz", io::json_number(s.signals.sample_rate_Hz)},
                    {"processing", mech::processing_json(cfg)}};
      out = j.dump(2) + "\n";
      break;
    }
    case Format::Csv: {
      std::vector<std::vector<std::string>> rows{{"param", "value", "std", "unit"}};
      for (size_t i = 0; i < s.names.size(); ++i)
        rows.push_back({s.names[i], io::format_double(values[i]), io::format_double(stds[i]), fit.units[i]});
      out = io::format_csv(rows);
      break;
    }
    case Format::Table: {
      out = "jointdyn fit: " + req.config + " on " + req.data[0] + "\n";
      out += "experiment " + cfg.name + ": " + io::to_string(cfg.input) + "-driven " +
             (cfg.prismatic ? "prismatic" : "revolute") + " joint, gain " + io::format_double(cfg.idim.input_gain) +
             " " + force_unit + " per input unit\n";
      out += "method: " + s.method + " (" + mech::processing_text(cfg) + ")\n";
      out += "model:  " + mech::model_equation(cfg.idim.terms) + "\n\n";
      out += io::format_table(mech::params_rows(s.names, values, stds, cfg.prismatic));
      out += "\nrelative error " + io::format_number(s.relative_error_pct, 4) + " % (100 ||F - X theta|| / ||F||), fit " +
             io::format_number(s.fit_pct, 4) + " %, residual std " + io::format_number(s.sigma, 4) + " " + force_unit +
             "\ncondition number of the regressor " + io::format_number(s.condition_number, 4) + ", " +
             std::to_string(s.rows_used) + " rows after decimation (" + std::to_string(data.record.t_s.size()) +
             " samples at " + io::format_number(s.signals.sample_rate_Hz, 5) + " Hz)\n";
      out += "not identifiable: R, L, Ke (a " + std::string(io::to_string(cfg.input)) +
             "-driven record carries no electrical dynamics)";
      if (cfg.input == io::InputKind::Current) out += "; Kt is the given drive_gain";
      out += "\n";
      break;
    }
  }
  // FIT.yaml and the plot are committed together: a failed plot (exit 1) writes neither.
  io::OutputSet outputs;
  if (!req.out.empty())
    outputs.stage(req.out, io::mechanical_fit_yaml(fit, req.config, s.relative_error_pct, s.condition_number));
  if (!req.plot.empty()) {
    std::string err;
    if (!mech::plot_force(req.plot, "IDIM-LS fit: " + cfg.name + " on " + req.data[0], force_unit, s.signals.t_s,
                          s.signals.force, s.predicted, &outputs, &err)) {
      std::cout << out;
      std::cerr << "jointdyn fit: " << err << "\njointdyn fit: no output file written\n";
      return 1;
    }
  }
  outputs.commit();
  if (!req.out.empty())
    std::cerr << "jointdyn fit: wrote " << req.out << " (validate it with `jointdyn validate " << req.out
              << " --data OTHER.csv`)\n";
  if (!req.plot.empty()) std::cerr << "jointdyn fit: wrote " << req.plot << "\n";
  std::cout << out;
  std::cout.flush();
  return 0;
}

}  // namespace

bool run_mechanical_fit(const FitRequestView& request, int* exit_code) {
  if (request.config.empty()) return false;
  if (!io::is_mechanical_experiment(request.config)) return false;
  const auto cfg = io::load_experiment_config(request.config);
  if (!cfg || !cfg->mechanical()) return false;
  *exit_code = run(request, *cfg);
  return true;
}

}  // namespace jointdyn::cli
