// jointdyn/io/data/simulation_files.cpp
#include "io/data/simulation_files.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "io/data/csv_table.hpp"
#include "io/writers/joint_writer.hpp"

namespace jointdyn::io {
namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}
}  // namespace

VoltageInput read_voltage_input(const std::string& path) {
  const CsvTable tab = read_csv(path);
  int ct = tab.find("time_s"), cv = tab.find("voltage_V");
  if (ct < 0) ct = tab.find("time");
  if (cv < 0) cv = tab.find("voltage");
  if (ct < 0 || cv < 0) throw InputError(location(path, 1), "an input file needs columns time_s and voltage_V");
  VoltageInput in;
  in.t_s = tab.columns[static_cast<size_t>(ct)];
  in.voltage_V = tab.columns[static_cast<size_t>(cv)];
  const std::vector<double>& t = in.t_s;
  if (t.size() < 2) throw InputError(tab.where(0), "an input file needs at least 2 rows");
  for (size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1])) throw InputError(tab.where(k), "column 'time_s': time must be strictly increasing");
  return in;
}

std::string simulation_csv(const std::vector<std::string>& header,
                           const std::vector<std::vector<double>>& columns) {
  std::string csv;
  for (size_t c = 0; c < header.size(); ++c) csv += (c ? "," : "") + header[c];
  csv += "\n";
  const size_t rows = columns.empty() ? 0 : columns[0].size();
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns.size(); ++c) csv += (c ? "," : "") + num(columns[c][r]);
    csv += "\n";
  }
  return csv;
}

void TruthMeta::add_number(const std::string& key, double value) { entries.emplace_back(key, num(value)); }
void TruthMeta::add_integer(const std::string& key, long long value) { entries.emplace_back(key, std::to_string(value)); }
void TruthMeta::add_word(const std::string& key, const std::string& text) { entries.emplace_back(key, text); }
void TruthMeta::add_list(const std::string& key, const std::string& items) { entries.emplace_back(key, "[" + items + "]"); }

std::string TruthMeta::value(const std::string& key) const {
  for (const auto& e : entries)
    if (e.first == key) return e.second;
  return "";
}

std::string simulation_truth_yaml(const model::JointParams& truth, const std::string& data_name,
                                  const std::string& model_config, const TruthMeta& meta) {
  std::string y = "# Truth of " + data_name + ", written by `jointdyn simulate` (a joint config: margins/fit compare)\n";
  y += "joint:\n" + joint_yaml(truth);
  y += "meta:\n  data: " + yaml_quoted(data_name) + "\n  model_config: " + yaml_quoted(model_config) + "\n";
  for (const auto& e : meta.entries) y += "  " + e.first + ": " + e.second + "\n";
  return y;
}

}  // namespace jointdyn::io
