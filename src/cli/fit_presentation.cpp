// jointdyn/cli/fit_presentation.cpp
#include "cli/fit_presentation.hpp"

#include <sstream>

#include "io/plot.hpp"

namespace jointdyn::cli {

bool plot_force(const std::string& svg, const std::string& title, const std::string& force_unit,
                const std::vector<double>& t, const std::vector<double>& measured,
                const std::vector<double>& predicted, io::OutputSet* outputs, std::string* error) {
  std::ostringstream f;
  f.precision(10);
  f << "# t_s measured predicted error\n";
  for (size_t k = 0; k < t.size(); ++k)
    f << t[k] << " " << measured[k] << " " << predicted[k] << " " << measured[k] - predicted[k] << "\n";
  const std::string data = "force.dat";
  const std::string body = "set title '" + title + "' noenhanced\nset xlabel 'time [s]'\nset ylabel 'force [" +
                           force_unit + "]'\nset grid\nset key top left\nplot '" + data +
                           "' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'measured (gain * u)', '" + data +
                           "' using 1:3 with lines lw 1.5 dt 2 lc rgb '#d62728' title 'model', '" + data +
                           "' using 1:4 with lines lw 1 lc rgb '#444444' title 'error'";
  return io::draw_plot({body, {{data, f.str()}}}, svg, outputs, error);
}

}  // namespace jointdyn::cli
