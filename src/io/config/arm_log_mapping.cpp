// jointdyn/io/config/arm_log_mapping.cpp: an arm config's data: section (io/config/arm_log_mapping.hpp).
#include "io/config/arm_log_mapping.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/writers/joint_writer.hpp"
#include "io/data/measurement.hpp"
#include "io/text/text.hpp"
#include "io/config/yaml_reader.hpp"

namespace jointdyn::io {
namespace {

const std::vector<std::string>& channels() {
  static const std::vector<std::string> c = {"time", "position", "velocity", "torque", "current"};
  return c;
}

std::string si_suffix(const std::string& channel) {
  return channel == "position" ? "_rad" : channel == "velocity" ? "_rad_s" : channel == "torque" ? "_Nm" : "_A";
}

std::string key_of(const std::string& joint, const std::string& channel) {
  return joint.empty() || channel == "time" ? channel : joint + "." + channel;
}

// "time", "position" (allow_channel_only) or "joint1.position": checked, with a did-you-mean hint.
void check_key(const std::string& key, bool allow_channel_only, const std::vector<std::string>& joints,
               const std::string& where, const std::string& section) {
  std::vector<std::string> all;
  for (const auto& c : channels())
    if (c == "time" || allow_channel_only) all.push_back(c);
  for (const auto& j : joints)
    for (const auto& c : channels())
      if (c != "time") all.push_back(j + "." + c);
  if (std::find(all.begin(), all.end(), key) != all.end()) return;
  const std::string hint = closest_match(key, all);
  throw InputError(where, "unknown key 'data." + section + "." + key + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                              "; an arm log's channels are time, position, velocity, torque, current, " +
                              (allow_channel_only ? "each or " : "") + "per joint as JOINT.CHANNEL (e.g. " +
                              (joints.empty() ? std::string("joint1") : joints.front()) + ".position)");
}

}  // namespace

std::string ArmLogMapping::column(const std::string& joint, const std::string& channel) const {
  const auto it = columns.find(key_of(joint, channel));
  if (it != columns.end()) return it->second;
  return channel == "time" ? "time_s" : joint + "_" + channel + si_suffix(channel);
}

bool ArmLogMapping::mapped(const std::string& joint, const std::string& channel) const {
  return columns.count(key_of(joint, channel)) > 0;
}

std::string ArmLogMapping::where_of(const std::string& joint, const std::string& channel) const {
  const auto it = where.find("columns." + key_of(joint, channel));
  return it == where.end() ? "" : it->second;
}

double ArmLogMapping::factor(const std::string& joint, const std::string& channel) const {
  auto it = units.find(key_of(joint, channel));
  std::string k = key_of(joint, channel);
  if (it == units.end()) it = units.find(channel), k = channel;
  if (it == units.end()) return 1.0;
  const auto w = where.find("units." + k);
  return unit_factor(channel, it->second, counts_per_rev, w == where.end() ? config : w->second);
}

ArmLogMapping load_arm_log_mapping(const std::string& path, const std::vector<std::string>& joints) {
  ArmLogMapping m;
  m.config = path;
  if (path.empty()) return m;
  const YAML::Node root = load_yaml_file(path);
  if (!root["data"].IsDefined()) return m;
  ConfigSources sources;
  MapReader top(root, path, "", &sources);
  MapReader d(top.map("data"), path, "data", &sources);
  m.counts_per_rev = d.number_or("counts_per_rev", m.counts_per_rev);
  if (d.has("counts_per_rev") && !(m.counts_per_rev > 0))
    throw InputError(d.where("counts_per_rev"), "'data.counts_per_rev' should be > 0 (encoder counts per revolution)");
  for (const char* section : {"columns", "units"}) {
    if (!d.has(section)) {
      d.accept(section);
      continue;
    }
    MapReader s(d.map(section), path, std::string("data.") + section, &sources);
    for (const auto& kv : d.node(section)) {
      const std::string key = kv.first.Scalar();
      check_key(key, std::string(section) == "units", joints, where_of(path, kv.first), section);
      const std::string v = s.string_or(key, "");
      if (v.empty()) throw InputError(s.where(key), "'data." + std::string(section) + "." + key + "' should name a " +
                                                     (std::string(section) == "units" ? "unit" : "column"));
      (std::string(section) == "units" ? m.units : m.columns)[key] = v;
      m.where[std::string(section) + "." + key] = s.where(key);
    }
    s.finish();
  }
  d.finish();
  for (const auto& kv : m.units) {  // check each unit now, at its line
    const size_t dot = kv.first.find('.');
    unit_factor(dot == std::string::npos ? kv.first : kv.first.substr(dot + 1), kv.second, m.counts_per_rev,
                m.where["units." + kv.first]);
  }
  return m;
}

std::string arm_log_mapping_yaml(const ArmLogMapping& m) {
  if (m.empty()) return "";
  std::string y = "data:\n";
  if (!m.columns.empty()) {
    y += "  columns:\n";
    for (const auto& kv : m.columns) y += "    " + kv.first + ": " + yaml_quoted(kv.second) + "\n";
  }
  if (!m.units.empty()) {
    y += "  units:\n";
    for (const auto& kv : m.units) y += "    " + kv.first + ": " + yaml_quoted(kv.second) + "\n";
  }
  if (std::isfinite(m.counts_per_rev)) y += "  counts_per_rev: " + yaml_number(m.counts_per_rev) + "\n";
  return y;
}

}  // namespace jointdyn::io
