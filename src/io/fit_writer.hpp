// jointdyn/io/fit_writer.hpp: a fit's results as FIT.yaml (loadable by load_model_config, so
// margins, bode, sweep, design and simulate accept it), as JSON (stable keys) and as CSV.
#pragma once
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "io/output.hpp"

namespace jointdyn::io {

struct FitContext {
  std::string joint_name = "fitted";
  std::vector<std::string> data_files;
  std::string config;  //!< config path or ""
  std::string method = "output-error, exact ZOH, Levenberg-Marquardt (Ceres)";
};

//! FIT.yaml: `joint:` (total J, B, R, L, Kt, Ke, gear ratio) plus `fit:` metadata. Parameters
//! the data do not determine are still written (a model needs numbers) but marked on their line
//! and in fit.undetermined; they are one of many values that fit the data equally well.
std::string fit_yaml(const identify::FitSummary& s, const FitContext& c);

//! JSON: {"status", "message", "parameters": {"J": {"value", "std", "identifiable", "fixed",
//! "unit"}, ...}, "combinations": {...}, "fit_percent": {...}, "rms": {...}, "noise": {...},
//! "identifiable", "undetermined", "advice", "correlation", "records", "solver": {...}, "data"}.
//! An undetermined parameter has "value": null (its representative value is "representative").
Json fit_json(const identify::FitSummary& s, const FitContext& c);

//! Table text (the FullReport with a header line).
std::string fit_text(const identify::FitSummary& s, const FitContext& c);
//! CSV: parameter,value,std,identifiable,fixed,unit.
std::string fit_csv(const identify::FitSummary& s);

}  // namespace jointdyn::io
