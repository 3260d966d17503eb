// jointdyn/io/config/fit_result_info.cpp
#include "io/config/fit_result_info.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/text/text.hpp"
#include "io/config/yaml_reader.hpp"

namespace jointdyn::io {

const FitParameterInfo* FitResultInfo::find(const std::string& name) const {
  for (const auto& p : parameters)
    if (p.name == name) return &p;
  return nullptr;
}

namespace {
double number_of(const YAML::Node& n, const std::string& file, const std::string& field) {
  if (!n.IsDefined() || !n.IsScalar()) throw InputError(where_of(file, n), "'" + field + "' should be a number");
  const std::string t = n.Scalar();
  if (t == ".nan" || t == ".NaN" || t == "nan" || t == "null" || t == "~") return std::nan("");
  if (t == ".inf" || t == "inf") return HUGE_VAL;
  double v = 0.0;
  if (!parse_double(t, &v)) throw InputError(where_of(file, n), "'" + field + "' = \"" + t + "\" is not a number");
  return v;
}
bool bool_of(const YAML::Node& n) {
  const std::string t = n.IsDefined() && n.IsScalar() ? n.Scalar() : "";
  return t == "true" || t == "yes" || t == "on";
}
}  // namespace

std::optional<FitResultInfo> load_fit_result_info(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  const YAML::Node f = root["fit"];
  if (!f.IsDefined() || !f.IsMap()) return std::nullopt;
  FitResultInfo info;
  info.path = path;
  const YAML::Node und = f["undetermined"];
  if (und.IsDefined()) {
    info.undetermined_where = where_of(path, und);
    if (!und.IsSequence()) throw InputError(info.undetermined_where, "'fit.undetermined' should be a list of names");
    for (const auto& u : und) info.undetermined.push_back(u.Scalar());
  }
  const YAML::Node ps = f["parameters"];
  if (ps.IsDefined() && ps.IsMap())
    for (const auto& kv : ps) {
      FitParameterInfo p;
      p.name = kv.first.Scalar();
      p.where = where_of(path, kv.first);
      const std::string field = "fit.parameters." + p.name;
      if (!kv.second.IsMap())
        throw InputError(p.where, "'" + field + "' should be a map {value: .., std: .., identifiable: ..}");
      p.value = number_of(kv.second["value"], path, field + ".value");
      p.stddev = number_of(kv.second["std"], path, field + ".std");
      // NaN (not determined) and inf are what a fit writes; a negative std is an edited file.
      if (p.stddev < 0)
        throw InputError(where_of(path, kv.second["std"]), "'" + field + ".std' = " + format_double(p.stddev) +
                                                               " is negative; a standard deviation is >= 0 (.nan when "
                                                               "the fit did not determine it)");
      p.identifiable = bool_of(kv.second["identifiable"]);
      p.fixed = bool_of(kv.second["fixed"]);
      info.parameters.push_back(p);
    }
  return info;
}

}  // namespace jointdyn::io
