// jointdyn/cli/fit_presentation.cpp
#include "cli/fit_presentation.hpp"

#include "io/plot.hpp"
#include "pipeline/figures.hpp"

namespace jointdyn::cli {

bool plot_force(const std::string& svg, const std::string& title, const std::string& force_unit,
                const std::vector<double>& t, const std::vector<double>& measured,
                const std::vector<double>& predicted, io::OutputSet* outputs, std::string* error) {
  const io::LineChart c = pipeline::force_chart(title, force_unit, t, measured, predicted);
  return io::draw_plot(io::gnuplot_job({c}, title), svg, outputs, error);
}

}  // namespace jointdyn::cli
