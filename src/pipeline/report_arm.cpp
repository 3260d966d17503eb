// jointdyn/pipeline/report_arm.cpp: an arm identification on the report page (pipeline/report_arm.hpp).
#include "pipeline/report_arm.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/report.hpp"

namespace jointdyn::pipeline {
namespace {

using Tone = io::ReportVerdict::Tone;

std::vector<std::string> joint_names(const ArmFitRun& run) {
  std::vector<std::string> n;
  for (const auto* s : run.cfg.arm.moving()) n.push_back(s->joint_name);
  return n;
}

bool estimated(const ArmFitRun& run) { return run.fit.theta.size() == run.base.count(); }

int identifiable_count(const ArmFitRun& run) {
  if (!estimated(run)) return 0;
  return static_cast<int>(std::count(run.fit.identifiable.begin(), run.fit.identifiable.end(), true));
}

double min_fit_pct(const ArmFitRun& run) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& j : run.fit.joints) m = std::min(m, j.fit_pct);
  return m;
}

io::ReportVerdict identifiability(const ArmFitRun& run) {
  io::ReportVerdict v;
  v.id = "identifiability";
  v.title = "Identifiable from these data?";
  const int n = run.base.count(), k = identifiable_count(run);
  if (!estimated(run)) {
    v.answer = "no";
    v.tone = Tone::Bad;
    v.detail = run.fit.message;
    return v;
  }
  v.answer = k == n ? "yes" : k == 0 ? "no" : "partly";
  v.tone = k == n ? Tone::Good : k == 0 ? Tone::Bad : Tone::Warn;
  v.detail = std::to_string(k) + " of the " + std::to_string(n) + " base parameters determined (" +
             std::to_string(run.base.inertial_count) + " inertial, " + std::to_string(run.base.joint_term_count) +
             " joint terms)" + (k == n ? "." : "; the log determines the others only in the combinations listed below.");
  v.figures.push_back({"fit.condition_number", run.fit.condition_number, "", 4});
  v.figure_labels.push_back("condition number");
  v.figures.push_back({"fit.scaled_condition_number", run.fit.scaled_condition_number, "", 4});
  v.figure_labels.push_back("scaled (unit columns)");
  return v;
}

io::ReportVerdict prediction(const ArmFitRun& run) {
  io::ReportVerdict v;
  v.id = "prediction";
  v.title = "Does the model predict the log?";
  if (run.fit.joints.empty()) {
    v.answer = "-";
    v.tone = Tone::Bad;
    v.detail = "No fit: " + run.fit.message;
    return v;
  }
  const double m = min_fit_pct(run);
  v.answer = m >= 90.0 ? "yes" : "partly";
  v.tone = m >= 90.0 ? Tone::Good : Tone::Warn;
  v.detail = "Fit % = 100 (1 - |tau - tau_hat| / |tau - mean tau|) per joint on the rows fitted (not a validation: "
             "`jointdyn validate FIT.json --data OTHER.csv` checks another log).";
  const auto names = joint_names(run);
  for (size_t j = 0; j < run.fit.joints.size(); ++j) {
    v.figures.push_back({"fit.joints." + std::to_string(j) + ".fit_pct", run.fit.joints[j].fit_pct, "%", 4});
    v.figure_labels.push_back("fit, " + names[j]);
  }
  return v;
}

io::ReportVerdict consistency(const ArmFitRun& run) {
  io::ReportVerdict v;
  v.id = "consistent";
  v.title = "A physically consistent set?";
  if (!run.consistent.ok) {
    v.answer = "none";
    v.tone = Tone::Bad;
    v.detail = run.consistent.message;
    return v;
  }
  const double d = run.consistent.torque_difference_pct;
  v.answer = d <= 1.0 ? "yes" : "yes, with a torque difference";
  v.tone = d <= 1.0 ? Tone::Good : Tone::Warn;
  v.detail = "Every link a body (mass > 0, inertia positive definite with the triangle inequality), its torques this "
             "far from the base solution's; `jointdyn fit --arm-config ID.yaml` writes it for arm, design and --simulate.";
  v.figures.push_back({"fit.consistent_parameters.torque_difference_pct", d, "%", 3});
  v.figure_labels.push_back("torque difference");
  return v;
}

io::ReportSection residual_section(const ArmReportRun& r) {
  const ArmFitRun& run = r.fit;
  io::ReportSection sec;
  sec.id = "arm-residuals";
  sec.heading = "Torque: measured vs predicted, per joint";
  const std::string st = identify::to_string(run.fit.status);
  sec.paragraphs.push_back("Status: " + st + (run.fit.message == st ? "" : " (" + run.fit.message + ")") + ".");
  io::ReportTable t;
  t.id = "arm-joints-table";
  t.caption = "Per joint: sigma (the weight of its rows), fit %, rms and largest residual, on the decimated rows the fit uses.";
  t.header = {"joint", "sigma", "fit %", "rms residual", "max residual"};
  const auto names = joint_names(run);
  for (size_t j = 0; j < run.fit.joints.size(); ++j) {
    const auto& jr = run.fit.joints[j];
    const std::string k = "fit.joints." + std::to_string(j) + ".";
    t.rows.push_back({io::text_cell(names[j]), io::figure_cell({k + "sigma_Nm", jr.sigma_Nm, "N m", 4}),
                      io::figure_cell({k + "fit_pct", jr.fit_pct, "", 5}),
                      io::figure_cell({k + "rms_error_Nm", jr.rms_error_Nm, "N m", 4}),
                      io::figure_cell({k + "max_error_Nm", jr.max_error_Nm, "N m", 4})});
  }
  if (!t.rows.empty()) sec.tables.push_back(t);
  for (size_t i = 0; i < r.predictions.size(); ++i) {
    if (!r.predictions[i].ok) {
      sec.paragraphs.push_back(run.request.data[i] + ": " + r.predictions[i].message);
      continue;
    }
    const auto c = arm_torque_charts(r.predictions[i], names, i, run.request.data[i]);
    sec.charts.insert(sec.charts.end(), c.begin(), c.end());
  }
  return sec;
}

io::ReportSection base_section(const ArmFitRun& run) {
  io::ReportSection sec;
  sec.id = "base-parameters";
  sec.heading = "Base parameters";
  sec.page_break_before = true;
  sec.paragraphs.push_back(std::to_string(run.base.count()) + " base parameters of " +
                           std::to_string(run.regressor.num_parameters()) +
                           " (the combinations the dynamics can tell apart; QR of the regressor over random states).");
  io::ReportTable t;
  t.id = "base-parameters-table";
  t.caption = "IDIM-WLS estimates with one standard deviation (the weighted least-squares covariance); identifiable: "
              "its column's part orthogonal to the others above 1e-3 of its norm (read it with the relative sigma).";
  t.header = {"base parameter", "value", "sigma (1 std)", "relative sigma", "unit", "identifiability", "config"};
  const bool fitted = estimated(run);
  for (int i = 0; i < run.base.count(); ++i) {
    const size_t u = static_cast<size_t>(i);
    const bool id = fitted && run.fit.identifiable[u];
    const std::string k = "fit.base_parameters." + std::to_string(i) + ".";
    std::vector<io::ReportCell> row{io::text_cell(run.base.combinations[u])};
    row.push_back(io::figure_cell({k + (id ? "value" : "estimate"), fitted ? run.fit.theta[i] : std::nan(""), "", 5}));
    row.push_back(io::figure_cell({id ? k + "std" : "", id ? run.fit.stddev[i] : std::nan(""), "", 3}));
    const double rel = id ? 100.0 * run.fit.stddev[i] / std::abs(run.fit.theta[i]) : std::nan("");
    row.push_back(io::text_cell(std::isfinite(rel) ? io::format_number(rel, 3) + " %" : "-"));
    row.push_back(io::text_cell(run.base.units[u]));
    row.push_back(id ? io::text_cell("identifiable", "good") : io::text_cell("NOT identifiable", "bad"));
    row.push_back(io::figure_cell({k + "config_value", run.prior[i], "", 4}));
    t.rows.push_back(row);
  }
  sec.tables.push_back(t);
  io::ReportTable c;
  c.id = "arm-combinations-table";
  c.caption = "Combinations of base parameters this log determines when it does not determine each one.";
  c.header = {"combination", "value", "sigma"};
  for (size_t i = 0; i < run.fit.combinations.size(); ++i) {
    const auto& cb = run.fit.combinations[i];
    const std::string k = "fit.identifiable_combinations." + std::to_string(i) + ".";
    c.rows.push_back({io::text_cell(cb.base_text), io::figure_cell({k + "value", cb.value, "", 5}),
                      io::figure_cell({k + "std", cb.stddev, "", 3})});
  }
  if (!c.rows.empty()) sec.tables.push_back(c);
  return sec;
}

io::ReportSection consistent_section(const ArmFitRun& run) {
  io::ReportSection sec;
  sec.id = "consistent-parameters";
  sec.heading = "Physically consistent set";
  const io::Json j = arm_fit_json(run)["consistent_parameters"];
  io::ReportTable t;
  t.id = "consistent-links-table";
  t.caption = "Per link: mass, centre of mass and the inertia about it in the link frame (the arm config's "
              "convention); the nearest body to the base solution.";
  t.header = {"link", "mass", "com x", "com y", "com z", "Ixx", "Iyy", "Izz", "physical"};
  for (size_t l = 0; l < j["links"].size(); ++l) {
    const auto& e = j["links"][l];
    const std::string k = "fit.consistent_parameters.links." + std::to_string(l) + ".";
    std::vector<io::ReportCell> row{io::text_cell(e["link"].get<std::string>()),
                                    io::figure_cell({k + "mass_kg", e["mass_kg"].get<double>(), "kg", 4})};
    for (int a = 0; a < 3; ++a)
      row.push_back(io::figure_cell({k + "com_m." + std::to_string(a), e["com_m"][a].get<double>(), "m", 4}));
    for (int a = 0; a < 3; ++a)
      row.push_back(io::figure_cell({k + "inertia_kg_m2." + std::to_string(a), e["inertia_kg_m2"][a].get<double>(), "kg m^2", 4}));
    row.push_back(e["physical"].get<bool>() ? io::text_cell("yes", "good") : io::text_cell("no", "bad"));
    t.rows.push_back(row);
  }
  sec.tables.push_back(t);
  return sec;
}

io::ReportSection signals_section(const ArmFitRun& run) {
  const identify::ArmSignals& s = run.fit.signals;
  io::ReportSection sec;
  sec.id = "arm-signals";
  sec.heading = "Signal processing";
  sec.paragraphs.push_back(
      "First log: " + std::to_string(s.raw_rows) + " rows, " + std::to_string(s.repeated_rows) + " repeated and " +
      std::to_string(s.out_of_order_rows) + " out of order dropped, " + std::to_string(s.gaps) +
      " gaps bridged (longest " + io::format_number(s.max_gap_s * 1e3, 3) + " ms); resampled at " +
      io::format_number(s.sample_rate_Hz, 4) + " Hz, zero-phase Butterworth at " + io::format_number(s.cutoff_Hz, 4) +
      " Hz" + (s.cutoff_from_data ? " (5 x the motion bandwidth " + io::format_number(s.motion_bandwidth_Hz, 3) + " Hz)" : "") +
      ", decimation " + std::to_string(s.decimation) + ", " + std::to_string(run.fit.rows_used) + " rows per joint fitted.");
  return sec;
}

}  // namespace

io::ReportSection workspace_margins_section(const ReportRun& run) {
  io::ReportSection sec;
  sec.id = "workspace-margins";
  sec.heading = "Margins over the workspace";
  sec.paragraphs.push_back(
      "A joint's loop depends on the pose q only through its link inertia Jl = M_ii(q) (J = n Jm + Jl / n), so "
      "its worst margin over the workspace (the box of joint limits) is the worst over Jl's range, found as "
      "`jointdyn margins ARM_CONFIG` finds it; the pose is where it is worst (angles of the motorised joints, "
      "base to tip, rad).");
  io::ReportTable t;
  t.id = "workspace-margins-table";
  t.caption = "Per joint: the nominal pose's margins and the worst GM and worst PM over the workspace, each at its pose.";
  t.header = {"joint", "case", "GM", "PM", "gain crossover", "Jl", "pose q [rad]", "stable"};
  for (size_t i = 0; i < run.workspace_margins.size(); ++i) {
    const JointWorkspaceMargins& m = run.workspace_margins[i];
    size_t ji = 0;
    while (ji < run.joints.size() && run.joints[ji].name != m.name) ++ji;
    const std::string k = "joints." + std::to_string(ji) + ".workspace_margins.";
    const std::pair<const char*, const PoseMargins*> cases[] = {
        {"nominal", &m.nominal}, {"worst GM", &m.worst_gm}, {"worst PM", &m.worst_pm}};
    for (const auto& [which, p] : cases) {
      const auto& g = p->report.margins;
      const bool gm = p == &m.worst_gm, pm = p == &m.worst_pm;
      std::string q;
      for (double v : p->q_rad) q += (q.empty() ? "" : ", ") + io::format_number(v, 4);
      t.rows.push_back({io::text_cell(p == &m.nominal ? m.name : ""), io::text_cell(which),
                        io::figure_cell({gm ? k + "gain_margin_dB" : "", g.gm_dB, "dB", 5}),
                        io::figure_cell({pm ? k + "phase_margin_deg" : "", g.pm_deg, "deg", 5}),
                        io::figure_cell({"", g.wp_rad_s, "rad/s", 4}),
                        io::figure_cell({"", p->link_inertia_kg_m2, "kg m^2", 5}), io::text_cell("[" + q + "]"),
                        g.closed_loop_stable ? io::text_cell("yes", "good") : io::text_cell("NO", "bad")});
    }
  }
  sec.tables.push_back(t);
  return sec;
}

bool is_arm_report_request(const ReportRequest& q) {
  return !q.data.empty() && !q.config.empty() && io::is_rigid_body_arm_config(q.config);
}

std::vector<std::string> arm_report_warnings(const ArmReportRun& r) {
  const ArmFitRun& run = r.fit;
  std::vector<std::string> w;
  if (!estimated(run)) {
    w.push_back("Nothing estimated: " + run.fit.message);
    return w;
  }
  std::string undet;
  for (int i = 0; i < run.base.count(); ++i)
    if (!run.fit.identifiable[static_cast<size_t>(i)]) undet += (undet.empty() ? "" : "; ") + run.base.combinations[static_cast<size_t>(i)];
  if (!undet.empty())
    w.push_back("Not identifiable from these data (the log excites too little; `jointdyn excite` designs one that "
                "does): " + undet + ".");
  if (run.fit.scaled_condition_number > 100.0)
    w.push_back("Scaled condition number " + io::format_number(run.fit.scaled_condition_number, 4) +
                " (above 100 with unit columns: the log moves some base parameters nearly together, so small torque "
                "errors move their estimates much; `jointdyn excite` designs a log that separates them).");
  const auto names = joint_names(run);
  for (size_t j = 0; j < run.fit.joints.size(); ++j)
    if (run.fit.joints[j].fit_pct < 90.0)
      w.push_back("Joint " + names[j] + ": fit " + io::format_number(run.fit.joints[j].fit_pct, 4) +
                  " % (below 90 %: its torque is mostly what the model does not explain, e.g. noise or friction it lacks).");
  if (!run.consistent.ok) w.push_back("No physically consistent set: " + run.consistent.message);
  else if (run.consistent.torque_difference_pct > 1.0)
    w.push_back("The physically consistent set's torques are " + io::format_number(run.consistent.torque_difference_pct, 3) +
                " % from the base solution's (above 1 %: the base solution is not a body).");
  return w;
}

ArmReportRun run_arm_report(const ReportRequest& q) {
  if (!q.preset.empty()) throw InputError("--preset", "an arm identification page has no design (run `jointdyn design` on the identified arm)");
  if (!q.vary.empty()) throw InputError("--vary", "an arm identification page has no design (run `jointdyn design` on the identified arm)");
  if (!q.set.empty())
    throw InputError("--set " + q.set.front(), "an arm identification page fits the arm's parameters from the logs "
                                               "(give --set to `jointdyn report ARM_CONFIG` without --data)");
  ArmReportRun r;
  ArmFitRequest fr;
  fr.config = q.config;
  fr.data = q.data;
  r.fit = fit_arm_config(fr);
  const ArmFitRun& run = r.fit;
  for (size_t i = 0; estimated(run) && i < q.data.size() && i < run.fit.signals_per_record.size(); ++i) {
    const identify::ArmSignals& s = run.fit.signals_per_record[i];
    identify::ArmSignalOptions so;
    so.cutoff_Hz = s.cutoff_Hz, so.decimation = s.decimation, so.edge_samples = s.edge_samples;
    r.predictions.push_back(identify::predict_arm(run.regressor, run.base, run.fit.theta, read_arm_log(q.data[i], run.cfg).record, so));
  }
  io::HtmlReport& p = r.page;
  std::string who;
  for (const auto& d : q.data) who += (who.empty() ? "" : ", ") + d;
  p.title = "jointdyn report: arm '" + run.cfg.arm.name + "' identified from " + who;
  p.subtitle = "Base parameters with sigma, residuals per joint and the physically consistent set of a rigid-body arm, "
               "from logs of the whole arm moving.";
  p.verdicts = {identifiability(run), prediction(run), consistency(run)};
  p.run_info = {{"command", q.command_line}, {"data", who}, {"config", q.config}, {"date", q.date_utc}, {"version", q.version},
                {"how", "IDIM-WLS as `jointdyn fit ARM_CONFIG` (pipeline/arm_identify): the log resampled, q filtered "
                        "and differentiated, the base regressor decimated, each joint weighed by its residual sigma; "
                        "the consistent set by log-Cholesky pseudo-inertias"}};
  const auto w = arm_report_warnings(r);
  if (!w.empty()) p.sections.push_back(warnings_section(w));
  p.sections.push_back(residual_section(r));
  if (estimated(run)) {
    p.sections.push_back(base_section(run));
    if (run.consistent.ok) p.sections.push_back(consistent_section(run));
    p.sections.push_back(signals_section(run));
  }
  p.footer = "Written by " + q.version + " (`jointdyn report`). Numbers in SI units; every figure's exact value is in "
             "its data-value attribute, its data-key the path in `jointdyn fit ARM_CONFIG --format json`. Self-contained.";
  r.html = io::html_report(p);
  return r;
}

io::Json arm_report_json(const ArmReportRun& r, const std::string& out) {
  io::Json verdicts = io::Json::array();
  for (const auto& v : r.page.verdicts)
    verdicts.push_back({{"id", v.id}, {"title", v.title}, {"answer", v.answer}, {"detail", v.detail}});
  const io::Json fj = arm_fit_json(r.fit);
  return {{"out", out},
          {"exit_code", r.exit_code()},
          {"fitted", true},
          {"kind", "arm_identification"},
          {"verdicts", verdicts},
          {"warnings", arm_report_warnings(r)},
          {"base_parameter_count", r.fit.base.count()},
          {"identifiable_count", identifiable_count(r.fit)},
          {"condition_number", fj["condition_number"]},
          {"joints", fj["joints"]},
          {"units", "SI"}};
}

}  // namespace jointdyn::pipeline
