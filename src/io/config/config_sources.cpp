// jointdyn/io/config/config_sources.cpp
#include "io/config/config_sources.hpp"

#include <algorithm>

namespace jointdyn::io {

void ConfigSources::set(const std::string& key, const std::string& value, const std::string& origin) {
  for (auto& e : entries_)
    if (e.key == key) {
      e.value = value;
      e.origin = origin;
      return;
    }
  entries_.push_back({key, value, origin});
}

const ConfigEntry* ConfigSources::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

std::string ConfigSources::to_text() const {
  size_t w = 0;
  for (const auto& e : entries_) w = std::max(w, e.key.size() + 3 + e.value.size());
  std::string out;
  for (const auto& e : entries_) {
    std::string line = e.key + " = " + e.value;
    line.resize(std::max(line.size(), w), ' ');
    out += line + "    # " + e.origin + "\n";
  }
  return out;
}

}  // namespace jointdyn::io
