// jointdyn/pipeline/report_arm.hpp: `jointdyn report ARM_CONFIG --data LOG.csv`: an arm
// identification (pipeline/arm_identify.hpp, as `jointdyn fit ARM_CONFIG` runs it) on the one-page
// report (io/render/html_report.hpp). Verdicts: identifiable? (base parameters determined of all, the
// condition number), predicts the log? (fit % per joint), physically consistent set? (its torque
// difference to the base solution). Sections: per joint the measured and predicted torque and the
// residual on the rows the fit uses (pipeline/figures.hpp), the joints' sigma / fit % / rms / max,
// the base parameters with sigma and identifiability, the combinations a poor log does determine,
// the consistent set per link, the signal processing. data-keys: the JSON paths of
// `jointdyn fit ARM_CONFIG --format json` under "fit." (e.g. fit.base_parameters.3.value).
#pragma once
#include <string>
#include <vector>

#include "io/render/html_report.hpp"
#include "io/writers/output.hpp"
#include "pipeline/arm_identify.hpp"
#include "pipeline/report.hpp"

namespace jointdyn::pipeline {

//! True for a request the arm identification page serves: a rigid-body arm config with --data.
bool is_arm_report_request(const ReportRequest& request);

struct ArmReportRun {
  ArmFitRun fit;
  std::vector<identify::ArmPrediction> predictions;  //!< per --data log, the fit's own rows
  io::HtmlReport page;
  std::string html;
  //! 0: every base parameter identified; 1: not identifiable or a bad record (the page says so).
  int exit_code() const { return pipeline::exit_code(fit); }
};

//! Fit and render. InputError for bad input (config, logs, flags such as --preset/--vary: exit 2).
ArmReportRun run_arm_report(const ReportRequest& request);

//! Warnings of the page: base parameters not identifiable (and the combinations that are), a
//! scaled condition number above 100, joints predicted below 90 % fit, a failed consistent set, rows dropped.
std::vector<std::string> arm_report_warnings(const ArmReportRun& run);

//! The section of a rigid-body arm config's margins-and-design page (no --data): per joint the
//! worst GM and PM over the workspace with the poses, beside the nominal pose's (run.workspace_margins,
//! the figures of `jointdyn margins ARM_CONFIG`; data-keys joints.I.workspace_margins.KEY).
io::ReportSection workspace_margins_section(const ReportRun& run);

//! {"out", "exit_code", "fitted": true, "kind": "arm_identification", "verdicts": [{"id", "title",
//! "answer", "detail"}], "warnings": [...], "base_parameter_count", "identifiable_count",
//! "condition_number", "joints": [{"name", "sigma_Nm", "fit_pct", "rms_error_Nm", "max_error_Nm"}]}.
io::Json arm_report_json(const ArmReportRun& run, const std::string& out);

}  // namespace jointdyn::pipeline
