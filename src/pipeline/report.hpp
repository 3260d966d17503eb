// jointdyn/pipeline/report.hpp: `jointdyn report`: fit -> margins -> design of one joint, and the
// one-page HTML report of all three (io/render/html_report.hpp renders it). With data (--data or a fit
// config's data.files) the joint is fitted (identify::run_fit, voltage-driven, as `jointdyn fit`
// does) and the fitted joint's loop is analysed and designed with the defaults of `jointdyn design`
// (vary B in [1e-5, 10], n fixed, classic preset) and the request's overrides, by pipeline::run_design. Without data, a
// joint or arm config gives the joints: the page then holds margins and design per joint only.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/frequency_response.hpp"
#include "analysis/loop_report.hpp"
#include "identify/fit_request.hpp"
#include "io/config/design_config.hpp"
#include "io/writers/fit_writer.hpp"
#include "io/render/html_report.hpp"
#include "io/config/model_config.hpp"
#include "io/text/values.hpp"
#include "pipeline/config_overrides.hpp"
#include "pipeline/arm_margins.hpp"
#include "pipeline/design_joints.hpp"
#include "pipeline/design_map.hpp"

namespace jointdyn::pipeline {

struct ReportRequest {
  std::string config;             //!< a fit config (data:/identify:), a joint/arm config, or ""
  std::vector<std::string> data;  //!< measurement CSVs (replace the config's data.files)
  std::string preset;             //!< design preset: "" (config's, else classic), classic, paper
  std::vector<std::string> vary;  //!< --vary NAME=LO:HI or NAME=V1,V2 (io::apply_vary)
  std::vector<std::string> set;   //!< --set KEY=VALUE / JOINT.KEY=VALUE on a joint or arm config (not with data)
  //! --move / --trajectory on a rigid-body arm with drive data: the design simulated over this task
  //! (the certificate of `jointdyn design`), and per joint its speed-torque plane and current.
  std::vector<std::string> moves;
  std::string trajectory;
  //! As `jointdyn design`: --objective, --feedforward (of the task's run), --rate / --computation-delay
  //! (the digital loop, for the margins and the design). With a task and drive data a varied n is
  //! searched inside each joint's gear interval (pipeline::run_design, as design does).
  std::string objective;
  std::string feedforward;
  RateArgs rate;
  std::string command_line;       //!< the command as run, shown in the header
  std::string date_utc;           //!< when, shown in the header (the caller reads the clock)
  std::string version;            //!< "jointdyn 0.1.0"
  int bode_points = 400;          //!< points of each Bode curve
};

//! One joint's loop: its margins and design.
struct ReportJoint {
  std::string name;
  model::TransferFunction loop;     //!< analysis::open_loop of the joint (the analysis settings' output)
  analysis::LoopReport margins;
  bool margins_met = false;         //!< analysis::engineering_rule with the analysis settings
  std::vector<analysis::FrequencyPoint> bode;
  JointDesign design;
  std::optional<DesignMap> map;
  //! With a task: the drive check's line and the speed-torque plane and current over the task.
  std::string drive_text;
  std::vector<io::LineChart> drive_charts;
  io::Json drive = io::Json::object();  //!< the design JSON's "drive" block (report --format json)
};

struct ReportRun {
  bool fitted = false;              //!< false: joints from a config (no fit section)
  identify::FitResult fit;
  io::FitContext context;
  std::vector<identify::Measurement> records;  //!< the fitted time records (for the charts)
  io::ModelConfig model;            //!< the fitted joint (or the config's joints) and analysis settings
  io::DesignSettings design_settings;
  std::vector<ReportJoint> joints;
  //! A rigid-body arm config: per joint the worst margins over the workspace with the poses, as
  //! `jointdyn margins ARM_CONFIG` finds them (pipeline/arm_margins.hpp); empty otherwise.
  std::vector<JointWorkspaceMargins> workspace_margins;
  io::HtmlReport page;
  std::string html;
  //! With a task (--move / --trajectory): every joint inside its drive and tracking (the design's
  //! certificate, as `jointdyn design --move`); nullopt without a task.
  std::optional<bool> certified;
  std::vector<std::string> drive_errors;  //!< why not certified, one line each (also in the warnings)
  //! 0: page written and the fit converged (or no fit) and, with a task, the design certified; 1: the
  //! fit failed or did not converge, or the task's design is not certified (the page says so).
  //! The margins and design verdicts do not change it: they are on the page.
  int exit_code() const;
};

//! Notes while the run goes ("fit: 1 record ...", "design: ..."), for stderr.
using ReportNoteFn = std::function<void(const std::string& note)>;

//! Fit, analyse, design and render. InputError for bad input (files, config, flags: exit 2).
ReportRun run_report(const ReportRequest& request, const ReportNoteFn& note = {});

//! The page of a run (what run_report stores in page); split out for tests.
io::HtmlReport report_page(const ReportRun& run, const ReportRequest& request);
//! The fit's sections (data vs model, parameters, correlation, warnings); report_fit_page.cpp.
std::vector<io::ReportSection> fit_sections(const ReportRun& run);
//! The verdict on identifiability; report_fit_page.cpp.
io::ReportVerdict identifiability_verdict(const ReportRun& run);
//! Bode with margins, design map and constraint table of one joint; report_loop_page.cpp.
std::vector<io::ReportSection> joint_sections(const ReportRun& run, const ReportJoint& joint);
//! The margins and design verdicts (of the first joint; an arm: over all joints).
io::ReportVerdict margins_verdict(const ReportRun& run);
io::ReportVerdict design_verdict(const ReportRun& run);
//! With a task (run.certified): "Certified for the task?", certified or NOT certified with the reasons.
io::ReportVerdict certified_verdict(const ReportRun& run);
//! Warnings of the run: what `jointdyn fit` warns of (record screen, outliers, units), then fit
//! advice, undetermined parameters, bounds, unstable loops and infeasible designs.
std::vector<std::string> report_warnings(const ReportRun& run);
//! The page's "Warnings" section (marked as a warning) of these lines; every report page puts it
//! right under its verdicts when there are any.
io::ReportSection warnings_section(const std::vector<std::string>& warnings);
//! The run in short, as `jointdyn report --format json` prints it and Python's report() returns it:
//! {"out", "exit_code", "verdicts": [{"id", "title", "answer", "detail"}], "warnings": [...],
//!  "joints": [{"name", "gm_db", "pm_deg", "design": {...}, on a rigid-body arm "workspace_margins":
//!  pipeline::joint_workspace_margins_json}]}.
io::Json report_json(const ReportRun& run, const std::string& out);

}  // namespace jointdyn::pipeline
