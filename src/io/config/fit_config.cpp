// jointdyn/io/config/fit_config.cpp
#include "io/config/fit_config.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "io/config/model_config.hpp"
#include "io/text/text.hpp"
#include "io/config/yaml_reader.hpp"

namespace jointdyn::io {
namespace {

std::string dir_of(const std::string& path) {
  const auto s = path.find_last_of('/');
  return s == std::string::npos ? std::string() : path.substr(0, s + 1);
}

int param_or_throw(const std::string& name, const std::string& where) {
  const int i = identify::param_index(name);
  if (i < 0) {
    const std::string hint = closest_match(name, {"J", "B", "R", "L", "Kt", "Ke", "Fc", "offset", "deadzone"});
    throw InputError(where, "unknown parameter '" + name + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                                "; expected one of J, B, R, L, Kt, Ke (on the command line --fix also takes the "
                                "motor terms Fc, offset, deadzone)");
  }
  return i;
}

void read_param_map(const YAML::Node& n, const std::string& file, const std::string& prefix, ConfigSources* src,
                    identify::ParamArray* out) {
  MapReader r(n, file, prefix, src);
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    const int i = param_or_throw(k, where_of(file, kv.first));
    const double v = r.number(k, "parameter value");
    if (!(v > 0 && std::isfinite(v)))
      throw InputError(r.where(k), "'" + prefix + "." + k + "' = " + format_double(v) + " should be a finite value > 0");
    (*out)[static_cast<size_t>(i)] = v;
  }
  r.finish();
}

}  // namespace

void note_fit_defaults(FitConfig* c) {
  const identify::FitOptions d;
  auto& s = c->sources;
  if (!s.find("identify.loss")) s.set("identify.loss", identify::to_string(d.loss), "default");
  if (!s.find("identify.starts")) s.set("identify.starts", std::to_string(d.max_starts), "default");
  if (!s.find("identify.seed")) s.set("identify.seed", std::to_string(d.seed), "default");
  if (!s.find("identify.untie_ke")) s.set("identify.untie_ke", "false", "default");
  if (!s.find("identify.estimate_x0")) s.set("identify.estimate_x0", "false", "default");
}

namespace {

bool flag(MapReader& r, const std::string& key, bool fallback) {
  const std::string v = r.choice_or(key, fallback ? "true" : "false", {"true", "false", "yes", "no", "on", "off"});
  return v == "true" || v == "yes" || v == "on";
}

// data.files: a file name or a list of them, each resolved against the config's folder.
void read_data_files(MapReader& d, const std::string& path, FitConfig* c) {
  const YAML::Node f = d.node("files");
  std::vector<std::string> list;
  if (f.IsScalar()) list.push_back(f.Scalar());
  else if (f.IsSequence())
    for (size_t i = 0; i < f.size(); ++i) {
      if (!f[i].IsScalar()) throw InputError(where_of(path, f[i]), "'data.files' entries should be file names");
      list.push_back(f[i].Scalar());
    }
  else throw InputError(d.where("files"), "'data.files' should be a file name or a list of them");
  std::string text;
  for (auto& p : list) {
    text += (text.empty() ? "" : ", ") + p;
    c->files.push_back(!p.empty() && p[0] == '/' ? p : dir_of(path) + p);
  }
  c->sources.set("data.files", "[" + text + "]", d.where("files"));
}

// data.columns or data.units (key): a text per channel (time, voltage, position, velocity, current).
void read_channel_map(MapReader& d, const std::string& path, const std::string& key,
                      std::map<std::string, std::string>* out, FitConfig* c) {
  static const std::vector<std::string> channels = {"time", "voltage", "position", "velocity", "current"};
  if (!d.has(key)) {
    d.accept(key);
    return;
  }
  MapReader m(d.map(key), path, "data." + key, &c->sources);
  for (const auto& kv : d.node(key)) {
    const std::string ch = kv.first.Scalar();
    if (std::find(channels.begin(), channels.end(), ch) == channels.end()) {
      const std::string hint = closest_match(ch, channels);
      throw InputError(where_of(path, kv.first), "unknown channel 'data." + key + "." + ch + "'" +
                                                     (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                                                     "; channels: time, voltage, position, velocity, current");
    }
    (*out)[ch] = m.string_or(ch, "");
    c->data.where_key[key + "." + ch] = m.where(ch);
  }
  m.finish();
}

// data.noise: the sensor noise levels (NaN: estimated from the record).
void read_noise(MapReader& d, const std::string& path, FitConfig* c) {
  if (!d.has("noise")) {
    d.accept("noise");
    return;
  }
  MapReader nz(d.map("noise"), path, "data.noise", &c->sources);
  c->position_noise_rad = nz.number_or("position_rad", identify::kNaN);
  c->velocity_noise_rad_s = nz.number_or("velocity_rad_s", identify::kNaN);
  c->current_noise_A = nz.number_or("current_A", identify::kNaN);
  nz.finish();
  for (double v : {c->position_noise_rad, c->velocity_noise_rad_s, c->current_noise_A})
    if (!std::isnan(v) && !(v > 0)) throw InputError(d.where("noise"), "'data.noise' values should be > 0");
}

// The data: section: files, column names and units, counts per revolution, mean removal, the FRF
// output, noise levels.
void read_data_section(MapReader& top, const std::string& path, FitConfig* c) {
  MapReader d(top.map("data"), path, "data", &c->sources);
  c->data.where = d.where();
  if (d.has("files")) read_data_files(d, path, c);
  read_channel_map(d, path, "columns", &c->data.columns, c);
  read_channel_map(d, path, "units", &c->data.units, c);
  c->data.counts_per_rev = d.number_or("counts_per_rev", identify::kNaN);
  if (d.has("counts_per_rev") && !(c->data.counts_per_rev > 0))
    throw InputError(d.where("counts_per_rev"), "'data.counts_per_rev' should be > 0");
  for (const auto& kv : c->data.units)  // check units now, at their line
    unit_factor(kv.first, kv.second, c->data.counts_per_rev, c->data.where_key["units." + kv.first]);
  c->data.remove_mean = flag(d, "remove_mean", false);
  identify::parse_frf_output(d.choice_or("frf_output", "position", identify::frf_output_names()), &c->data.frf_output);
  read_noise(d, path, c);
  d.finish();
}

// identify.bounds: per parameter [lo, hi] with 0 < lo < hi.
void read_bounds(MapReader& r, const std::string& path, FitConfig* c) {
  MapReader b(r.map("bounds"), path, "identify.bounds", &c->sources);
  for (const auto& kv : r.node("bounds")) {
    const std::string k = kv.first.Scalar();
    const int i = param_or_throw(k, where_of(path, kv.first));
    const auto v = b.numbers(k, 2);
    if (v.size() != 2 || !(v[0] > 0) || !(v[1] > v[0]))
      throw InputError(b.where(k), "'identify.bounds." + k + "' should be [lo, hi] with 0 < lo < hi");
    c->options.lower[static_cast<size_t>(i)] = v[0];
    c->options.upper[static_cast<size_t>(i)] = v[1];
  }
  b.finish();
}

// The identify: section: fixed and start values, bounds, the switches, delay, loss, restarts.
void read_identify_section(MapReader& top, const std::string& path, FitConfig* c) {
  auto& o = c->options;
  MapReader r(top.map("identify"), path, "identify", &c->sources);
  if (r.has("fix")) read_param_map(r.map("fix"), path, "identify.fix", &c->sources, &o.fixed);
  else r.accept("fix");
  if (r.has("initial")) read_param_map(r.map("initial"), path, "identify.initial", &c->sources, &o.initial);
  else r.accept("initial");
  if (r.has("bounds")) read_bounds(r, path, c);
  else r.accept("bounds");
  o.tie_ke_to_kt = !flag(r, "untie_ke", false);
  o.gear_ratio = r.number_or("gear_ratio", 1.0);
  o.estimate_x0 = flag(r, "estimate_x0", false);
  o.estimate_offsets = flag(r, "estimate_offsets", false);
  o.estimate_motor_terms[identify::kFc] = flag(r, "coulomb", false);
  o.estimate_motor_terms[identify::kOffset] = flag(r, "voltage_offset", false);
  o.estimate_motor_terms[identify::kDeadzone] = flag(r, "dead_zone", false);
  auto whole = [&](const std::string& key, double fallback) {
    const double v = r.number_or(key, fallback);
    if (v != std::floor(v) || std::abs(v) > 1e6)
      throw InputError(r.where(key), "'identify." + key + "' should be a whole number of samples");
    return static_cast<int>(v);
  };
  o.input_delay_samples = whole("input_delay_samples", 0);
  o.max_input_delay_samples = whole("max_input_delay_samples", -1);
  identify::parse_loss(r.choice_or("loss", "squared", identify::loss_names()), &o.loss);
  o.loss_scale = r.number_or("loss_scale", o.loss_scale);
  o.max_starts = static_cast<int>(r.number_or("starts", o.max_starts));
  o.seed = static_cast<unsigned>(r.number_or("seed", o.seed));
  o.max_iterations = static_cast<int>(r.number_or("max_iterations", o.max_iterations));
  c->joint_name = r.string_or("name", c->joint_name);
  std::string err;
  if (!o.IsValid(&err)) throw InputError(r.where(), "identify: " + err);
  r.finish();
}

// A joint: section gives start values (and the gear ratio) unless identify.initial says otherwise.
void apply_joint_section(const MapReader& top, const std::string& path, FitConfig* c) {
  auto& o = c->options;
  const ModelConfig mc = load_model_config(path);
  const model::Lumped<double> m = model::lump(mc.joints[0]);
  const double vals[6] = {m.J, m.B, m.R, m.L, m.Kt, mc.joints[0].back_emf_V_s_per_rad};
  for (int i = 0; i < identify::kNumParams; ++i)
    if (std::isnan(o.initial[static_cast<size_t>(i)]) && vals[i] > 0) o.initial[static_cast<size_t>(i)] = vals[i];
  if (!top.has("identify") || !c->sources.find("identify.gear_ratio") ||
      c->sources.find("identify.gear_ratio")->origin == "default")
    o.gear_ratio = mc.joints[0].gear_ratio;
  c->joint_name = mc.joints[0].name;
}

}  // namespace

FitConfig load_fit_config(const std::string& path) {
  FitConfig c;
  c.path = path;
  if (path.empty()) {
    note_fit_defaults(&c);
    return c;
  }
  const YAML::Node root = load_yaml_file(path);
  MapReader top(root, path, "", &c.sources);
  for (const auto& s : known_sections()) top.accept(s);
  top.finish();
  if (top.has("data")) read_data_section(top, path, &c);
  if (top.has("identify")) read_identify_section(top, path, &c);
  if (top.has("joint")) apply_joint_section(top, path, &c);
  note_fit_defaults(&c);
  return c;
}

std::pair<int, double> parse_param_assignment(const std::string& text, const std::string& flag) {
  const auto eq = text.find('=');
  double v;
  if (eq == std::string::npos || !parse_double(text.substr(eq + 1), &v))
    throw InputError(flag + " " + text, "expected NAME=VALUE, e.g. " + flag + " R=2.5 (NAME: J, B, R, L, Kt, Ke)");
  const int i = param_or_throw(trim(text.substr(0, eq)), flag + " " + text);
  if (!(v > 0 && std::isfinite(v))) throw InputError(flag + " " + text, "the value should be a finite number > 0");
  return {i, v};
}

bool parse_motor_term_assignment(const std::string& text, const std::string& flag, int* term, double* value) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return false;
  const int t = identify::motor_term_index(trim(text.substr(0, eq)));
  if (t < 0) return false;
  double v;
  const bool signed_ok = t == identify::kOffset;
  if (!parse_double(text.substr(eq + 1), &v) || !std::isfinite(v) || (!signed_ok && v < 0))
    throw InputError(flag + " " + text, std::string("the value of ") + identify::motor_term_name(t) + " [" +
                                            identify::motor_term_unit(t) + "] should be a finite number" +
                                            (signed_ok ? "" : " >= 0"));
  *term = t;
  *value = v;
  return true;
}

void parse_param_bound(const std::string& text, const std::string& flag, identify::FitOptions* o) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw InputError(flag + " " + text, "expected NAME=LO:HI, e.g. " + flag + " B=1e-5:1e-2");
  const int i = param_or_throw(trim(text.substr(0, eq)), flag + " " + text);
  const auto parts = split(text.substr(eq + 1), ':');
  double lo = identify::kNaN, hi = identify::kNaN;
  if (parts.size() != 2 || (!parts[0].empty() && !parse_double(parts[0], &lo)) ||
      (!parts[1].empty() && !parse_double(parts[1], &hi)) || (!std::isnan(lo) && !(lo > 0)) ||
      (!std::isnan(hi) && !(hi > 0)) || (!std::isnan(lo) && !std::isnan(hi) && !(hi > lo)))
    throw InputError(flag + " " + text, "expected NAME=LO:HI with 0 < LO < HI (either side may be empty)");
  o->lower[static_cast<size_t>(i)] = lo;
  o->upper[static_cast<size_t>(i)] = hi;
}

}  // namespace jointdyn::io
