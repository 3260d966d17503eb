// jointdyn/cli/fit_presentation.cpp
#include "cli/fit_presentation.hpp"

#include <iostream>

#include "io/render/plot.hpp"
#include "pipeline/figures.hpp"

namespace jointdyn::cli {

bool plot_force(const std::string& svg, const std::string& title, const std::string& force_unit,
                const std::vector<double>& t, const std::vector<double>& measured,
                const std::vector<double>& predicted, io::OutputSet* outputs, std::string* error) {
  const io::LineChart c = pipeline::force_chart(title, force_unit, t, measured, predicted);
  return io::draw_plot(io::gnuplot_job({c}, title), svg, outputs, error);
}

//! The plot of the fit: the report's trace and residual charts (pipeline/figures.hpp) drawn by
//! gnuplot, in shown's units; an empty script when there is no time record.
namespace {
io::PlotJob plot_job(const identify::FitSummary& s, const std::vector<identify::Measurement>& recs,
                     const units::DisplayUnits& shown, bool png) {
  if (recs.empty() || s.records.empty()) return {};
  std::vector<io::ChartPanel> panels;
  for (auto& c : pipeline::fit_trace_charts(s, recs, shown)) panels.emplace_back(std::move(c));
  const std::string title = "jointdyn fit: " + recs[0].source +
                            (recs.size() > 1 ? " and " + std::to_string(recs.size() - 1) + " more" : "");
  return io::gnuplot_job(panels, title, png);
}
}  // namespace

// Draws --plot into *outputs; false (with the message printed) when it could not be drawn.
bool plot_fit(const std::string& plot, const identify::FitRequest& req, const identify::FitResult& r,
              const io::FitContext& ctx, const units::DisplayUnits& shown, io::OutputSet* outputs) {
  std::string perr;
  if (r.family == identify::ModelFamily::Mechanical) {
    const auto& s = r.mechanical;
    if (plot_force(plot, "IDIM-LS fit: " + ctx.experiment->name + " on " + ctx.data_files[0],
                   ctx.experiment->force_si(), s.signals.t_s, s.signals.force, s.predicted, outputs, &perr))
      return true;
    std::cerr << "jointdyn fit: " << perr << "\n";
    return false;
  }
  const bool png = plot.size() >= 4 && plot.substr(plot.size() - 4) == ".png";
  const io::PlotJob job = plot_job(r.voltage, req.records, shown, png);
  if (job.script.empty()) {
    std::cerr << "fit: --plot draws time records only; nothing drawn\n";
    return true;
  }
  if (io::draw_plot(job, plot, outputs, &perr)) return true;
  std::cerr << "fit: " << perr << "\n";
  return false;
}

}  // namespace jointdyn::cli
