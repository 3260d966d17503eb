// jointdyn/cli/fit_presentation.hpp: a fit's --plot, and drawing a mechanical (IDIM-LS) model's force
// against the logged one, shared by `jointdyn fit` and `jointdyn validate` (text and JSON of a mechanical fit
// are io/writers/fit_writer.hpp's). Plots go through io::draw_plot (io/render/plot.hpp).
#pragma once
#include <string>
#include <vector>

#include "core/display_units.hpp"
#include "identify/fit_request.hpp"
#include "io/writers/fit_writer.hpp"
#include "io/writers/output.hpp"

namespace jointdyn::cli {

//! Measured vs predicted force (or torque) and the error over time, as an SVG (gnuplot), staged
//! as `svg` in *outputs. Returns false with *error set when gnuplot is missing or fails.
bool plot_force(const std::string& svg, const std::string& title, const std::string& force_unit,
                const std::vector<double>& t, const std::vector<double>& measured,
                const std::vector<double>& predicted, io::OutputSet* outputs, std::string* error);

//! `jointdyn fit --plot`: the traces and residuals of every time record (a voltage-driven fit), or
//! the force against the logged one (IDIM-LS), staged as `plot` in *outputs; false with the reason
//! printed when it could not be drawn (a record set without time records draws nothing: true).
bool plot_fit(const std::string& plot, const identify::FitRequest& req, const identify::FitResult& r,
              const io::FitContext& ctx, const units::DisplayUnits& shown, io::OutputSet* outputs);

}  // namespace jointdyn::cli
