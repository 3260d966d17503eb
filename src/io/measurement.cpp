// jointdyn/io/measurement.cpp
#include "io/measurement.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/units.hpp"
#include "io/text.hpp"

namespace jointdyn::io {
namespace {

const std::vector<std::string> kChannels = {"time", "voltage", "position", "velocity", "current"};
const std::map<std::string, std::string> kCanonical = {{"time", "time_s"},
                                                       {"voltage", "voltage_V"},
                                                       {"position", "position_rad"},
                                                       {"velocity", "velocity_rad_s"},
                                                       {"current", "current_A"}};
const std::vector<std::string> kFrfColumns = {"frequency_hz", "omega_rad_s", "magnitude_db", "magnitude",
                                              "phase_deg", "weight"};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string header_where(const CsvTable& t) { return location(t.path, t.header_line); }

// Column index of a channel: the mapped name, else the canonical or bare name; -1 when absent.
int find_channel(const CsvTable& t, const DataMapping& map, const std::string& ch, bool* mapped) {
  *mapped = false;
  auto it = map.columns.find(ch);
  if (it != map.columns.end()) {
    *mapped = true;
    const int c = t.find(it->second);
    if (c < 0) {
      const std::string hint = closest_match(it->second, t.header);
      throw InputError(header_where(t), "column '" + it->second + "' (data.columns." + ch +
                                            ") is not in the header (" + join(t.header) + ")" +
                                            (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
    }
    return c;
  }
  int c = t.find(kCanonical.at(ch));
  if (c < 0) c = t.find(ch);
  return c;
}

// The unit spelt in a column name ("time_ms" -> "ms", "velocity_deg_s" -> "deg/s") when the name is
// a channel with a known unit other than the SI one; "" otherwise. Renaming such a column to the SI
// name, as a did-you-mean would suggest, would read ms as s: the unit is declared in a config instead.
std::string unit_in_name(const std::string& name, std::string* channel) {
  const size_t us = name.find('_');
  if (us == std::string::npos) return "";
  *channel = name.substr(0, us);
  if (!kCanonical.count(*channel) || name == kCanonical.at(*channel)) return "";
  std::string unit = name.substr(us + 1);
  std::replace(unit.begin(), unit.end(), '_', '/');
  auto low = [](std::string x) {
    for (char& ch : x) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return x;
  };
  for (const auto& u : allowed_units(*channel))
    if (low(u) == low(unit)) return u;
  return "";
}

std::string unknown_column_message(const std::string& name, bool has_voltage) {
  std::string ch;
  const std::string unit = unit_in_name(name, &ch);
  std::string msg = "unknown column '" + name + "'";
  if (!unit.empty()) {
    msg += ": a " + ch + " column in " + unit + " is read when a config declares it (do not rename it to " +
           kCanonical.at(ch) + ", which would read " + unit + " as " + allowed_units(ch).front() +
           "): put `data: {columns: {" + ch + ": " + name + "}, units: {" + ch + ": " + unit +
           "}}` in a config and run `jointdyn fit CONFIG --data FILE`";
  } else {
    std::vector<std::string> names;
    for (const auto& kv : kCanonical) names.push_back(kv.second);
    for (const auto& c : kChannels) names.push_back(c);
    const std::string hint = closest_match(name, names);
    msg += (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
           std::string("; expected time_s, voltage_V and any of position_rad, velocity_rad_s, current_A, or "
                       "map names with a data: block (data: {columns: {velocity: y}})");
  }
  if (!has_voltage)
    msg += "; the header has no voltage column: a record driven by force or current (no voltage) needs an "
           "`experiment:` config, see configs/emps.yaml";
  return msg;
}

}  // namespace

const std::vector<std::string>& allowed_units(const std::string& channel) {
  static const std::map<std::string, std::vector<std::string>> u = {
      {"time", {"s", "ms", "us"}},
      {"voltage", {"V", "mV"}},
      {"position", {"rad", "deg", "rev", "counts"}},
      {"velocity", {"rad/s", "deg/s", "rpm", "rev/s", "counts/s"}},
      {"current", {"A", "mA"}}};
  static const std::vector<std::string> none;
  auto it = u.find(channel);
  return it == u.end() ? none : it->second;
}

double unit_factor(const std::string& channel, const std::string& unit, double cpr, const std::string& where) {
  const double two_pi = 2.0 * units::kPi;
  static const std::map<std::string, double> f = {
      {"time:s", 1.0},         {"time:ms", 1e-3},          {"time:us", 1e-6},
      {"voltage:V", 1.0},      {"voltage:mV", 1e-3},       {"position:rad", 1.0},
      {"position:deg", units::kRadPerDeg},                 {"position:rev", two_pi},
      {"velocity:rad/s", 1.0}, {"velocity:deg/s", units::kRadPerDeg},
      {"velocity:rpm", units::kRadPerSecPerRpm},           {"velocity:rev/s", two_pi},
      {"current:A", 1.0},      {"current:mA", 1e-3}};
  if (unit == "counts" || unit == "counts/s") {
    if (!((channel == "position" && unit == "counts") || (channel == "velocity" && unit == "counts/s")))
      throw InputError(where, "unit '" + unit + "' does not fit channel '" + channel + "'");
    if (!(cpr > 0 && std::isfinite(cpr)))
      throw InputError(where, "unit '" + unit + "' for " + channel +
                                  " needs data.counts_per_rev (encoder counts per output revolution, > 0)");
    return two_pi / cpr;
  }
  auto it = f.find(channel + ":" + unit);
  if (it != f.end()) return it->second;
  const auto& allowed = allowed_units(channel);
  const std::string hint = closest_match(unit, allowed);
  throw InputError(where, "unknown unit '" + unit + "' for " + channel + "; expected one of: " + join(allowed) +
                              (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
}

bool is_frequency_header(const std::vector<std::string>& h) {
  for (const auto& c : h)
    if (c == "frequency_hz" || c == "omega_rad_s") return true;
  return false;
}

identify::Measurement to_measurement(CsvTable t, const DataMapping& map) {
  identify::Measurement m;
  m.source = t.path;
  const std::string hw = header_where(t);
  int col[5];
  std::vector<bool> used(t.header.size(), false);
  for (size_t k = 0; k < kChannels.size(); ++k) {
    bool mapped = false;
    col[k] = find_channel(t, map, kChannels[k], &mapped);
    if (col[k] >= 0) used[static_cast<size_t>(col[k])] = true;
  }
  for (size_t c = 0; c < t.header.size(); ++c) {
    if (used[c]) continue;
    throw InputError(hw, unknown_column_message(t.header[c], col[1] >= 0));
  }
  if (col[0] < 0) throw InputError(hw, "missing column 'time_s' (or 'time'); header is: " + join(t.header));
  if (col[1] < 0) throw InputError(hw, "missing column 'voltage_V' (or 'voltage'); header is: " + join(t.header) +
                                   "; a record driven by force or current (no voltage) needs an `experiment:` "
                                   "config, see configs/emps.yaml");
  if (col[2] < 0 && col[3] < 0 && col[4] < 0)
    throw InputError(hw, "no output column: give at least one of position_rad, velocity_rad_s, current_A; header is: " +
                             join(t.header));
  const size_t n = t.rows();
  if (n < 3)
    throw InputError(t.where(n ? n - 1 : 0), "only " + std::to_string(n) +
                                                 " data row(s); a fit needs a record of at least 3 samples");
  auto factor = [&](const std::string& ch) {
    auto it = map.units.find(ch);
    if (it == map.units.end()) return 1.0;
    auto w = map.where_key.find("units." + ch);
    return unit_factor(ch, it->second, map.counts_per_rev, w == map.where_key.end() ? map.where : w->second);
  };
  // Each present channel's unit factor first (in channel order, so a bad unit is the first error
  // as before), then the time check on the scaled times, then the columns.
  double f[5] = {1, 1, 1, 1, 1};
  for (size_t k = 0; k < kChannels.size(); ++k)
    if (col[k] >= 0) f[k] = factor(kChannels[k]);
  const std::vector<double>& raw_t = t.columns[static_cast<size_t>(col[0])];
  const std::string tname = t.header[static_cast<size_t>(col[0])];
  for (size_t k = 1; k < n; ++k) {
    const double tk = raw_t[k] * f[0], tp = raw_t[k - 1] * f[0];  // the times column() returns
    if (!(tk > tp)) {
      const std::string what = tk == tp ? "duplicate time" : "time goes backwards";
      throw InputError(t.where(k), "column '" + tname + "': " + what + ": " + format_double(raw_t[k]) + " after " +
                                       format_double(raw_t[k - 1]) + " (line " + std::to_string(t.line_of_row[k - 1]) +
                                       "); time must be strictly increasing");
    }
  }
  // The table's own column, moved out unless another channel reads it too (a copy of a
  // 10 000-row column is 20 more first-touched pages).
  auto column = [&](size_t k) {
    const size_t c = static_cast<size_t>(col[k]);
    bool shared = false;
    for (size_t j = 0; j < kChannels.size(); ++j) shared = shared || (j != k && col[j] == col[k]);
    std::vector<double> v = shared ? t.columns[c] : std::move(t.columns[c]);
    if (f[k] != 1.0)
      for (double& x : v) x *= f[k];
    return v;
  };
  const std::string vname = t.header[static_cast<size_t>(col[1])];
  m.t_s = column(0);
  m.voltage_V = column(1);
  if (col[2] >= 0) m.position_rad = column(2);
  if (col[3] >= 0) m.velocity_rad_s = column(3);
  if (col[4] >= 0) m.current_A = column(4);
  const auto [vlo, vhi] = std::minmax_element(m.voltage_V.begin(), m.voltage_V.end());
  // A constant non-zero input is a step from rest (the record starts at the step); a constant
  // zero input excites nothing.
  if (*vlo == *vhi && *vlo == 0.0)
    throw InputError(t.where(0), "column '" + vname +
                                     "' is 0 in every row: a constant zero input does not excite the joint; use a "
                                     "step, PRBS or chirp record");
  m.line = std::move(t.line_of_row);
  if (map.remove_mean) {
    auto demean = [](std::vector<double>* v) {
      if (v->empty()) return;
      double mean = 0;
      for (double x : *v) mean += x;
      mean /= static_cast<double>(v->size());
      for (double& x : *v) x -= mean;
    };
    demean(&m.voltage_V);
    demean(&m.velocity_rad_s);
    demean(&m.current_A);
    // A position record around an operating point drifts; its mean is not an operating point.
  }
  return m;
}

identify::FrequencyMeasurement to_frequency_measurement(const CsvTable& t, const DataMapping& map) {
  identify::FrequencyMeasurement f;
  f.source = t.path;
  f.output = map.frf_output;
  const std::string hw = header_where(t);
  for (const auto& h : t.header)
    if (std::find(kFrfColumns.begin(), kFrfColumns.end(), h) == kFrfColumns.end()) {
      const std::string hint = closest_match(h, kFrfColumns);
      throw InputError(hw, "unknown column '" + h + "' in a frequency-response file" +
                               (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; expected " +
                               join(kFrfColumns));
    }
  const int cf = t.find("frequency_hz"), cw = t.find("omega_rad_s");
  if (cf >= 0 && cw >= 0) throw InputError(hw, "give either frequency_hz or omega_rad_s, not both");
  const int cdb = t.find("magnitude_db"), cm = t.find("magnitude"), cp = t.find("phase_deg"), cwt = t.find("weight");
  if (cdb < 0 && cm < 0) throw InputError(hw, "missing column 'magnitude_db' (or 'magnitude'); header is: " + join(t.header));
  if (cdb >= 0 && cm >= 0) throw InputError(hw, "give either magnitude_db or magnitude, not both");
  if (cp < 0) throw InputError(hw, "missing column 'phase_deg'; header is: " + join(t.header));
  const size_t n = t.rows();
  if (n < 3) throw InputError(t.where(n ? n - 1 : 0), "only " + std::to_string(n) + " data row(s); need at least 3 frequencies");
  for (size_t k = 0; k < n; ++k) {
    const double w = cf >= 0 ? t.columns[static_cast<size_t>(cf)][k] * units::kRadPerSecPerHz : t.columns[static_cast<size_t>(cw)][k];
    if (!(w > 0)) throw InputError(t.where(k), "column '" + t.header[static_cast<size_t>(cf >= 0 ? cf : cw)] + "': frequency " + format_double(w) + " should be > 0");
    const double mag = cdb >= 0 ? units::from_dB(t.columns[static_cast<size_t>(cdb)][k]) : t.columns[static_cast<size_t>(cm)][k];
    if (!(mag > 0)) throw InputError(t.where(k), "column 'magnitude': " + format_double(mag) + " should be > 0");
    f.w_rad_s.push_back(w);
    f.magnitude.push_back(mag);
    f.phase_deg.push_back(t.columns[static_cast<size_t>(cp)][k]);
    if (cwt >= 0) {
      const double wt = t.columns[static_cast<size_t>(cwt)][k];
      if (!(wt >= 0)) throw InputError(t.where(k), "column 'weight': " + format_double(wt) + " should be >= 0");
      f.weight.push_back(wt);
    }
    if (k > 0 && !(f.w_rad_s[k] > f.w_rad_s[k - 1]))
      throw InputError(t.where(k), "frequencies must be strictly increasing");
  }
  // Unwrap the phase (jumps over 180 deg between neighbours are wraps).
  for (size_t k = 1; k < n; ++k) {
    double d = f.phase_deg[k] - f.phase_deg[k - 1];
    while (d > 180) f.phase_deg[k] -= 360, d -= 360;
    while (d < -180) f.phase_deg[k] += 360, d += 360;
  }
  f.line = t.line_of_row;
  return f;
}

LoadedData read_measurements(const std::vector<std::string>& paths, const DataMapping& map) {
  LoadedData d;
  if (paths.empty()) throw InputError("", "no data: give --data FILE.csv (repeatable) or data.files in the config");
  for (const auto& p : paths) {
    // Read once: binary garbage names the line of the first NUL byte (parse_csv only names the file).
    const std::string text = read_text_file(p);
    const auto nul = text.find('\0');
    if (nul != std::string::npos) {
      const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(nul), '\n'));
      throw InputError(location(p, line), "not a text CSV file (NUL byte at line " + std::to_string(line) +
                                              "); expected a header row (time_s,voltage_V,...) and rows of numbers");
    }
    CsvTable t = parse_csv(text, p);
    if (is_frequency_header(t.header)) d.frequency.push_back(to_frequency_measurement(t, map));
    else d.time.push_back(to_measurement(std::move(t), map));
  }
  return d;
}

}  // namespace jointdyn::io
