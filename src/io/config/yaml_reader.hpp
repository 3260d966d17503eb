// jointdyn/io/config/yaml_reader.hpp: INTERNAL to io (includes yaml-cpp). Reads one YAML map with
// locations kept: every value read is recorded with its file:line:col (Node::Mark() is 0-based,
// so +1), every default with "default", and finish() rejects keys nobody asked for, with a
// "did you mean" hint. A missing required key is reported at its enclosing map's line.
#pragma once
#include <yaml-cpp/yaml.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "io/config/config_sources.hpp"

namespace jointdyn::io {

std::string where_of(const std::string& file, const YAML::Node& node);

//! Throws InputError at the second occurrence of a key repeated in `map` (one level; does
//! nothing for a non-map): "file:9:3: duplicate key 'resistance_ohm' (first at line 5)".
void check_unique_keys(const YAML::Node& map, const std::string& file);

class MapReader {
 public:
  //! prefix: dotted path of this map ("joint", "arm.links.upper"), used in sources and messages.
  MapReader(const YAML::Node& map, std::string file, std::string prefix, ConfigSources* sources);

  bool has(const std::string& key) const;
  //! Where a key's value is ("file:line:col"), or this map's location when absent.
  std::string where(const std::string& key) const;
  std::string where() const { return where_of(file_, map_); }
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }

  //! A required number; `what` describes it for the missing-key message ("armature resistance, ohm").
  double number(const std::string& key, const std::string& what);
  //! An optional number with its default (recorded as origin "default").
  double number_or(const std::string& key, double fallback);
  std::string string_or(const std::string& key, const std::string& fallback);
  //! One of the allowed words; the message lists them.
  std::string choice_or(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  //! A sequence of numbers ([a, b, c] or a block list).
  std::vector<double> numbers(const std::string& key, size_t min_count);
  //! A nested map (must be a map); marks the key as known.
  YAML::Node map(const std::string& key) const;
  YAML::Node node(const std::string& key) const;
  //! Mark keys as known without reading them (sections handled elsewhere).
  void accept(const std::string& key);

  //! Throws InputError at the first key that was never read or accepted.
  void finish() const;

 private:
  YAML::Node map_;
  std::string file_;
  std::string prefix_;
  ConfigSources* sources_;
  mutable std::set<std::string> used_;
  std::vector<std::string> known_;
  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  void note(const std::string& key) const;
  const YAML::Node& cmap() const { return map_; }
};

//! Load a YAML file: empty files, non-map roots, syntax errors and a key repeated in any map
//! of the document (nested maps and lists included) become InputError with the file and line.
//! Every config, manifest and truth file is read through here: a regular file of at most
//! max_config_bytes(), maps and lists nested at most kMaxYamlDepth deep (io/data/input_file.hpp).
YAML::Node load_yaml_file(const std::string& path);

}  // namespace jointdyn::io
