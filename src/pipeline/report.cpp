// jointdyn/pipeline/report.cpp: the run behind `jointdyn report` (fit -> margins -> design) and the
// page's outline; the sections are built in report_fit_page.cpp and report_loop_page.cpp.
#include "pipeline/report.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/experiment_config.hpp"
#include "io/config/fit_config.hpp"
#include "io/data/measurement.hpp"
#include "io/text/text.hpp"
#include "model/joint_fields.hpp"
#include "pipeline/design_json.hpp"
#include "pipeline/design_prep.hpp"
#include "pipeline/design_task_run.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/fit_prep.hpp"
#include "pipeline/report_arm.hpp"

namespace jointdyn::pipeline {
namespace {

std::string join(const std::vector<std::string>& v, const std::string& sep = ", ") {
  std::string t;
  for (const auto& s : v) t += (t.empty() ? "" : sep) + s;
  return t;
}

void say(const ReportNoteFn& note, const std::string& text) {
  if (note) note(text);
}

//! The fit, as `jointdyn fit` runs it on a voltage-driven config (or none) and --data: the same
//! preparation (pipeline::prepare_fit: records screened, noise levels, settings), the same solver.
void run_fit_step(const ReportRequest& q, ReportRun* run, const ReportNoteFn& note) {
  FitSettings fs;
  fs.config = q.config;
  fs.data = q.data;
  fs.verbose = false;
  const PreparedFit p = prepare_fit(fs, false, note);
  run->fitted = true;
  run->context = p.context;
  run->fit = pipeline::run_fit(p);
  run->records = p.request.records;
  say(note, "fit: " + run->fit.BriefReport());
  // The fitted joint as FIT.yaml states it: link-side totals with R, L, Kt, Ke and n.
  run->model.path = p.context.data_files.empty() ? "" : p.context.data_files[0];
  run->model.joints = {identify::fitted_joint(run->fit.voltage, p.context.joint_name)};
  run->design_settings = io::default_design_settings(run->model);
}

//! Margins, Bode data and design of every joint of run->model, the design as `jointdyn design` runs
//! it (pipeline::run_design over in: with a task on a rigid-body arm with drive data, each varied n
//! searched inside its drive's gear interval, and the certificate's run with its figures).
void run_loops(const ReportRequest& q, const DesignInputs& in, ReportRun* run, const ReportNoteFn& note) {
  const auto& a = run->model.analysis;
  for (const auto& j : run->model.joints) {
    ReportJoint r;
    r.name = j.name;
    r.loop = analysis::open_loop({j, a});
    r.margins = analysis::analyze(r.loop, a.margins, a.peak);
    r.margins_met = analysis::engineering_rule(r.margins, a.min_gm_dB, a.min_pm_deg);
    const analysis::FrequencySpan span = analysis::default_frequency_range(r.loop, 1.0);
    const double lo = span.empty() ? 1e-2 : span.lo_rad_s, hi = span.empty() ? 1e3 : span.hi_rad_s;
    r.bode = analysis::frequency_response(r.loop, analysis::log_grid(lo, hi, std::max(2, q.bode_points)));
    run->joints.push_back(std::move(r));
  }
  const DesignOutcome o = run_design(in, [&](const std::string& n) { say(note, "design: " + n); });
  const std::vector<DriveTaskData> data = o.task_run ? drive_task_data(*o.task_run) : std::vector<DriveTaskData>{};
  for (size_t i = 0; i < o.run.joints.size(); ++i) {
    const JointDesign& jd = o.run.joints[i];
    ReportJoint& r = run->joints[jd.joint_index];
    r.design = jd;
    r.map = design_map(jd.problem, jd.summary);
    say(note, jd.summary.BriefReport());  // "design JOINT: ..." 
    const io::Json& j = o.json["joints"][i];
    if (!o.certified || !j.contains("drive")) continue;  // no task: no drive block
    r.drive = j["drive"];
    r.drive["certified"] = j["certified"];
    r.drive_text = "Drive of " + r.name + ": " + j["drive"]["message"].get<std::string>() + ".";
    if (j["drive"].contains("simulated")) {  // the certificate's run, in numbers beside its figures
      const io::Json& sim = j["drive"]["simulated"];
      const auto f = [&](const char* k, int sig) {
        return sim.contains(k) && sim[k].is_number() ? io::format_number(sim[k].get<double>(), sig) : std::string("-");
      };
      r.drive_text += " Simulated task: peak current " + f("peak_current_A", 4) + " A, rms " + f("rms_current_A", 4) +
                      " A, peak voltage " + f("peak_voltage_V", 4) + " V, peak motor speed " +
                      f("peak_motor_speed_rad_s", 4) + " rad/s, end error " + f("end_error_pct", 3) + " % of the move" +
                      (j.value("certified", false) ? "; certified." : "; NOT certified.");
    }
    for (const auto& dd : data)
      if (dd.name == r.name) r.drive_charts = drive_task_charts(dd);
  }
  if (o.certified) {
    run->certified = o.certified;
    run->drive_errors = o.drive_errors;
  }
}

}  // namespace

int ReportRun::exit_code() const {
  if (certified && !*certified) return 1;
  if (!fitted) return 0;
  return fit.outcome == identify::FitOutcome::Solved ? 0 : 1;
}

ReportRun run_report(const ReportRequest& q, const ReportNoteFn& note) {
  ReportRun run;
  if (!q.config.empty() && io::is_mechanical_experiment(q.config))
    throw InputError(q.config, "report covers voltage-driven joints; a current-, torque- or force-driven record is "
                               "fitted and plotted with `jointdyn fit CONFIG --data REC.csv --plot FIT.svg`");
  bool has_data = !q.data.empty();
  if (!has_data && !q.config.empty()) {
    try {
      has_data = !io::load_fit_config(q.config).files.empty();
    } catch (const InputError&) {
      has_data = false;  // not a fit config: a joint or arm config (loaded below, with its own errors)
    }
  }
  // The design settings as `jointdyn design` takes them (pipeline/design_prep.hpp): over the fitted
  // joint with the defaults, or from the config (a joint, arm or rigid-body arm config).
  DesignSettingsArgs args;
  args.preset = q.preset;
  args.vary = q.vary;
  args.objective = q.objective;
  args.rate = q.rate;
  args.drive.task.moves = q.moves;
  args.drive.task.trajectory = q.trajectory;
  if (!q.feedforward.empty()) args.drive.feedforward = q.feedforward;
  const bool task = !q.moves.empty() || !q.trajectory.empty();
  if (!task && !q.feedforward.empty())
    throw InputError("--feedforward", "the feed-forward of the task's run needs a task (--move or --trajectory)");
  args.set = q.set;
  if (has_data && !q.set.empty())
    throw InputError("--set " + q.set.front(), "applies to a joint or arm config (margins and design only); a fitted "
                                               "joint's parameters come from the fit");
  DesignInputs in;
  if (has_data) {
    if (task) throw InputError("--move", "the drive's figures need a rigid-body arm config (arm.urdf or arm.dh)");
    run_fit_step(q, &run, note);
    in.cfg = run.model;
    apply_rate_args(q.rate, &in.cfg);  // the digital loop: the fitted joint's margins and design
    in.ds = run.design_settings;
    in.source = run.model.path;
    if (run.fit.outcome != identify::FitOutcome::Failed) {  // a failed fit's page has no design
      apply_design_args(args, &in);
      check_design_inputs(&in);
    }
  } else if (!q.config.empty()) {
    args.config = q.config;
    if (task && !io::is_rigid_body_arm_config(q.config))
      throw InputError("--move", "the drive's figures need a rigid-body arm config (arm.urdf or arm.dh)");
    in = design_inputs(args);  // as `jointdyn design` (the task's drive check and feed-forward included)
    for (size_t j = 0; j < in.cfg.joints.size() && !in.workspaces; ++j) io::validate_joint(in.cfg, j);
  } else {
    throw InputError("command line", "no data: give --data FILE.csv (repeatable), a fit config with data.files, or "
                                     "a joint/arm config (margins and design only)");
  }
  run.model = in.cfg;
  run.design_settings = in.ds;
  if (!run.fitted || run.fit.outcome != identify::FitOutcome::Failed) run_loops(q, in, &run, note);
  if (in.arm && in.workspaces) {
    run.workspace_margins = workspace_margins(run.model, *in.workspaces);
    // "met" on an arm means at every pose: the worst over the workspace decides (as margins --check).
    for (const auto& m : run.workspace_margins)
      for (auto& j : run.joints)
        if (j.name == m.name) j.margins_met = j.margins_met && m.margins_met;
  }
  run.page = report_page(run, q);
  run.html = io::html_report(run.page);
  return run;
}

std::vector<std::string> report_warnings(const ReportRun& run) {
  std::vector<std::string> w;
  if (run.fitted) {
    w = io::fit_warnings(run.fit, run.context);  // what `jointdyn fit` warns of (screen, outliers, units)
    const auto& f = run.fit;
    const auto& s = f.voltage;
    if (f.outcome == identify::FitOutcome::Failed) w.push_back("The fit failed: " + f.message);
    if (f.outcome == identify::FitOutcome::NotConverged)
      w.push_back("The fit did not converge (iteration limit): the best point found is reported.");
    if (!s.undetermined.empty())
      w.push_back("Not determined by these data: " + join(s.undetermined) +
                  ". Their values are one of many that fit equally well; the margins and the design below use them.");
    if (!s.advice.empty()) w.push_back("Advice: " + s.advice);
    std::vector<std::string> bound;
    for (int i = 0; i < identify::kNumParams; ++i)
      if (s.at_bound[static_cast<size_t>(i)]) bound.push_back(identify::param_name(i));
    if (!bound.empty()) w.push_back("On a bound at the solution: " + join(bound) + ".");
    if (std::isfinite(s.reduced_chi2) && s.reduced_chi2 > 4.0)
      w.push_back("Reduced chi^2 = " + io::format_number(s.reduced_chi2, 3) +
                  " (about 1 for a model that explains the data down to the noise): model error or mis-estimated noise.");
  }
  for (const auto& m : run.model.warnings)  // a rigid-body arm's joints without motors (rigid_arm_model_config)
    if (m.find(io::kHeldJointsNote) != std::string::npos) w.push_back(m);
  if (run.certified && !*run.certified)
    w.push_back("The design is NOT certified for the task: a rating is exceeded, a gear ratio is outside its "
                "drive's range or the simulated task does not track within 1 % of the move (the drive sections "
                "below say which).");
  for (const auto& e : run.drive_errors) w.push_back("Drive: " + e);
  for (const auto& j : run.joints) {
    const auto& s = j.design.summary;
    if (!j.margins.margins.closed_loop_stable) w.push_back("Joint " + j.name + ": the closed loop is UNSTABLE.");
    if (!s.ok() && s.status != design::DesignStatus::NotRun)
      w.push_back("Joint " + j.name + ": no design: " + std::string(design::to_string(s.status)) + ": " + s.message);
  }
  return w;
}

io::ReportSection warnings_section(const std::vector<std::string>& warnings) {
  io::ReportSection sec;
  sec.id = "warnings";
  sec.heading = "Warnings";
  sec.paragraphs = warnings;
  sec.warning = true;
  return sec;
}

io::Json report_json(const ReportRun& run, const std::string& out) {
  io::Json verdicts = io::Json::array();
  for (const auto& v : run.page.verdicts)
    verdicts.push_back({{"id", v.id}, {"title", v.title}, {"answer", v.answer}, {"detail", v.detail}});
  io::Json joints = io::Json::array();
  for (const auto& j : run.joints) {
    io::Json d = io::Json::object();
    if (j.design.summary.status != design::DesignStatus::NotRun) d = design_json(j.design, run.design_settings);
    joints.push_back({{"name", j.name},
                      {"gm_db", io::json_number(j.margins.margins.gm_dB)},
                      {"pm_deg", io::json_number(j.margins.margins.pm_deg)},
                      {"closed_loop_stable", j.margins.margins.closed_loop_stable},
                      {"margins_met", j.margins_met},
                      {"design", d},
                      {"drive", j.drive}});
  }
  for (const auto& m : run.workspace_margins)
    for (size_t i = 0; i < run.joints.size(); ++i)
      if (run.joints[i].name == m.name) joints[i]["workspace_margins"] = joint_workspace_margins_json(m, run.model.analysis);
  io::Json certified = nullptr;  // null: no task, nothing to certify
  if (run.certified) certified = *run.certified;
  return {{"out", out}, {"exit_code", run.exit_code()}, {"fitted", run.fitted}, {"certified", certified},
          {"verdicts", verdicts},
          {"warnings", report_warnings(run)}, {"joints", joints}, {"units", "SI"}};
}

io::HtmlReport report_page(const ReportRun& run, const ReportRequest& q) {
  io::HtmlReport p;
  const std::string who = run.fitted ? join(run.context.data_files) : q.config;
  if (run.fitted) {
    p.title = "jointdyn report: joint '" + run.context.joint_name + "' fitted to " + who;
    p.subtitle = "Fit, stability margins and design of one voltage-driven joint, from recorded data.";
  } else {
    p.title = "jointdyn report: " + q.config;
    p.subtitle = run.joints.size() > 1
                     ? "Margins and design per joint of an arm config (" + std::to_string(run.joints.size()) +
                           " joints); no fit: the config gives the joints" +
                           (run.workspace_margins.empty() ? std::string(", and the arm's workspace maps are not part of this page.")
                                                          : std::string("; the margins also at each joint's worst pose over the workspace."))
                     : "Margins and design of a joint config; no fit: the config gives the joint.";
  }
  if (run.fitted) p.verdicts.push_back(identifiability_verdict(run));
  if (!run.joints.empty()) {
    p.verdicts.push_back(margins_verdict(run));
    p.verdicts.push_back(design_verdict(run));
    if (run.certified) p.verdicts.push_back(certified_verdict(run));
  }
  const auto& a = run.model.analysis;
  p.run_info.push_back({"command", q.command_line});
  if (run.fitted) p.run_info.push_back({"data", who});
  if (!q.config.empty()) p.run_info.push_back({"config", q.config});
  p.run_info.push_back({"date", q.date_utc});
  p.run_info.push_back({"version", q.version});
  std::string how;
  if (run.fitted) how += "fit: " + run.context.method + " (identify::run_fit, as `jointdyn fit`); ";
  how += "margins: exact, from polynomial roots, loop V -> " + std::string(analysis::to_string(a.output)) +
         ", criteria GM >= " + io::format_number(a.min_gm_dB, 3) + " dB, PM >= " + io::format_number(a.min_pm_deg, 3) +
         " deg, closed loop stable (as `jointdyn margins`); design: NLopt, preset " + run.design_settings.constraints.preset +
         ", objective " + run.design_settings.objective + " (as `jointdyn design`)";
  p.run_info.push_back({"how", how});
  if (run.fitted) {
    auto fs = fit_sections(run);
    p.sections.insert(p.sections.end(), fs.begin(), fs.end());
  }
  const auto w = report_warnings(run);
  if (!w.empty()) p.sections.insert(p.sections.begin(), warnings_section(w));  // right under the verdicts
  if (!run.workspace_margins.empty()) p.sections.push_back(workspace_margins_section(run));
  for (const auto& j : run.joints) {
    auto js = joint_sections(run, j);
    p.sections.insert(p.sections.end(), js.begin(), js.end());
  }
  p.footer = "Written by " + q.version + " (`jointdyn report`). Numbers in SI units; every figure's exact value is in "
             "its data-value attribute. Self-contained: no script, no external resource.";
  return p;
}

}  // namespace jointdyn::pipeline
