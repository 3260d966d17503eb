// jointdyn/pipeline/validate_report.hpp: a validation's results as JSON, CSV and table text.
// JSON keys: mechanical {"fit", "fitted_on", "method", "model", "parameters", "processing",
// "records": [{"data", "samples", "rows_used", "force_relative_error_pct", "force_fit_percent",
// "closed_loop": null | {...}}], "max_error_pct", "pass"}; voltage-driven {"fit", "method",
// "joint", "records": [{"data", "samples", "channels": {NAME: {"fit_percent",
// "relative_error_pct", "rms_error", "unit"}}}], "max_error_pct", "pass"}.
#pragma once
#include <string>

#include "core/display_units.hpp"
#include "io/writers/output.hpp"
#include "pipeline/validate.hpp"

namespace jointdyn::pipeline {

io::Json validate_json(const ValidationModel& model, const ValidateSummary& s);
std::string validate_csv(const ValidationModel& model, const ValidateSummary& s);
//! The table; a voltage-driven model's rms errors in shown's units (position, velocity, current).
//! A mechanical model's table prints percentages only (the CLI refuses --units for it).
std::string validate_text(const ValidationModel& model, const ValidateSummary& s,
                          const units::DisplayUnits& shown = {});

}  // namespace jointdyn::pipeline
