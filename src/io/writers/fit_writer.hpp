// jointdyn/io/writers/fit_writer.hpp: a fit's results as FIT.yaml (loadable by load_model_config, so
// margins, bode, sweep, design and simulate accept it), as JSON (stable keys) and as CSV, for
// both model families in one vocabulary: "parameters" {NAME: {value, std, identifiable, fixed,
// unit}}, "not_identifiable" {NAME: why}, "undetermined", "fit_percent" {channel: %}, "rms",
// "status", "message", "method", "data", "config". The mechanical (IDIM-LS) writers also serve
// `jointdyn validate` (parameter table and JSON, processing), so neither command re-declares them.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "identify/fit_request.hpp"
#include "io/config/experiment_config.hpp"
#include "io/writers/output.hpp"

namespace jointdyn::io {

struct FitContext {
  std::string joint_name = "fitted";
  std::vector<std::string> data_files;
  std::string config;  //!< config path or ""
  std::string method = "output-error, exact ZOH, Levenberg-Marquardt (Ceres)";
  //! Mechanical fits: the experiment (input kind, joint type, columns, processing) as used.
  std::optional<ExperimentConfig> experiment;
  //! Warnings found before the fit (channels dropped by the record screen), shown first.
  std::vector<std::string> warnings;
};

//! Report formats of a fit (the CLI's --format).
enum class ReportFormat { Table, Json, Csv };

//! The report of either family in the given format (table text, JSON text with a newline, CSV).
std::string fit_report(const identify::FitResult& r, const FitContext& c, ReportFormat format);
//! FIT.yaml of either family: a joint config (voltage-driven) or experiment: + fit: (mechanical,
//! read back by load_mechanical_fit). Only for an outcome other than Failed.
std::string fit_result_yaml(const identify::FitResult& r, const FitContext& c);

//! FIT.yaml: `joint:` (total J, B, R, L, Kt, Ke, gear ratio) plus `fit:` metadata. Parameters
//! the data do not determine are still written (a model needs numbers) but marked on their line
//! and in fit.undetermined; they are one of many values that fit the data equally well.
std::string fit_yaml(const identify::FitSummary& s, const FitContext& c);

//! JSON: {"status", "message", "parameters": {"J": {"value", "std", "identifiable", "fixed",
//! "unit"}, ...}, "combinations": {...}, "fit_percent": {...}, "rms": {...}, "noise": {channel:
//! {"value", "source" (given | residual | quantization floor | second difference), "start",
//! "lattice_step"}}, "outliers": [{source, channel, count, samples, sigma, worst_sigmas, times_s,
//! lines}],
//! "identifiable", "undetermined", "advice", "correlation", "records", "solver": {...}, "data"}.
//! An undetermined parameter has "value": null (its representative value is "representative").
Json fit_json(const identify::FitSummary& s, const FitContext& c);

//! Every warning of a run: the context's (before the fit), then the fit's own (outliers,
//! plausibility). JSON "warnings" (always present) and the table's "warning:" lines.
std::vector<std::string> fit_warnings(const identify::FitResult& r, const FitContext& c);
//! Table text (the header line, the warnings, the FullReport).
std::string fit_text(const identify::FitSummary& s, const FitContext& c);
//! CSV: parameter,value,std,identifiable,fixed,unit.
std::string fit_csv(const identify::FitSummary& s);

// Mechanical (IDIM-LS) fits; c.experiment must be set.
//! JSON: the shared keys above plus "experiment", "model", "input", "joint_type", "drive_gain",
//! "relative_error_pct", "condition_number", "residual_std", "residual_unit", "rows_used",
//! "samples", "sample_rate_Hz", "processing", "solver" {loss, loss_scale, irls_iterations, ...}.
Json mechanical_fit_json(const identify::IdimSummary& s, const FitContext& c);
std::string mechanical_fit_text(const identify::IdimSummary& s, const FitContext& c);
//! CSV: parameter,value,std,identifiable,fixed,unit (as fit_csv).
std::string mechanical_fit_csv(const identify::IdimSummary& s, const FitContext& c);

//! "parameters" of a mechanical model: {NAME: {value, std, identifiable, fixed, unit,
//! relative_std_pct, meaning}}.
Json mechanical_parameters_json(const std::vector<identify::FittedParameter>& p, bool prismatic);
//! The parameter table (header row first): param, value, std ("fixed" when held), rel. std %, unit, meaning.
std::vector<std::vector<std::string>> mechanical_parameters_rows(const std::vector<identify::FittedParameter>& p,
                                                                 bool prismatic);
//! Why R, L and Ke (and, current-driven, Kt) are absent: {NAME: why}.
Json mechanical_not_identifiable_json(const ExperimentConfig& c);
//! "Butterworth order 4 at 100 Hz (filtfilt), central differences, ..." and its JSON.
std::string idim_processing_text(const identify::IdimOptions& o);
Json idim_processing_json(const identify::IdimOptions& o);

}  // namespace jointdyn::io
