// jointdyn/io/data/measurement.cpp
#include "io/data/measurement.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "core/error.hpp"
#include "core/units.hpp"
#include "io/text/text.hpp"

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

std::string lower(std::string x) {
  for (char& ch : x) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return x;
}

// The unit spelt in a column name ("time_ms" -> "ms", "velocity_deg_s" -> "deg/s") when the name is
// a channel with a known unit other than the SI one; "" otherwise. Renaming such a column to the SI
// name, as a did-you-mean would suggest, would read ms as s: the unit is declared in a config instead.
std::string unit_in_name(const std::string& name, std::string* channel) {
  const size_t us = name.find('_');
  if (us == std::string::npos) return "";
  *channel = lower(name.substr(0, us));  // "Current_mA" is a current in mA too
  if (!kCanonical.count(*channel) || name == kCanonical.at(*channel)) return "";
  std::string unit = name.substr(us + 1);
  std::replace(unit.begin(), unit.end(), '_', '/');
  const std::vector<std::string>& units = allowed_units(*channel);
  for (const auto& u : units)  // the SI unit in another case ("current_a") is a typo of the SI name
    if (lower(u) == lower(unit)) return u == units.front() ? "" : u;
  return "";
}

// The unit of a channel that a column name ends in ("theta_deg" -> "deg", "w_deg_s" -> "deg/s" for
// velocity), the longest match of the channel's unit table; "" when the name ends in none.
std::string unit_suffix(const std::string& name, const std::string& channel) {
  std::string best;
  for (const auto& u : allowed_units(channel)) {
    std::string s = "_" + u;
    std::replace(s.begin(), s.end(), '/', '_');
    if (name.size() > s.size() && lower(name.substr(name.size() - s.size())) == lower(s) && u.size() > best.size())
      best = u;
  }
  return best;
}

// `data: {columns: {...}, units: {...}}` with the mapping's own entries and the extra ones, channel
// order: one line to paste, with no key twice.
std::string data_line(const DataMapping& map, const std::map<std::string, std::string>& more_columns,
                      const std::map<std::string, std::string>& more_units) {
  auto block = [](std::map<std::string, std::string> a, const std::map<std::string, std::string>& b) {
    for (const auto& kv : b) a[kv.first] = kv.second;
    std::string s;
    for (const auto& ch : kChannels)
      if (a.count(ch)) s += (s.empty() ? "" : ", ") + ch + ": " + a.at(ch);
    return s;
  };
  const std::string c = block(map.columns, more_columns), u = block(map.units, more_units);
  return "`data: {" + (c.empty() ? "" : "columns: {" + c + "}") + (c.empty() || u.empty() ? "" : ", ") +
         (u.empty() ? "" : "units: {" + u + "}") + "}`";
}

// A column mapped by data.columns whose name says another unit than the one it is read in
// (position: position_deg read as rad because units.position was forgotten) would fit silently
// wrong; every such column is named, with one data: line declaring the units its names say.
void check_mapped_units(const CsvTable& t, const DataMapping& map, const int* col) {
  std::string msg, where;
  std::map<std::string, std::string> fix;
  for (size_t k = 0; k < kChannels.size(); ++k) {
    const std::string& ch = kChannels[k];
    auto it = map.columns.find(ch);
    if (it == map.columns.end() || col[k] < 0) continue;
    const std::string said = unit_suffix(it->second, ch);
    auto declared = map.units.find(ch);
    const bool has = declared != map.units.end();
    const std::string in_effect = has ? declared->second : allowed_units(ch).front();
    if (said.empty() || said == in_effect) continue;
    auto w = map.where_key.find("columns." + ch);
    if (where.empty() && w != map.where_key.end()) where = w->second;
    msg += std::string(msg.empty() ? "" : "; ") + "column '" + it->second + "' (data.columns." + ch + ") is named in " +
           said + " but read in " + in_effect +
           (has ? " (data.units." + ch + ")" : " (the SI default: no data.units." + ch + ")");
    fix[ch] = said;
  }
  if (msg.empty()) return;
  if (where.empty()) where = header_where(t);
  else msg += " (header: " + header_where(t) + ")";
  std::string keys;
  for (const auto& kv : fix) keys += (keys.empty() ? "" : ", ") + kv.first + ": " + kv.second;
  throw InputError(where, msg + "; if the names are right, add " + keys + " to data.units: " + data_line(map, {}, fix));
}

std::string unknown_column_message(const std::vector<std::string>& names, const DataMapping& map, bool has_voltage) {
  // Every unknown column whose name spells a channel's unit, each channel once, in one data: line.
  std::map<std::string, std::string> cols, units;
  std::vector<std::string> said, other;
  for (const auto& name : names) {
    std::string ch;
    const std::string unit = unit_in_name(name, &ch);
    if (unit.empty() || cols.count(ch)) {
      other.push_back(name);
      continue;
    }
    cols[ch] = name;
    units[ch] = unit;
    said.push_back("'" + name + "' (" + ch + " in " + unit + ")");
  }
  std::string msg;
  if (said.size() == 1) {
    const std::string& ch = cols.begin()->first;
    const std::string& unit = units.begin()->second;
    msg = "unknown column '" + cols.begin()->second + "': a " + ch + " column in " + unit +
          " is read when a config declares it (do not rename it to " + kCanonical.at(ch) + ", which would read " +
          unit + " as " + allowed_units(ch).front() + "): put " + data_line(map, cols, units) +
          " in a config and run `jointdyn fit CONFIG --data FILE`";
  } else if (!said.empty()) {
    msg = std::to_string(said.size()) + " unknown columns named in other units: " + join(said) +
          "; they are read when a config declares them (do not rename them to the SI names, which would read "
          "their values as SI): put the one line " +
          data_line(map, cols, units) + " in a config and run `jointdyn fit CONFIG --data FILE`";
  }
  if (!other.empty() && !said.empty()) {
    msg += "; also unknown: " + join(other) + " (map them in the same columns: block)";
  } else if (!other.empty()) {
    std::vector<std::string> known;
    for (const auto& kv : kCanonical) known.push_back(kv.second);
    for (const auto& c : kChannels) known.push_back(c);
    const std::string hint = closest_match(other.front(), known);
    msg = "unknown column '" + other.front() + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
          std::string("; expected time_s, voltage_V and any of position_rad, velocity_rad_s, current_A, or "
                      "map names with a data: block (data: {columns: {velocity: y}})");
  }
  if (!has_voltage)
    msg += "; the header has no voltage column: if one of its columns is the voltage, map the columns in a "
           "config, e.g. `data: {columns: {time: t, voltage: u, velocity: y}}` as configs/undcmotor_prbs.yaml does; "
           "a record driven by force or current (no voltage) needs an `experiment:` config, see configs/emps.yaml";
  return msg;
}

}  // namespace

const std::vector<std::string>& allowed_units(const std::string& channel) {
  static const std::map<std::string, std::vector<std::string>> u = {
      {"time", {"s", "ms", "us"}},
      {"voltage", {"V", "mV"}},
      {"position", {"rad", "deg", "rev", "counts"}},
      {"velocity", {"rad/s", "deg/s", "rpm", "rev/s", "counts/s"}},
      {"current", {"A", "mA"}},
      {"torque", {"Nm", "mNm"}}};  // an arm log's joint torque (io/config/arm_log_mapping.hpp)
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
      {"current:A", 1.0},      {"current:mA", 1e-3},
      {"torque:Nm", 1.0},      {"torque:mNm", 1e-3}};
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
  check_mapped_units(t, map, col);
  std::vector<std::string> unknown;
  for (size_t c = 0; c < t.header.size(); ++c)
    if (!used[c]) unknown.push_back(t.header[c]);
  if (!unknown.empty()) throw InputError(hw, unknown_column_message(unknown, map, col[1] >= 0));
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

void refuse_repeated_files(const std::vector<std::string>& paths) {
  std::map<std::pair<dev_t, ino_t>, std::string> seen;  // a file's identity -> the name it was first given as
  for (const auto& p : paths) {
    // The same record twice (by any name: a link, "./a.csv") would count its rows twice and make
    // every standard deviation sqrt(2) too small.
    struct stat st {};
    if (::stat(p.c_str(), &st) != 0) continue;  // the reader says what is wrong with it
    const auto first = seen.emplace(std::make_pair(st.st_dev, st.st_ino), p);
    if (!first.second)
      throw InputError(p, "the same file as '" + first.first->second + "', given twice: each record counts once "
                          "(fitting it twice would count its rows twice and make the standard deviations too "
                          "small); give it once");
  }
}

LoadedData read_measurements(const std::vector<std::string>& paths, const DataMapping& map) {
  LoadedData d;
  if (paths.empty()) throw InputError("", "no data: give --data FILE.csv (repeatable) or data.files in the config");
  refuse_repeated_files(paths);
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
