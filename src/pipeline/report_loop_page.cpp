// jointdyn/pipeline/report_loop_page.cpp: the loop's part of the report page: Bode of the joint's
// open loop with GM marked at the phase crossover and PM at the gain crossover, the margins table,
// the design map (feasible region, optimum), the design and constraint tables, and their verdicts.
// data-keys: "margins.<joint>.<key of `jointdyn margins --format json`>" and
// "design.<joint>.<key of `jointdyn design --format json`'s joint>".
#include <cctype>
#include <cmath>

#include "design/design_problem.hpp"
#include "io/writers/output.hpp"
#include "model/joint_fields.hpp"
#include "pipeline/design_json.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/report.hpp"

namespace jointdyn::pipeline {
namespace {
using io::format_number;
using io::ReportCell;

std::string unit_of(const std::string& var) {
  const model::JointField* f = model::find_joint_field_by_name(var);
  return f ? f->unit : "";
}

io::ReportTable margins_table(const ReportRun& run, const ReportJoint& j) {
  const auto& m = j.margins.margins;
  const auto& a = run.model.analysis;
  const std::string k = "margins." + j.name + ".";
  io::ReportTable t;
  t.id = "margins-" + figure_slug(j.name);
  t.caption = "Exact margins (polynomial roots, never a grid); inf: no crossover in the band.";
  t.header = {"figure", "value", "where", "criterion", "met"};
  const bool gm_ok = m.gm_dB >= a.min_gm_dB, pm_ok = m.pm_deg >= a.min_pm_deg;
  t.rows.push_back({io::text_cell("gain margin GM"), io::figure_cell({k + "gm_db", m.gm_dB, "dB", 5}),
                    io::figure_cell({k + "wg_rad_s", m.wg_rad_s, "rad/s", 5}),
                    io::text_cell(">= " + format_number(a.min_gm_dB, 3) + " dB"),
                    io::text_cell(gm_ok ? "yes" : "NO", gm_ok ? "good" : "bad")});
  t.rows.push_back({io::text_cell("phase margin PM"), io::figure_cell({k + "pm_deg", m.pm_deg, "deg", 5}),
                    io::figure_cell({k + "wp_rad_s", m.wp_rad_s, "rad/s", 5}),
                    io::text_cell(">= " + format_number(a.min_pm_deg, 3) + " deg"),
                    io::text_cell(pm_ok ? "yes" : "NO", pm_ok ? "good" : "bad")});
  t.rows.push_back({io::text_cell("closed loop"), io::text_cell(m.closed_loop_stable ? "stable" : "UNSTABLE"),
                    io::text_cell(m.stability_method), io::text_cell("stable"),
                    io::text_cell(m.closed_loop_stable ? "yes" : "NO", m.closed_loop_stable ? "good" : "bad")});
  // What a reader ranks loops by: Kv (what peak:paper ranks by), the bandwidth below and wp above;
  // the paper's 400-dB "peak gain" kept, labelled as the paper's.
  t.rows.push_back({io::text_cell("velocity constant Kv"),
                    io::figure_cell({k + "Kv_per_s", analysis::velocity_constant(j.loop), "1/s", 5}),
                    io::text_cell("lim s L(s)"), io::text_cell(""), io::text_cell("")});
  const bool paper = j.margins.peak.definition == "paper";
  t.rows.push_back({io::text_cell(paper ? "the paper's peak gain" : "peak gain"),
                    io::figure_cell({k + "peak_db", j.margins.peak.value_dB, "dB", 5}),
                    io::text_cell(paper ? "20 log10 |L(jw)| at w = " + format_number(a.peak.w_lo_rad_s, 3) + " rad/s"
                                        : j.margins.peak.definition),
                    io::text_cell(""), io::text_cell("")});
  t.rows.push_back({io::text_cell("closed-loop -3 dB bandwidth"),
                    io::figure_cell({k + "closed_loop.bandwidth_rad_s", j.margins.closed_loop.bandwidth_rad_s, "rad/s", 4}),
                    io::text_cell(""), io::text_cell(""), io::text_cell("")});
  return t;
}

io::ReportSection design_section(const ReportRun& run, const ReportJoint& j) {
  const auto& s = j.design.summary;
  const auto& p = j.design.problem;
  const std::string k = "design." + j.name + ".";
  io::ReportSection sec;
  sec.id = "design-" + figure_slug(j.name);
  sec.heading = "Design of joint " + j.name + ": maximise " + s.objective_name;
  sec.page_break_before = true;
  sec.paragraphs.push_back("Preset " + run.design_settings.constraints.preset + ", status " + design::to_string(s.status) +
                           ": " + s.message + " (" + std::to_string(s.evaluations) + " model evaluations).");
  io::ReportTable v;
  v.id = "design-variables-" + figure_slug(j.name);
  v.caption = "Decision variables: the start (the joint as given) and the optimum.";
  v.header = {"variable", "start", "optimum", "box", "unit"};
  for (size_t i = 0; i < p.variables.size(); ++i) {
    const auto& var = p.variables[i];
    const std::string box = var.discrete() ? std::to_string(var.choices.size()) + " available values"
                                           : "[" + format_number(var.lo, 3) + ", " + format_number(var.hi, 3) + "]";
    v.rows.push_back({io::text_cell(var.name),
                      io::figure_cell({"", i < s.start_x.size() ? s.start_x[i] : std::nan(""), "", 5}),
                      io::figure_cell({k + "design." + var.name, i < s.x.size() ? s.x[i] : std::nan(""), "", 6}),
                      io::text_cell(box), io::text_cell(unit_of(var.name))});
  }
  const std::string ou = objective_unit(s.objective_name);
  v.rows.push_back({io::text_cell(s.objective_name + " (objective)"), io::figure_cell({"", s.start_objective, ou, 5}),
                    io::figure_cell({k + "objective.value", s.objective, ou, 6}), io::text_cell("maximise"),
                    io::text_cell(ou)});
  if (s.objective_name == "peak:paper" && !s.x.empty()) {  // the paper's 400-dB figure ranks as Kv: show that
    const analysis::RankingFigures f = design_ranking(j.design);
    v.rows.push_back({io::text_cell("velocity constant Kv (what peak:paper ranks by)"), io::text_cell(""),
                      io::figure_cell({k + "figures.Kv_per_s", f.velocity_constant_per_s, "1/s", 6}),
                      io::text_cell("maximised with the objective"), io::text_cell("1/s")});
  }
  sec.tables.push_back(v);
  io::ReportTable c;
  c.id = "constraints-" + figure_slug(j.name);
  c.caption = "Constraints at the optimum (NLopt inequality constraints, never penalties).";
  c.header = {"constraint", "value", "sense", "bound", "active", "satisfied", "quantity"};
  for (size_t i = 0; i < s.constraints.size(); ++i) {
    const auto& q = s.constraints[i];
    c.rows.push_back({io::text_cell(q.name), io::figure_cell({k + "constraints." + std::to_string(i) + ".value", q.value, "", 6}),
                      io::text_cell(q.sense), io::text_cell(format_number(q.bound, 4)), io::text_cell(q.active ? "active" : "-"),
                      io::text_cell(q.satisfied ? "yes" : "NO", q.satisfied ? "good" : "bad"),
                      io::text_cell(constraint_text(q.name))});
  }
  sec.tables.push_back(c);
  if (j.map) {
    const io::ChartPanel f = design_map_figure(*j.map);
    if (std::holds_alternative<io::HeatMap>(f)) sec.maps.push_back(std::get<io::HeatMap>(f));
    else sec.charts.push_back(std::get<io::LineChart>(f));
  }
  else sec.paragraphs.push_back("No design map: the search found no design.");
  return sec;
}

//! "B = 0.0125 N m s/rad, n = 1" of a design summary.
std::string design_text(const JointDesign& d) {
  std::string t;
  for (size_t i = 0; i < d.summary.x.size(); ++i)
    t += (t.empty() ? "" : ", ") + d.summary.variable_names[i] + " = " + format_number(d.summary.x[i], 4) +
         (unit_of(d.summary.variable_names[i]).empty() ? "" : " " + unit_of(d.summary.variable_names[i]));
  return t;
}

}  // namespace

std::vector<io::ReportSection> joint_sections(const ReportRun& run, const ReportJoint& j) {
  io::ReportSection b;
  b.id = "bode-" + figure_slug(j.name);
  b.heading = "Loop of joint " + j.name + ": Bode with the margins";
  b.page_break_before = true;
  b.paragraphs.push_back("Open loop V -> " + std::string(analysis::to_string(run.model.analysis.output)) +
                         (j.loop.delay_s > 0 ? ", delay " + format_number(j.loop.delay_s, 4) + " s" : "") +
                         ". GM is marked at the phase crossover wg (red), PM at the gain crossover wp (green).");
  b.tables.push_back(margins_table(run, j));
  b.charts = bode_charts(j.name, j.loop, j.margins.margins, j.bode);
  std::vector<io::ReportSection> out{b, design_section(run, j)};
  if (!j.drive_charts.empty()) {  // a task on a rigid-body arm with drive data (report --move)
    io::ReportSection d;
    d.id = "drive-" + figure_slug(j.name);
    d.heading = "Drive of joint " + j.name + " over the task: speed-torque plane and current";
    d.paragraphs.push_back(j.drive_text + " The task simulated on the coupled arm at the design, with the amplifier's "
                           "limits: the operating points in the motor's speed-torque plane (link-side torque n Kt i) "
                           "against the continuous and peak current limits and the supply lines V = R i + Ke w.");
    d.charts = j.drive_charts;
    out.push_back(d);
  }
  return out;
}

io::ReportVerdict margins_verdict(const ReportRun& run) {
  io::ReportVerdict v;
  v.id = "margins";
  v.title = "Stability margins met?";
  const auto& a = run.model.analysis;
  bool all = true;
  std::string failing;
  for (const auto& j : run.joints)
    if (!j.margins_met) all = false, failing += (failing.empty() ? "" : ", ") + j.name;
  v.answer = all ? "met" : "NOT met";
  v.tone = all ? io::ReportVerdict::Tone::Good : io::ReportVerdict::Tone::Bad;
  v.detail = "Criteria: GM >= " + format_number(a.min_gm_dB, 3) + " dB, PM >= " + format_number(a.min_pm_deg, 3) +
             " deg, closed loop stable" + (run.workspace_margins.empty() ? "" : ", at every pose of the workspace") +
             (all ? "." : "; failing: joint " + failing + ".");
  if (run.joints.size() > 1) v.detail += " Figures of joint " + run.joints[0].name + "; the others below.";
  const ReportJoint& j = run.joints[0];
  const auto& m = j.margins.margins;
  const std::string k = "margins." + j.name + ".";
  v.figures = {{k + "gm_db", m.gm_dB, "dB", 4}, {k + "wg_rad_s", m.wg_rad_s, "rad/s", 4},
               {k + "pm_deg", m.pm_deg, "deg", 4}, {k + "wp_rad_s", m.wp_rad_s, "rad/s", 4}};
  v.figure_labels = {"gain margin GM", "at phase crossover wg", "phase margin PM", "at gain crossover wp"};
  return v;
}

io::ReportVerdict certified_verdict(const ReportRun& run) {
  io::ReportVerdict v;
  v.id = "certified";
  v.title = "Certified for the task?";
  const bool ok = run.certified && *run.certified;
  v.answer = ok ? "certified" : "NOT certified";
  v.tone = ok ? io::ReportVerdict::Tone::Good : io::ReportVerdict::Tone::Bad;
  if (ok) {
    v.detail = "The margins hold over the workspace, every joint's n lies in its drive's gear range, and the task "
               "simulated on the coupled arm with the amplifiers stays inside every rating and tracks within the "
               "tolerance (the drive sections below).";
  } else {
    v.detail = "Why:";
    for (const auto& e : run.drive_errors) v.detail += " " + e + ".";
    if (run.drive_errors.empty()) v.detail += " see the drive sections below.";
  }
  return v;
}

io::ReportVerdict design_verdict(const ReportRun& run) {
  io::ReportVerdict v;
  v.id = "design";
  v.title = "Recommended design";
  bool all = true;
  for (const auto& j : run.joints) all = all && j.design.summary.ok();
  const ReportJoint& j = run.joints[0];
  const auto& s = j.design.summary;
  v.answer = s.ok() ? design_text(j.design) : "no feasible design";
  v.tone = all ? io::ReportVerdict::Tone::Good : io::ReportVerdict::Tone::Bad;
  const std::string ou = objective_unit(s.objective_name);
  std::string active;
  for (const auto& c : s.constraints)
    if (c.active) active += (active.empty() ? "" : ", ") + constraint_text(c.name);
  v.detail = s.ok() ? "Maximises " + s.objective_name + " under preset " + run.design_settings.constraints.preset +
                          ": every constraint holds at the optimum" +
                          (active.empty() ? "" : " (binding: " + active + ")") +
                          (run.joints.size() > 1 ? "; joint " + j.name + ", every joint below." : ".")
                    : s.message;
  if (!s.ok()) return v;
  if (run.fitted && !run.fit.undetermined.empty()) {
    // A design of a plant the data do not fix: its numbers rest on values the fit could not find.
    std::string names;
    for (const auto& n : run.fit.undetermined) names += (names.empty() ? "" : ", ") + n;
    v.tone = io::ReportVerdict::Tone::Warn;
    v.answer += " (not to be trusted)";
    v.detail = "The fit leaves " + names + " undetermined (see Warnings), so this design rests on values the data "
               "do not fix; fix them from a datasheet (--fix) or record more excitation. " + v.detail;
  }
  const std::string k = "design." + j.name + ".";
  v.figures = {{k + "objective.value", s.objective, ou, 4},
               {"", s.start_objective, ou, 4},
               {k + "margins.gm_db", s.margins.gm_dB, "dB", 4},
               {k + "margins.pm_deg", s.margins.pm_deg, "deg", 4}};
  v.figure_labels = {s.objective_name + " at the optimum", "at the start (as given)", "GM at the optimum",
                     "PM at the optimum"};
  for (size_t i = 0; i < s.start_x.size() && i < s.variable_names.size(); ++i) {
    v.figures.push_back({"", s.start_x[i], unit_of(s.variable_names[i]), 4});
    v.figure_labels.push_back(s.variable_names[i] + (run.fitted ? " as fitted" : " as given"));
  }
  return v;
}

}  // namespace jointdyn::pipeline
