// jointdyn/pipeline/report_fit_page.cpp: the fit's part of the report page: data vs model and
// residuals per channel, parameters with sigma, the correlation matrix, the identifiability verdict.
// data-keys are the JSON paths of `jointdyn fit --format json` under "fit." (io/writers/fit_writer.hpp).
#include <cmath>
#include <cstdio>

#include "io/writers/output.hpp"
#include "pipeline/figures.hpp"
#include "pipeline/report.hpp"

namespace jointdyn::pipeline {
namespace {
using identify::kNumParams;
using io::ReportCell;
using io::ReportFigure;


bool tied(const identify::FitSummary& s, int i) { return s.tied_ke && i == identify::kKe; }
bool shown(const identify::FitSummary& s, int i) {
  return s.fixed[static_cast<size_t>(i)] || s.identifiable[static_cast<size_t>(i)];
}

io::ReportSection data_section(const ReportRun& run) {
  const auto& s = run.fit.voltage;
  io::ReportSection sec;
  sec.id = "fit";
  sec.heading = "Fit: data vs model";
  sec.paragraphs.push_back(std::string("Status: ") + identify::to_string(run.fit.outcome) + " (" + s.message + ").");
  io::ReportTable t;
  t.id = "fit-channels";
  t.caption = "Per record and channel: fit % = 100 (1 - |y - yhat| / |y - mean y|), rms residual, noise level used as weight.";
  t.header = {"record", "channel", "fit %", "rms residual", "noise", "samples"};
  for (size_t r = 0; r < s.records.size(); ++r)
    for (const auto& ch : s.records[r].channels) {
      const std::string unit = ch.channel == "position" ? "rad" : ch.channel == "velocity" ? "rad/s" : "A";
      const std::string k = "fit.records." + std::to_string(r) + ".channels." + ch.channel + ".";
      t.rows.push_back({io::text_cell(s.records[r].source), io::text_cell(ch.channel),
                        io::figure_cell({k + "fit_percent", ch.fit_percent, "", 5}),
                        io::figure_cell({k + "rms", ch.rms, unit, 4}), io::figure_cell({k + "noise", ch.noise, unit, 3}),
                        io::text_cell(std::to_string(ch.samples))});
    }
  for (const auto& ch : s.frf_channels)
    t.rows.push_back({io::text_cell("frequency response"), io::text_cell(ch.channel),
                      io::figure_cell({"", ch.fit_percent, "", 5}), io::figure_cell({"", ch.rms, "", 4}),
                      io::figure_cell({"", ch.noise, "", 3}), io::text_cell(std::to_string(ch.samples))});
  sec.tables.push_back(t);
  sec.charts = fit_trace_charts(s, run.records);
  if (!s.frf_channels.empty())
    sec.paragraphs.push_back("Frequency-response records are in the table (their curves are in the Bode plot's band).");
  return sec;
}

io::ReportSection parameters_section(const ReportRun& run) {
  const auto& s = run.fit.voltage;
  io::ReportSection sec;
  sec.id = "parameters";
  sec.heading = "Parameters";
  io::ReportTable t;
  t.id = "parameters-table";
  t.caption = "Estimates with one standard deviation (ceres::Covariance scaled by the residual variance); link-side totals.";
  t.header = {"parameter", "value", "sigma (1 std)", "relative sigma", "unit", "identifiability"};
  for (int i = 0; i < kNumParams; ++i) {
    const size_t u = static_cast<size_t>(i);
    const std::string name = identify::param_name(i), k = "fit.parameters." + name + ".";
    const bool show = shown(s, i);
    std::vector<ReportCell> row{io::text_cell(name)};
    row.push_back(io::figure_cell({k + (show ? "value" : "representative"), s.params[u], "", 6}));
    row.push_back(io::figure_cell({k + "std", s.stddev[u], "", 3}));
    const double rel = 100.0 * s.stddev[u] / std::abs(s.params[u]);
    row.push_back(io::text_cell(std::isfinite(rel) ? io::format_number(rel, 3) + " %" : "-"));
    row.push_back(io::text_cell(identify::param_unit(i)));
    if (s.fixed[u]) row.push_back(io::text_cell("fixed"));
    else if (tied(s, i)) row.push_back(io::text_cell("= Kt (tied, SI units)"));
    else if (s.identifiable[u]) row.push_back(io::text_cell("identifiable", "good"));
    else row.push_back(io::text_cell("NOT identifiable (representative value)", "bad"));
    t.rows.push_back(row);
  }
  sec.tables.push_back(t);
  io::ReportTable c;
  c.id = "combinations-table";
  c.caption = "Combinations the data may determine even when the parameters are not (transfer-function coefficients).";
  c.header = {"combination", "formula", "value", "sigma", "unit", "determined"};
  for (const auto& cb : s.combinations)
    c.rows.push_back({io::text_cell(cb.name), io::text_cell(cb.formula),
                      io::figure_cell({"fit.combinations." + cb.name + ".value", cb.value, "", 5}),
                      io::figure_cell({"fit.combinations." + cb.name + ".std", cb.stddev, "", 3}), io::text_cell(cb.unit),
                      cb.determined ? io::text_cell("yes", "good") : io::text_cell("no", "bad")});
  if (!c.rows.empty()) sec.tables.push_back(c);
  return sec;
}

//! Red for positive, blue for negative correlation, stronger with |r|.
std::string corr_colour(double r) {
  if (!std::isfinite(r)) return "";
  char b[48];
  const double a = std::min(1.0, std::abs(r)) * 0.8;
  std::snprintf(b, sizeof b, r >= 0 ? "rgba(207,34,46,%.2f)" : "rgba(9,105,218,%.2f)", a);
  return b;
}

io::ReportSection correlation_section(const ReportRun& run) {
  const auto& s = run.fit.voltage;
  io::ReportSection sec;
  sec.id = "correlation";
  sec.heading = "Correlation of the free parameters";
  std::vector<int> idx;
  for (int i = 0; i < kNumParams; ++i)
    if (!s.fixed[static_cast<size_t>(i)] && !tied(s, i)) idx.push_back(i);
  io::ReportTable t;
  t.id = "correlation-table";
  t.caption = "Red: positive, blue: negative; |r| near 1 means the data trade one parameter for the other.";
  t.header = {""};
  for (int i : idx) t.header.push_back(identify::param_name(i));
  for (int a : idx) {
    std::vector<ReportCell> row{io::text_cell(identify::param_name(a))};
    for (int b : idx) {
      const double r = s.correlation[static_cast<size_t>(a)][static_cast<size_t>(b)];
      ReportCell cell = io::figure_cell(
          {"fit.correlation." + std::string(identify::param_name(a)) + "." + identify::param_name(b), r, "", 3});
      cell.background = a == b ? "#eeeeee" : corr_colour(r);
      row.push_back(cell);
    }
    t.rows.push_back(row);
  }
  sec.tables.push_back(t);
  if (idx.empty()) sec.paragraphs.push_back("Every parameter is fixed: no correlation to show.");
  return sec;
}

}  // namespace

std::vector<io::ReportSection> fit_sections(const ReportRun& run) {
  if (run.fit.outcome == identify::FitOutcome::Failed) {
    io::ReportSection sec;
    sec.id = "fit";
    sec.heading = "Fit";
    sec.paragraphs.push_back("The fit failed: " + run.fit.message + ". Margins and design need a fitted joint.");
    return {sec};
  }
  return {data_section(run), parameters_section(run), correlation_section(run)};
}

io::ReportVerdict identifiability_verdict(const ReportRun& run) {
  const auto& s = run.fit.voltage;
  io::ReportVerdict v;
  v.id = "identifiability";
  v.title = "Identifiable from these data?";
  if (run.fit.outcome == identify::FitOutcome::Failed) {
    v.answer = "fit failed";
    v.tone = io::ReportVerdict::Tone::Bad;
    v.detail = run.fit.message;
    return v;
  }
  std::string det, undet;
  for (int i = 0; i < kNumParams; ++i) {
    const size_t u = static_cast<size_t>(i);
    if (s.fixed[u] || tied(s, i)) continue;
    std::string& t = s.identifiable[u] ? det : undet;
    t += (t.empty() ? "" : ", ") + std::string(identify::param_name(i));
  }
  if (s.all_identifiable) {
    v.answer = "yes";
    v.detail = "Every free parameter (" + det + ") is determined" +
               (run.fit.outcome == identify::FitOutcome::Solved ? "." : ", but the fit did not converge.");
    if (run.fit.outcome != identify::FitOutcome::Solved) v.tone = io::ReportVerdict::Tone::Warn;
  } else {
    v.answer = det.empty() ? "no" : "partly";
    v.tone = det.empty() ? io::ReportVerdict::Tone::Bad : io::ReportVerdict::Tone::Warn;
    v.detail = "Not determined: " + undet + (det.empty() ? "." : "; determined: " + det + ".") +
               (s.advice.empty() ? "" : " " + s.advice);
  }
  for (const auto& ch : s.totals) {
    v.figures.push_back({"fit.fit_percent." + ch.channel, ch.fit_percent, "%", 4});
    v.figure_labels.push_back("fit, " + ch.channel);
  }
  for (int i : {identify::kJ, identify::kB}) {
    const size_t u = static_cast<size_t>(i);
    if (!shown(s, i)) continue;
    v.figures.push_back({"fit.parameters." + std::string(identify::param_name(i)) + ".value", s.params[u],
                         identify::param_unit(i), 4});
    v.figure_labels.push_back(std::string(identify::param_name(i)) +
                              (std::isfinite(s.stddev[u]) ? " (sigma " + io::format_number(100 * s.stddev[u] / std::abs(s.params[u]), 2) + " %)" : ""));
  }
  return v;
}

}  // namespace jointdyn::pipeline
