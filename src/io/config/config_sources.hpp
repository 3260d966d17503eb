// jointdyn/io/config/config_sources.hpp: where each effective setting came from (default, a YAML
// file:line, or the command line), for --print-config (like `config list --sources`).
#pragma once
#include <string>
#include <vector>

namespace jointdyn::io {

struct ConfigEntry {
  std::string key;     //!< dotted path, e.g. "joint.resistance_ohm"
  std::string value;   //!< as text
  std::string origin;  //!< "default", "configs/x.yaml:7:3" or "cli (--delay)"
};

class ConfigSources {
 public:
  //! Set or replace the entry for key.
  void set(const std::string& key, const std::string& value, const std::string& origin);
  const ConfigEntry* find(const std::string& key) const;
  const std::vector<ConfigEntry>& entries() const { return entries_; }
  //! "key = value    # origin", one per line, aligned.
  std::string to_text() const;

 private:
  std::vector<ConfigEntry> entries_;
};

}  // namespace jointdyn::io
