// jointdyn/io/config/fit_result_info.hpp: what a FIT.yaml (written by `jointdyn fit --out`) says about
// how well its joint is determined: the `fit:` section's parameters (value, 1-sigma std,
// identifiable, fixed), `undetermined` and the gear ratio the data were taken at. design reads it
// to refuse a design on undetermined parameters and to build the fit's K-sigma box.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace jointdyn::io {

struct FitParameterInfo {
  std::string name;  //!< J, B, R, L, Kt, Ke
  double value = 0.0;
  double stddev = 0.0;  //!< 1 sigma; NaN when not computed
  bool identifiable = false;
  bool fixed = false;
  std::string where;  //!< file:line of its entry
};

struct FitResultInfo {
  std::string path;
  std::vector<FitParameterInfo> parameters;
  std::vector<std::string> undetermined;  //!< fit.undetermined
  std::string undetermined_where;         //!< file:line of fit.undetermined
  const FitParameterInfo* find(const std::string& name) const;
};

//! The fit: section of path; nullopt when the file has none (a hand-written config). Throws
//! InputError (file:line) when the section is malformed.
std::optional<FitResultInfo> load_fit_result_info(const std::string& path);

}  // namespace jointdyn::io
