// jointdyn/io/config/yaml_reader.cpp
#include "io/config/yaml_reader.hpp"

#include <yaml-cpp/depthguard.h>  // YAML::DeepRecursion (not included by yaml.h)

#include <map>
#include <set>
#include <utility>

#include "core/error.hpp"
#include "io/data/input_file.hpp"
#include "io/text/text.hpp"

namespace jointdyn::io {

std::string where_of(const std::string& file, const YAML::Node& node) {
  // A lookup into a scalar or a missing map gives a node whose Mark() throws YAML::InvalidNode.
  if (!node.IsDefined()) return file;
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return file;
  return location(file, m.line + 1, m.column + 1);
}

void check_unique_keys(const YAML::Node& map, const std::string& file) {
  if (!map.IsMap()) return;
  std::map<std::string, int> first_line;  // key -> 1-based line of its first occurrence
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) continue;  // complex keys (? [a, b]) are never looked up by name
    const int line = kv.first.Mark().line >= 0 ? kv.first.Mark().line + 1 : 0;
    const auto seen = first_line.emplace(kv.first.Scalar(), line);
    if (!seen.second)
      throw InputError(where_of(file, kv.first), "duplicate key '" + kv.first.Scalar() + "' (first at line " +
                                                     std::to_string(seen.first->second) + ")");
  }
}

static InputError too_deep(const std::string& where) {
  return InputError(where, "maps and lists nested more than " + std::to_string(kMaxYamlDepth) +
                               " levels deep, the limit (a jointdyn config needs fewer than 10)");
}

// Every map of the document, nested in maps and lists. An alias shares its anchor's node (and
// its mark), and `&a [*a]` is a cycle in yaml-cpp: each collection is visited once, by position.
// Deeper than kMaxYamlDepth is refused (yaml-cpp itself stops at 500 levels, "bad file").
static void check_unique_keys_deep(const YAML::Node& n, const std::string& file,
                                   std::set<std::pair<int, int>>* seen, int depth) {
  if (!n.IsMap() && !n.IsSequence()) return;
  if (depth > kMaxYamlDepth) throw too_deep(where_of(file, n));
  if (n.Mark().pos >= 0 && !seen->emplace(n.Mark().pos, static_cast<int>(n.Type())).second) return;
  if (n.IsMap()) {
    check_unique_keys(n, file);
    for (const auto& kv : n) check_unique_keys_deep(kv.second, file, seen, depth + 1);
  } else {
    for (const auto& e : n) check_unique_keys_deep(e, file, seen, depth + 1);
  }
}

MapReader::MapReader(const YAML::Node& map, std::string file, std::string prefix, ConfigSources* sources)
    : map_(map), file_(std::move(file)), prefix_(std::move(prefix)), sources_(sources) {
  if (!map_.IsMap())
    throw InputError(where_of(file_, map_), "'" + (prefix_.empty() ? std::string("document") : prefix_) +
                                                "' should be a map of key: value lines");
  // load_yaml_file already checked the whole document; a map built another way is checked here.
  check_unique_keys(map_, file_);
  for (const auto& kv : map_) known_.push_back(kv.first.Scalar());
}

bool MapReader::has(const std::string& key) const { return cmap()[key].IsDefined() && !cmap()[key].IsNull(); }

std::string MapReader::where(const std::string& key) const {
  if (cmap()[key].IsDefined()) return where_of(file_, cmap()[key]);
  return where_of(file_, map_);
}

void MapReader::note(const std::string& key) const { used_.insert(key); }

void MapReader::accept(const std::string& key) { note(key); }

YAML::Node MapReader::node(const std::string& key) const {
  note(key);
  return cmap()[key];
}

YAML::Node MapReader::map(const std::string& key) const {
  note(key);
  const YAML::Node n = cmap()[key];
  // A const lookup of a missing key gives an invalid node whose IsMap() throws YAML::InvalidNode
  // (found by fuzz_yaml_config): report it as a missing key at this map's line instead.
  if (!n.IsDefined()) throw InputError(where(), "missing key '" + path(key) + "' (a map of key: value lines)");
  if (!n.IsMap()) throw InputError(where(key), "'" + path(key) + "' should be a map of key: value lines");
  return n;
}

static double scalar_number(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (!n.IsScalar())
    throw InputError(where_of(file, n), "'" + path + "' should be a number, not a " +
                                            (n.IsMap() ? "map" : n.IsSequence() ? "list" : "null"));
  double v;
  if (!parse_double(n.Scalar(), &v))
    throw InputError(where_of(file, n), "'" + path + "': cannot parse \"" + n.Scalar() + "\" as a number");
  return v;
}

double MapReader::number(const std::string& key, const std::string& what) {
  note(key);
  if (!has(key)) {
    // A misspelling of the missing key is the likelier mistake: report it where it stands.
    for (const auto& kv : map_) {
      const std::string k = kv.first.Scalar();
      if (k != key && closest_match(k, {key}) == key)
        throw InputError(where_of(file_, kv.first),
                         "unknown key '" + path(k) + "' (did you mean '" + key + "'?)");
    }
    throw InputError(where(), "missing key '" + path(key) + "' (" + what + ")");
  }
  const double v = scalar_number(cmap()[key], file_, path(key));
  if (sources_) sources_->set(path(key), cmap()[key].Scalar(), where(key));
  return v;
}

double MapReader::number_or(const std::string& key, double fallback) {
  note(key);
  if (!has(key)) {
    if (sources_) sources_->set(path(key), format_double(fallback), "default");
    return fallback;
  }
  const double v = scalar_number(cmap()[key], file_, path(key));
  if (sources_) sources_->set(path(key), cmap()[key].Scalar(), where(key));
  return v;
}

std::string MapReader::string_or(const std::string& key, const std::string& fallback) {
  note(key);
  if (!has(key)) {
    if (sources_) sources_->set(path(key), fallback, "default");
    return fallback;
  }
  const YAML::Node n = cmap()[key];
  if (!n.IsScalar()) throw InputError(where(key), "'" + path(key) + "' should be a single word or string");
  if (sources_) sources_->set(path(key), n.Scalar(), where(key));
  return n.Scalar();
}

std::string MapReader::choice_or(const std::string& key, const std::string& fallback,
                                 const std::vector<std::string>& allowed) {
  const std::string v = string_or(key, fallback);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  std::string hint = closest_match(v, allowed);
  throw InputError(where(key), "'" + path(key) + "' = \"" + v + "\" should be one of: " + list +
                                   (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
}

std::vector<double> MapReader::numbers(const std::string& key, size_t min_count) {
  note(key);
  const YAML::Node n = cmap()[key];
  if (!n.IsDefined() || n.IsNull()) throw InputError(where(), "missing key '" + path(key) + "' (a list of numbers)");
  std::vector<double> out;
  if (n.IsScalar()) {
    out = parse_coefficients(n.Scalar(), where(key));
  } else if (n.IsSequence()) {
    for (size_t i = 0; i < n.size(); ++i)
      out.push_back(scalar_number(n[i], file_, path(key) + "[" + std::to_string(i) + "]"));
  } else {
    throw InputError(where(key), "'" + path(key) + "' should be a list of numbers, like [1, 2]");
  }
  if (out.size() < min_count)
    throw InputError(where(key), "'" + path(key) + "' has " + std::to_string(out.size()) +
                                     " numbers; expected at least " + std::to_string(min_count));
  std::string text;
  for (double v : out) text += (text.empty() ? "" : ", ") + format_double(v);
  if (sources_) sources_->set(path(key), "[" + text + "]", where(key));
  return out;
}

void MapReader::finish() const {
  std::vector<std::string> used(used_.begin(), used_.end());
  for (const auto& kv : map_) {
    const std::string k = kv.first.Scalar();
    if (used_.count(k)) continue;
    const std::string hint = closest_match(k, used);
    std::string list;
    for (const auto& u : used) list += (list.empty() ? "" : ", ") + u;
    throw InputError(where_of(file_, kv.first),
                     "unknown key '" + path(k) + "'" +
                         (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; known keys here: " + list);
  }
}

YAML::Node load_yaml_file(const std::string& path) {
  const std::string text = read_input_file(path, "config file", max_config_bytes(), "JOINTDYN_MAX_CONFIG_BYTES");
  if (text.find('\0') != std::string::npos) throw InputError(path, "not a text file (contains NUL bytes)");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw too_deep(location(path, e.mark.line + 1, e.mark.column + 1));
  } catch (const YAML::Exception& e) {
    const int line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
    const int col = e.mark.column >= 0 ? e.mark.column + 1 : 0;
    throw InputError(location(path, line, col), "YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw InputError(location(path, 1), "config file is empty");
  if (!root.IsMap()) throw InputError(where_of(path, root), "config should be a YAML map of sections (joint:, arm:, ...)");
  // yaml-cpp keeps both entries of a repeated key and a lookup silently takes one of them.
  std::set<std::pair<int, int>> seen;
  check_unique_keys_deep(root, path, &seen, 1);
  return root;
}

}  // namespace jointdyn::io
