// jointdyn/io/suite_measurement.cpp
#include "io/suite_measurement.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/csv_table.hpp"
#include "io/text.hpp"
#include "io/yaml_reader.hpp"

namespace jointdyn::io {
namespace {

//! The fit: section (keys as `jointdyn fit` reads them): fix/initial/lower/upper maps of
//! parameter -> value, and the FitOptions switches.
void read_fit_section(const YAML::Node& root, const std::string& path, identify::FitOptions* o) {
  const YAML::Node n = root["fit"];
  if (!n.IsDefined() || n.IsNull()) return;
  MapReader r(n, path, "fit", nullptr);
  auto params = [&](const std::string& key, identify::ParamArray* out) {
    if (!r.has(key)) {
      r.accept(key);
      return;
    }
    const YAML::Node m = r.map(key);
    MapReader pr(m, path, "fit." + key, nullptr);
    for (const auto& kv : m) {
      const std::string name = kv.first.Scalar();
      const int k = identify::param_index(name);
      if (k < 0)
        throw InputError(where_of(path, kv.first),
                         "'fit." + key + "': unknown parameter '" + name + "'; use J, B, R, L, Kt, Ke");
      const double v = pr.number(name, "value");
      if (!(v > 0) || !std::isfinite(v))
        throw InputError(pr.where(name), "'fit." + key + "." + name + "' = " + format_double(v) + " should be > 0");
      (*out)[static_cast<size_t>(k)] = v;
    }
    pr.finish();
  };
  params("fix", &o->fixed);
  params("initial", &o->initial);
  params("lower", &o->lower);
  params("upper", &o->upper);
  auto flag = [&](const std::string& key, bool* out) {
    const std::string v = r.choice_or(key, *out ? "true" : "false", {"true", "false"});
    *out = v == "true";
  };
  flag("tie_ke_to_kt", &o->tie_ke_to_kt);
  flag("estimate_x0", &o->estimate_x0);
  flag("estimate_offsets", &o->estimate_offsets);
  o->gear_ratio = r.number_or("gear_ratio", o->gear_ratio);
  const std::string loss = r.choice_or("loss", identify::to_string(o->loss), {"squared", "huber", "cauchy"});
  o->loss = loss == "huber" ? identify::LossKind::Huber : loss == "cauchy" ? identify::LossKind::Cauchy
                                                                            : identify::LossKind::Squared;
  o->loss_scale = r.number_or("loss_scale", o->loss_scale);
  auto integer = [&](const std::string& key, double lo, double hi, double fallback) {
    const double v = r.number_or(key, fallback);
    if (v != std::floor(v) || v < lo || v > hi)
      throw InputError(r.where(key), "'fit." + key + "' = " + format_double(v) + " should be an integer in [" +
                                         format_double(lo) + ", " + format_double(hi) + "]");
    return v;
  };
  o->max_starts = static_cast<int>(integer("max_starts", 1, 1000, o->max_starts));
  o->seed = static_cast<unsigned>(integer("seed", 0, 4294967295.0, o->seed));
  o->max_iterations = static_cast<int>(integer("max_iterations", 1, 1e6, o->max_iterations));
  r.finish();
  std::string err;
  if (!o->IsValid(&err)) throw InputError(r.where(), "fit: " + err);
}

}  // namespace

identify::Measurement read_suite_record(const std::string& path) {
  CsvOptions co;
  co.min_rows = 3;
  const CsvTable t = read_csv(path, co);
  identify::Measurement m;
  m.source = path;
  const int it = t.find("time_s"), iv = t.find("voltage_V");
  const int ip = t.find("position_rad"), iw = t.find("velocity_rad_s"), ii = t.find("current_A");
  const std::string head = location(path, t.line_of_row.empty() ? 1 : 1);
  if (it < 0) throw InputError(head, "missing column 'time_s' (time in seconds, strictly increasing)");
  if (iv < 0) throw InputError(head, "missing column 'voltage_V' (the applied armature voltage)");
  if (ip < 0 && iw < 0 && ii < 0)
    throw InputError(head, "no output column: give at least one of position_rad, velocity_rad_s, current_A");
  m.t_s = t.columns[static_cast<size_t>(it)];
  m.voltage_V = t.columns[static_cast<size_t>(iv)];
  if (ip >= 0) m.position_rad = t.columns[static_cast<size_t>(ip)];
  if (iw >= 0) m.velocity_rad_s = t.columns[static_cast<size_t>(iw)];
  if (ii >= 0) m.current_A = t.columns[static_cast<size_t>(ii)];
  m.line = t.line_of_row;
  for (size_t k = 1; k < m.t_s.size(); ++k)
    if (!(m.t_s[k] > m.t_s[k - 1]))
      throw InputError(t.where(k), "column 'time_s': " + format_double(m.t_s[k]) +
                                       " is not after the previous sample's " + format_double(m.t_s[k - 1]) +
                                       " (time must increase strictly)");
  return m;
}

SuiteInputs load_suite_inputs(const std::vector<std::string>& data, const std::string& config) {
  SuiteInputs in;
  for (const auto& p : data) in.records.push_back(read_suite_record(p));
  if (config.empty()) return in;
  const YAML::Node root = load_yaml_file(config);
  MapReader top(root, config, "", nullptr);
  for (const auto& s : known_sections()) top.accept(s);
  top.finish();
  read_fit_section(root, config, &in.fit);
  in.wants_design = top.has("design");
  if (top.has("joint") || top.has("arm")) {
    in.analysis_config = load_model_config(config);
  } else if (top.has("analysis")) {
    throw InputError(top.where("analysis"), "an 'analysis:' section needs a 'joint:' section beside it "
                                            "(its values are the design's starting point; the fit ignores them)");
  }
  return in;
}

}  // namespace jointdyn::io
