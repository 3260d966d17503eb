// jointdyn/cli/bode_command.cpp: `jointdyn bode` - frequency-response data (and an SVG plot).
#include <cmath>
#include <iostream>
#include <memory>

#include "analysis/discrete.hpp"
#include "analysis/frequency_response.hpp"
#include "analysis/margins.hpp"
#include "cli/command_registry.hpp"
#include "cli/common.hpp"
#include "core/error.hpp"
#include "cli/units_option.hpp"
#include "core/display_units.hpp"
#include "io/writers/output.hpp"
#include "io/render/plot.hpp"
#include "io/text/text.hpp"
#include "io/text/values.hpp"
#include "io/render/gnuplot_chart.hpp"
#include "pipeline/figures.hpp"

namespace jointdyn::cli {
namespace {

struct BodeArgs {
  CommonArgs common;
  CoefficientArgs coeffs;
  std::string joint;
  double w_min = -1, w_max = -1;
  int points = 500;
  std::string frequencies;
  std::string plot;
  std::string units;  //!< --units: the table's and the plot's frequency unit (rad/s or Hz)
};

// The frequencies of system s: --frequencies (each > 0, and within Nyquist for a digital loop), or
// the default log grid between --w-min and --w-max (the system's default range where not given).
std::vector<double> frequency_grid(const BodeArgs& a, const System& s) {
  std::vector<double> w;
  if (!a.frequencies.empty()) {
    w = io::parse_values(a.frequencies, "--frequencies");
    for (double x : w) {
      if (!(x > 0)) throw InputError("--frequencies", "frequencies must be > 0 rad/s, got " + io::format_double(x));
      if (s.tf.discrete() && x > analysis::nyquist_rad_s(s.tf.dt_s) * (1 + 1e-9))
        throw InputError("--frequencies", io::format_double(x) + " rad/s is above the Nyquist frequency pi/dt = " +
                                              io::format_double(analysis::nyquist_rad_s(s.tf.dt_s)) + " rad/s");
    }
  } else {
    const analysis::FrequencySpan range = analysis::default_frequency_range(s.tf);
    double lo = range.lo_rad_s, hi = range.hi_rad_s;
    if (a.w_min > 0) lo = a.w_min;
    if (a.w_max > 0) hi = a.w_max;
    if (!(hi > lo)) throw InputError("--w-min/--w-max", "need w_min < w_max");
    if (s.tf.discrete() && hi > analysis::nyquist_rad_s(s.tf.dt_s) * (1 + 1e-9))
      throw InputError("--w-max", io::format_double(hi) + " rad/s is above the Nyquist frequency pi/dt = " +
                                      io::format_double(analysis::nyquist_rad_s(s.tf.dt_s)) + " rad/s");
    w = analysis::log_grid(lo, hi, a.points);
  }
  return w;
}

// The report's Bode figure (pipeline/figures.hpp), two panels per system, for gnuplot.
io::PlotJob bode_plot_job(const BodeArgs& a, const std::vector<System>& systems,
                          const std::vector<std::vector<analysis::FrequencyPoint>>& responses,
                          const units::DisplayUnits& shown) {
  std::vector<io::ChartPanel> panels;
  for (size_t i = 0; i < systems.size(); ++i)
    for (auto& c : pipeline::bode_charts(systems[i].name, systems[i].tf, analysis::stability_margins(systems[i].tf),
                                         responses[i], shown))
      panels.push_back(std::move(c));
  return io::gnuplot_job(panels, "Bode: " + (a.common.config.empty() ? std::string("G(s)") : a.common.config));
}

int run_bode(const BodeArgs& a) {
  io::ModelConfig cfg;
  auto systems = systems_from(a.common, a.coeffs, a.joint, &cfg);
  if (a.common.print_config) {
    std::cout << cfg.sources.to_text();
    return 0;
  }
  if (a.common.out.empty() && a.common.format == Format::Table && a.plot.empty())
    std::cerr << "note: no --out given; printing the data to stdout\n";
  const units::DisplayUnits shown = units::DisplayUnits::parse(a.units);
  const units::Quantity hz = units::Quantity::Frequency;
  const bool table = a.common.format == Format::Table && a.common.out.empty();
  // The CSV (file, stdout or the plot's data) stays SI and is written number by number (no cell
  // strings: linear in points); the table on screen shows --units.
  std::string csv = "joint,w_rad_s,magnitude_dB,phase_deg,re,im\n";
  size_t points = 0;
  std::vector<std::vector<std::string>> shown_rows{
      {"joint", std::string(shown.show(hz, 1.0) == 1.0 ? "w " : "f ") + shown.label(hz), "magnitude dB", "phase deg",
       "re", "im"}};  // w rad/s or f Hz: the grid flags stay rad/s either way
  io::Json jj = io::Json::array();
  std::vector<std::vector<analysis::FrequencyPoint>> responses;  // per system, for the plot
  for (const auto& s : systems) {
    const std::vector<double> w = frequency_grid(a, s);
    responses.push_back(analysis::frequency_response(s.tf, w));
    const auto& fr = responses.back();
    csv.reserve(csv.size() + fr.size() * (s.name.size() + 5 * 24));
    points += fr.size();
    io::Json pts = io::Json::array();
    char buf[40];
    for (const auto& p : fr) {
      csv += s.name;
      for (double x : {p.w_rad_s, p.magnitude_dB, p.phase_deg, p.G.real(), p.G.imag()}) {
        csv += ',';
        csv.append(buf, io::format_double_to(x, buf));
      }
      csv += '\n';
      if (table)
        shown_rows.push_back({s.name, io::format_double(shown.show(hz, p.w_rad_s)), io::format_double(p.magnitude_dB),
                              io::format_double(p.phase_deg), io::format_double(p.G.real()),
                              io::format_double(p.G.imag())});
      if (a.common.format == Format::Json) pts.push_back({{"w_rad_s", p.w_rad_s}, {"magnitude_db", io::json_number(p.magnitude_dB)},
                     {"phase_deg", p.phase_deg}});
    }
    if (a.common.format == Format::Json) jj.push_back({{"name", s.name}, {"points", std::move(pts)}});
  }
  // Every file of the run is staged and committed together: a failed plot writes none (exit 1).
  io::OutputSet outputs;
  std::string report, wrote;  // stdout; the "wrote" lines only once the files are in place
  if (a.common.format == Format::Json) {
    const std::string text = io::dump_json(io::Json{{"source", a.common.config}, {"units", "SI"}, {"warnings", cfg.warnings}, {"joints", jj}}) + "\n";
    if (!a.common.out.empty()) outputs.stage(a.common.out, text);
    else report = text;
  } else {
    if (!a.common.out.empty()) {
      outputs.stage(a.common.out, csv);
      wrote = "wrote " + a.common.out + " (" + std::to_string(points) +
               " points: w_rad_s, magnitude_dB, phase_deg, re, im)\n";
    } else {
      report = a.common.format == Format::Csv ? csv : io::format_table(shown_rows);
    }
  }
  if (!a.plot.empty()) {
    std::string err;
    if (!io::draw_plot(bode_plot_job(a, systems, responses, shown), a.plot, &outputs, &err)) {
      std::cout << report;
      std::cerr << "error: " << err << "\nbode: no output file written\n";
      return 1;
    }
    wrote += "wrote " + a.plot + "\n";
  }
  outputs.commit();
  std::cout << report << wrote;
  return 0;
}

void add_bode_command(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<BodeArgs>();
  CLI::App* sub = app.add_subcommand("bode", "Frequency-response data (CSV/JSON) and an optional SVG Bode plot");
  sub->footer(
      "Frequency response of the open loop C(jw) G(jw) (C = Kp for the P controller, Kp = loop_gain_V_per_rad,\n"
      "default 1; --controller pd|pid adds Kd s/(Tf s + 1) and Ki/s, analysis/loop_spec.hpp): magnitude [dB],\n"
      "continuous phase [deg], real and imaginary parts. Default grid: 500 log-spaced points, two decades\n"
      "beyond the outermost pole/zero and crossovers. A digital loop (--rate HZ, or --dt with z-domain\n"
      "coefficients) is G(e^(jwT)), its grid ending at the Nyquist frequency pi/T.\n"
      "Units: --w-min, --w-max and --frequencies always take angular frequency w in rad/s, also with\n"
      "--units Hz, which changes only what the table and plot show: the column 'f Hz' = w / (2 pi)\n"
      "(--frequencies 6.283 is 1 Hz). CSV and JSON stay SI (w_rad_s).\n"
      "Examples:\n"
      "  jointdyn bode configs/paper_joint1.yaml --set Kp=4 --frequencies 1,10,100\n"
      "  jointdyn bode configs/paper_joint1.yaml --rate 1000 --frequencies 10,100,1000,3141.59\n"
      "  jointdyn bode configs/paper_joint1.yaml --out bode.csv --plot bode.svg\n"
      "  jointdyn bode configs/paper_joint1.yaml --controller pid --set Kp=20 --set Kd=0.2 --set Ki=10 --set Tf=0.002\n"
      "  jointdyn bode --num 1 --den \"1 3 2 0\" --frequencies 0.1,1,10 --format json\n"
      "  jointdyn bode configs/paper_joint1.yaml --frequencies log:6.283:6283:7 --units Hz   # 1 Hz to 1 kHz");
  add_common_options(sub, &args->common, "Write the data here (CSV, or JSON with --format json)");
  add_controller_option(sub, &args->common);
  add_coefficient_options(sub, &args->coeffs);
  sub->add_option("--joint", args->joint, "Only this joint of an arm config");
  sub->add_option("--w-min", args->w_min, "Lowest frequency w [rad/s, also with --units Hz]")->check(kPositive);
  sub->add_option("--w-max", args->w_max, "Highest frequency w [rad/s, also with --units Hz]")->check(kPositive);
  sub->add_option("--points", args->points, "Grid points (log-spaced)")->check(CLI::Range(2, 1000000));
  sub->add_option("--frequencies", args->frequencies,
                  "Exact frequencies w instead of the default grid [rad/s, also with --units Hz]: a list "
                  "(0.1,1,10) or log:LO:HI:N / lin:LO:HI:N (N points, ends included)");
  add_units_option(sub, &args->units);
  sub->add_option("--plot", args->plot, plot_option_help("magnitude and phase"));
  sub->callback([args, exit_code]() { *exit_code = run_bode(*args); });
}

}  // namespace
JOINTDYN_REGISTER_COMMAND(20, add_bode_command);
}  // namespace jointdyn::cli
