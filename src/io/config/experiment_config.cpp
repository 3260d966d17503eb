// jointdyn/io/config/experiment_config.cpp: `experiment:` YAML -> ExperimentConfig, mechanical records
// from CSV, and the mechanical fit result (FIT.yaml) both ways.
#include "io/config/experiment_config.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/data/csv_table.hpp"
#include "io/config/model_config.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"
#include "io/config/yaml_reader.hpp"

namespace jointdyn::io {
namespace {

bool bool_or(MapReader& r, const std::string& key, bool fallback) {
  const std::string v =
      r.choice_or(key, fallback ? "true" : "false", {"true", "false", "yes", "no", "on", "off"});
  return v == "true" || v == "yes" || v == "on";
}

int int_or(MapReader& r, const std::string& key, int fallback, int lo, int hi) {
  const double v = r.number_or(key, fallback);
  if (!(v >= lo && v <= hi) || v != std::floor(v))
    throw InputError(r.where(key), "'" + r.prefix() + "." + key + "' = " + format_double(v) +
                                       " should be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi));
  return static_cast<int>(v);
}

double positive(MapReader& r, const std::string& key, double v, bool allow_zero = false) {
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
    throw InputError(r.where(key), "'" + r.prefix() + "." + key + "' = " + format_double(v) + " should be " +
                                       (allow_zero ? ">= 0" : "> 0"));
  return v;
}

double position_scale_of(const std::string& unit) {
  if (unit == "m" || unit == "rad") return 1.0;
  if (unit == "mm") return 1e-3;
  if (unit == "um") return 1e-6;
  if (unit == "deg") return 3.14159265358979323846 / 180.0;
  if (unit == "rev") return 2.0 * 3.14159265358979323846;
  return 0.0;
}

void record_where(MapReader& r, const std::vector<std::string>& keys, std::map<std::string, std::string>* where) {
  for (const auto& k : keys) (*where)[r.prefix() + "." + k] = r.where(k);
}

ExperimentConfig read_experiment(const YAML::Node& root, const std::string& path) {
  ExperimentConfig c;
  c.path = path;
  MapReader top(root, path, "", &c.sources);
  // The voltage-driven fit's sections would be read and then ignored here: refuse them.
  for (const char* s : {"identify", "data"})
    if (top.has(s))
      throw InputError(top.where(s), std::string("'") + s + ":' belongs to a voltage-driven fit config; an experiment: "
                       "config is fitted by IDIM-LS (records come from --data, fixed values from --fix, the loss "
                       "from --loss); remove the section");
  for (const auto& s : known_sections()) top.accept(s);
  top.finish();
  MapReader r(top.map("experiment"), path, "experiment", &c.sources);
  c.name = r.string_or("name", "experiment");
  // An experiment: section is IDIM-LS: every input kind but the voltage (choice_or refuses it).
  parse_input_kind(r.choice_or("input", "force", {"current", "torque", "force"}), &c.input);
  const std::string jt = r.choice_or("joint_type", c.input == InputKind::Force ? "prismatic" : "revolute",
                                     {"prismatic", "revolute"});
  c.prismatic = jt == "prismatic";
  if (c.input == InputKind::Force && !c.prismatic)
    throw InputError(r.where("joint_type"), "'experiment.input' = force needs joint_type: prismatic (a revolute "
                                            "joint is driven by a torque: input: torque)");
  if (c.input == InputKind::Torque && c.prismatic)
    throw InputError(r.where("joint_type"), "'experiment.input' = torque needs joint_type: revolute (a prismatic "
                                            "joint is driven by a force: input: force)");
  if (c.input == InputKind::Current && !r.has("drive_gain"))
    throw InputError(r.where(), "missing key 'experiment.drive_gain' (the torque or force constant that turns the "
                                "logged current into N m or N, e.g. Kt in N m/A)");
  c.idim.input_gain = r.number_or("drive_gain", 1.0);
  if (!std::isfinite(c.idim.input_gain) || c.idim.input_gain == 0.0)
    throw InputError(r.where("drive_gain"), "'experiment.drive_gain' = " + format_double(c.idim.input_gain) +
                                                " should be a finite, nonzero gain (force or torque per unit of the "
                                                "logged input)");
  c.position_unit = r.choice_or("position_unit", c.prismatic ? "m" : "rad", {"m", "mm", "um", "rad", "deg", "rev"});
  const bool linear_unit = c.position_unit == "m" || c.position_unit == "mm" || c.position_unit == "um";
  if (linear_unit != c.prismatic)
    throw InputError(r.where("position_unit"), "'experiment.position_unit' = " + c.position_unit + " does not fit a " +
                                                   (c.prismatic ? "prismatic joint (use m, mm or um)"
                                                                : "revolute joint (use rad, deg or rev)"));
  c.position_scale = position_scale_of(c.position_unit);
  c.time_unit = r.choice_or("time_unit", "s", {"s", "ms"});
  c.time_scale = c.time_unit == "ms" ? 1e-3 : 1.0;

  if (!r.has("columns"))
    throw InputError(r.where(), "missing key 'experiment.columns' (CSV column names: time, position, input)");
  MapReader cols(r.map("columns"), path, "experiment.columns", &c.sources);
  c.time_column = cols.string_or("time", "t_s");
  if (!cols.has("position"))
    throw InputError(cols.where(), "missing key 'experiment.columns.position' (the CSV column with the position)");
  c.position_column = cols.string_or("position", "");
  if (!cols.has("input"))
    throw InputError(cols.where(), "missing key 'experiment.columns.input' (the CSV column with the logged drive "
                                   "input: current, torque, force or amplifier command)");
  c.input_column = cols.string_or("input", "");
  c.reference_column = cols.string_or("reference", "");
  record_where(cols, {"time", "position", "input", "reference"}, &c.where);
  cols.finish();

  if (r.has("friction")) {
    MapReader f(r.map("friction"), path, "experiment.friction", &c.sources);
    c.idim.terms.viscous = bool_or(f, "viscous", true);
    c.idim.terms.coulomb = bool_or(f, "coulomb", true);
    c.idim.terms.asymmetric = bool_or(f, "asymmetric", false);
    c.idim.terms.offset = bool_or(f, "offset", !(c.idim.terms.asymmetric && c.idim.terms.coulomb));
    record_where(f, {"viscous", "coulomb", "offset", "asymmetric"}, &c.where);
    f.finish();
    if (c.idim.terms.asymmetric && c.idim.terms.coulomb && c.idim.terms.offset)
      throw InputError(f.has("offset") ? f.where("offset") : f.where("asymmetric"),
                       "'experiment.friction': offset with asymmetric Coulomb friction is collinear (Fc_pos and "
                       "Fc_neg already hold a constant force while moving); set offset: false or asymmetric: false");
  } else {
    r.accept("friction");
  }
  if (r.has("filter")) {
    MapReader f(r.map("filter"), path, "experiment.filter", &c.sources);
    c.idim.filter_order = int_or(f, "order", 4, 1, 16);
    c.idim.cutoff_Hz = positive(f, "cutoff_Hz", f.number_or("cutoff_Hz", 100.0));
    record_where(f, {"order", "cutoff_Hz"}, &c.where);
    f.finish();
  } else {
    r.accept("filter");
    c.where["experiment.filter.cutoff_Hz"] = r.where();
  }
  c.idim.decimation = int_or(r, "decimation", 10, 1, 1000);
  c.idim.edge_samples = int_or(r, "edge_samples", 50, 0, 100000);
  if (r.has("controller")) {
    MapReader k(r.map("controller"), path, "experiment.controller", &c.sources);
    ClosedLoopController ctl;
    ctl.kp_1_s = positive(k, "kp_1_s", k.number("kp_1_s", "position gain, 1/s"));
    ctl.kv = positive(k, "kv", k.number("kv", "velocity gain, input unit per (m/s) or per (rad/s)"));
    ctl.saturation = positive(k, "saturation", k.number_or("saturation", 0.0), true);
    ctl.added_input_column = k.string_or("added_input_column", "");
    record_where(k, {"kp_1_s", "kv", "saturation", "added_input_column"}, &c.where);
    k.finish();
    c.controller = ctl;
  } else {
    r.accept("controller");
  }
  record_where(r, {"name", "input", "joint_type", "drive_gain", "position_unit", "time_unit", "decimation",
                   "edge_samples", "columns", "friction", "filter", "controller"},
               &c.where);
  c.where["experiment"] = r.where();
  r.finish();
  return c;
}

std::string missing_column(const CsvTable& t, const std::string& col, const std::string& role,
                           const ExperimentConfig& cfg, const std::string& key) {
  std::string cols;
  for (const auto& h : t.header) cols += (cols.empty() ? "" : ", ") + h;
  const std::string hint = closest_match(col, t.header);
  return "no column '" + col + "' (the " + role + ", from " + cfg.where_key(key) + ")" +
         (hint.empty() ? "" : "; did you mean '" + hint + "'?") + "; columns here: " + cols;
}

}  // namespace

const char* to_string(InputKind k) {
  switch (k) {
    case InputKind::Current: return "current";
    case InputKind::Torque: return "torque";
    case InputKind::Force: return "force";
    case InputKind::Voltage: return "voltage";
  }
  return "?";
}
bool parse_input_kind(const std::string& word, InputKind* out) {
  for (InputKind k : {InputKind::Current, InputKind::Torque, InputKind::Force, InputKind::Voltage})
    if (word == to_string(k)) return *out = k, true;
  return false;
}

std::string ExperimentConfig::where_key(const std::string& dotted) const {
  auto it = where.find(dotted);
  if (it != where.end()) return it->second;
  auto e = where.find("experiment");
  return e == where.end() ? path : e->second;
}

namespace {
// experiment.input names a current, torque or force drive (the section is then ours to read).
bool mechanical_input(const YAML::Node& root) {
  const YAML::Node e = root["experiment"];
  if (!e.IsDefined() || !e.IsMap()) return false;
  const YAML::Node in = e["input"];
  if (!in.IsDefined() || !in.IsScalar()) return false;
  const std::string v = in.Scalar();
  if (v == "current" || v == "torque" || v == "force") return true;
  // A near miss ("curent") is ours too, so that the user gets the "did you mean" message.
  return v != "voltage" && closest_match(v, {"current", "torque", "force", "voltage"}) != "voltage" &&
         !closest_match(v, {"current", "torque", "force"}).empty();
}
}  // namespace

bool is_mechanical_experiment(const std::string& path) { return mechanical_input(load_yaml_file(path)); }

std::optional<ExperimentConfig> load_experiment_config(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  if (!mechanical_input(root)) return std::nullopt;
  return read_experiment(root, path);
}

MechanicalData read_mechanical_data(const ExperimentConfig& cfg, const std::string& csv_path) {
  CsvOptions o;
  o.min_rows = 2;
  const CsvTable t = read_csv(csv_path, o);
  MechanicalData d;
  d.path = csv_path;
  const std::string header_at = location(csv_path, 1);
  const int it = t.find(cfg.time_column), ip = t.find(cfg.position_column), iu = t.find(cfg.input_column);
  if (it < 0) throw InputError(header_at, missing_column(t, cfg.time_column, "time", cfg, "experiment.columns.time"));
  if (ip < 0)
    throw InputError(header_at, missing_column(t, cfg.position_column, "position", cfg, "experiment.columns.position"));
  if (iu < 0) throw InputError(header_at, missing_column(t, cfg.input_column, "input", cfg, "experiment.columns.input"));
  int ir = -1;
  if (!cfg.reference_column.empty()) {
    ir = t.find(cfg.reference_column);
    if (ir < 0)
      throw InputError(header_at, missing_column(t, cfg.reference_column, "reference position", cfg,
                                                 "experiment.columns.reference"));
  }
  const int ia = cfg.controller && !cfg.controller->added_input_column.empty()
                     ? t.find(cfg.controller->added_input_column)
                     : -1;
  const size_t n = t.rows();
  const auto& tc = t.columns[static_cast<size_t>(it)];
  for (size_t k = 0; k < n; ++k) {
    d.record.t_s.push_back(tc[k] * cfg.time_scale);
    d.record.position.push_back(t.columns[static_cast<size_t>(ip)][k] * cfg.position_scale);
    d.record.input.push_back(t.columns[static_cast<size_t>(iu)][k]);
    if (ir >= 0) d.reference.push_back(t.columns[static_cast<size_t>(ir)][k] * cfg.position_scale);
    if (ia >= 0) d.added_input.push_back(t.columns[static_cast<size_t>(ia)][k]);
  }
  for (size_t k = 1; k < n; ++k)
    if (!(d.record.t_s[k] > d.record.t_s[k - 1]))
      throw InputError(t.where(k), "column '" + cfg.time_column + "': time " + format_double(tc[k]) +
                                       " does not increase (previous row: " + format_double(tc[k - 1]) + ")");
  const double dt = (d.record.t_s[n - 1] - d.record.t_s[0]) / static_cast<double>(n - 1);
  for (size_t k = 1; k < n; ++k) {
    const double step = d.record.t_s[k] - d.record.t_s[k - 1];
    if (std::abs(step - dt) > cfg.idim.max_dt_deviation * dt)
      throw InputError(t.where(k), "column '" + cfg.time_column + "': sampling interval " + format_number(step, 6) +
                                       " s differs from the record's mean " + format_number(dt, 6) + " s by more than " +
                                       format_number(100 * cfg.idim.max_dt_deviation, 3) +
                                       " %; IDIM-LS needs uniform sampling (resample the record)");
  }
  const double nyquist = 0.5 / dt;
  if (!(cfg.idim.cutoff_Hz < nyquist))
    throw InputError(cfg.where_key("experiment.filter.cutoff_Hz"),
                     "'experiment.filter.cutoff_Hz' = " + format_double(cfg.idim.cutoff_Hz) +
                         " is not below the Nyquist frequency " + format_number(nyquist, 6) + " Hz of " + csv_path);
  const size_t need = 2 * static_cast<size_t>(cfg.idim.edge_samples) + 10 * static_cast<size_t>(cfg.idim.decimation) +
                      6 * static_cast<size_t>(cfg.idim.filter_order) + 8;
  if (n < need)
    throw InputError(location(csv_path, t.line_of_row.back()),
                     std::to_string(n) + " data rows; IDIM-LS with " + std::to_string(cfg.idim.edge_samples) +
                         " edge samples and decimation by " + std::to_string(cfg.idim.decimation) + " needs at least " +
                         std::to_string(need) + " (see " + cfg.where_key("experiment.decimation") + ")");
  return d;
}

std::pair<std::string, double> parse_mechanical_assignment(const std::string& text, const std::string& flag,
                                                           const identify::MechanicalTerms& terms) {
  const auto eq = text.find('=');
  double v;
  if (eq == std::string::npos || !parse_double(text.substr(eq + 1), &v) || !std::isfinite(v))
    throw InputError(flag + " " + text, "expected NAME=NUMBER, e.g. " + flag + " J=95");
  const std::string name = trim(text.substr(0, eq));
  const auto names = identify::mechanical_param_names(terms);
  for (const auto& n : names)
    if (n == name) return {name, v};
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::string hint = closest_match(name, names);
  throw InputError(flag + " " + text, "'" + name + "' is not a parameter of this mechanical model (" + list + ")" +
                                          (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
}

std::vector<identify::FittedParameter> MechanicalFit::parameters() const {
  std::vector<identify::FittedParameter> p;
  for (size_t i = 0; i < names.size(); ++i) {
    const bool f = i < fixed.size() && fixed[i];
    p.push_back({names[i], i < units.size() ? units[i] : identify::mechanical_param_unit(names[i], experiment.prismatic),
                 values[i], i < stddev.size() ? stddev[i] : std::nan(""), f,
                 !f && i < stddev.size() && std::isfinite(stddev[i])});
  }
  return p;
}

std::optional<MechanicalFit> load_mechanical_fit(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  const YAML::Node f = root["fit"];
  if (!mechanical_input(root)) return std::nullopt;
  ExperimentConfig exp = read_experiment(root, path);
  MechanicalFit fit;
  if (!f.IsDefined() || f.IsNull())
    throw InputError(where_of(path, root), "no 'fit:' section: this is an experiment config, not a fit result; "
                                           "write one with `jointdyn fit " + path + " --data REC.csv --out FIT.yaml`");
  MapReader r(f, path, "fit", &exp.sources);
  fit.method = r.choice_or("method", "IDIM-LS", {"IDIM-LS"});
  r.choice_or("model", "mechanical", {"mechanical"});
  fit.fitted_on = r.string_or("fitted_on", "");
  r.accept("source_config");
  r.accept("relative_error_pct");
  r.accept("condition_number");
  r.accept("not_identifiable");
  fit.loss = r.choice_or("loss", "squared", identify::loss_names());
  // `parameters:` as the voltage-driven FIT.yaml has it; files written before 0.2 say `params:`.
  const std::string key = r.has("params") && !r.has("parameters") ? "params" : "parameters";
  if (!r.has(key)) throw InputError(r.where(), "missing key 'fit.parameters' (the fitted values)");
  if (key == "parameters") r.accept("params");
  const std::string at = "fit." + key;
  MapReader p(r.map(key), path, at, &exp.sources);
  for (const auto& name : identify::mechanical_param_names(exp.idim.terms)) {
    if (!p.has(name))
      throw InputError(p.where(), "missing key '" + at + "." + name + "' (the experiment's friction terms need it)");
    const YAML::Node pn = p.node(name);
    double v, s = std::nan("");
    bool fixed = false;
    std::string unit = identify::mechanical_param_unit(name, exp.prismatic);
    if (pn.IsMap()) {
      MapReader q(pn, path, at + "." + name, &exp.sources);
      v = q.number("value", "the estimate");
      s = q.number_or("std", std::nan(""));
      fixed = bool_or(q, "fixed", false);
      q.accept("unit");
      q.accept("identifiable");
      q.accept("relative_std_pct");
      q.finish();
    } else {
      v = p.number(name, "the estimate");
    }
    if (!std::isfinite(v)) throw InputError(p.where(name), "'" + at + "." + name + "' should be a finite number");
    fit.names.push_back(name);
    fit.values.push_back(v);
    fit.stddev.push_back(s);
    fit.units.push_back(unit);
    fit.fixed.push_back(fixed);
  }
  p.finish();
  r.finish();
  fit.experiment = std::move(exp);
  return fit;
}

std::string mechanical_fit_yaml(const MechanicalFit& fit, const std::string& source_config, double rel_err,
                                double cond) {
  const ExperimentConfig& c = fit.experiment;
  auto b = [](bool v) { return v ? std::string("true") : std::string("false"); };
  auto q = [](const std::string& s) {
    std::string o = "\"";
    for (char ch : s) {
      if (ch == '"' || ch == '\\') o += '\\';
      o += ch;
    }
    return o + "\"";
  };
  std::string y;
  y += "# jointdyn fit result (" + fit.method + "): " + source_config + " on " + fit.fitted_on + "\n";
  y += "# Validate on another record: jointdyn validate THIS_FILE --data OTHER.csv\n";
  y += "experiment:\n";
  y += "  name: " + q(c.name) + "\n";
  y += "  input: " + std::string(to_string(c.input)) + "\n";
  y += "  joint_type: " + std::string(c.prismatic ? "prismatic" : "revolute") + "\n";
  y += "  drive_gain: " + format_double(c.idim.input_gain) + "\n";
  y += "  position_unit: " + c.position_unit + "\n";
  y += "  time_unit: " + c.time_unit + "\n";
  y += "  columns:\n";
  y += "    time: " + q(c.time_column) + "\n";
  y += "    position: " + q(c.position_column) + "\n";
  y += "    input: " + q(c.input_column) + "\n";
  if (!c.reference_column.empty()) y += "    reference: " + q(c.reference_column) + "\n";
  y += "  friction:\n";
  y += "    viscous: " + b(c.idim.terms.viscous) + "\n";
  y += "    coulomb: " + b(c.idim.terms.coulomb) + "\n";
  y += "    offset: " + b(c.idim.terms.offset) + "\n";
  y += "    asymmetric: " + b(c.idim.terms.asymmetric) + "\n";
  y += "  filter:\n";
  y += "    order: " + std::to_string(c.idim.filter_order) + "\n";
  y += "    cutoff_Hz: " + format_double(c.idim.cutoff_Hz) + "\n";
  y += "  decimation: " + std::to_string(c.idim.decimation) + "\n";
  y += "  edge_samples: " + std::to_string(c.idim.edge_samples) + "\n";
  if (c.controller) {
    y += "  controller:\n";
    y += "    kp_1_s: " + format_double(c.controller->kp_1_s) + "\n";
    y += "    kv: " + format_double(c.controller->kv) + "\n";
    y += "    saturation: " + format_double(c.controller->saturation) + "\n";
    if (!c.controller->added_input_column.empty())
      y += "    added_input_column: " + q(c.controller->added_input_column) + "\n";
  }
  y += "fit:\n";
  y += "  method: " + fit.method + "\n";
  y += "  model: mechanical\n";
  y += "  source_config: " + q(source_config) + "\n";
  y += "  fitted_on: " + q(fit.fitted_on) + "\n";
  y += "  relative_error_pct: " + format_double(rel_err) + "\n";
  y += "  condition_number: " + format_double(cond) + "\n";
  y += "  not_identifiable: [R, L, Ke]   # a " + std::string(to_string(c.input)) +
       "-driven record carries no electrical information\n";
  y += "  loss: " + fit.loss + "\n";
  y += "  parameters:\n";
  for (size_t i = 0; i < fit.names.size(); ++i)
    y += "    " + fit.names[i] + ": {value: " + format_double(fit.values[i]) + ", std: " + format_double(fit.stddev[i]) +
         ", fixed: " + b(i < fit.fixed.size() && fit.fixed[i]) + ", unit: " + q(fit.units[i]) + "}\n";
  return y;
}

}  // namespace jointdyn::io
