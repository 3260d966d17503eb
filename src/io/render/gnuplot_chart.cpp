// jointdyn/io/render/gnuplot_chart.cpp
#include "io/render/gnuplot_chart.hpp"

#include <algorithm>
#include <cmath>

#include "io/text/text.hpp"

namespace jointdyn::io {
namespace {

std::string num(double v) { return format_double(v); }

std::string axis_label(const ChartAxis& a) { return a.unit.empty() ? a.label : a.label + " [" + a.unit + "]"; }

std::string line_style(const std::string& color, double width, bool dashed) {
  return "lw " + num(width / 1.5) + " lc rgb " + gnuplot_quote(color) + (dashed ? " dt 2" : "");
}

// The axes of a panel: labels, log scales and fixed ranges.
std::string axes(const ChartAxis& x, const ChartAxis& y) {
  std::string s = "set xlabel " + gnuplot_quote(axis_label(x)) + "\nset ylabel " + gnuplot_quote(axis_label(y)) + "\n";
  if (x.log) s += "set logscale x\n";
  if (y.log) s += "set logscale y\n";
  if (std::isfinite(x.lo) && std::isfinite(x.hi)) s += "set xrange [" + num(x.lo) + ":" + num(x.hi) + "]\n";
  if (std::isfinite(y.lo) && std::isfinite(y.hi)) s += "set yrange [" + num(y.lo) + ":" + num(y.hi) + "]\n";
  return s;
}

const std::string kReset = "unset arrow\nunset label\nunset logscale\nset autoscale\nunset title\n";

std::string line_panel(const LineChart& c, const std::string& file, std::string* data) {
  std::string s = "set title " + gnuplot_quote(c.title) + "\n" + axes(c.x, c.y);
  for (const ChartRule& r : c.rules) {
    s += r.vertical ? "set arrow from " + num(r.value) + ", graph 0 to " + num(r.value) + ", graph 1"
                    : "set arrow from graph 0, first " + num(r.value) + " to graph 1, first " + num(r.value);
    s += " nohead dt 2 lc rgb " + gnuplot_quote(r.color) + "\n";
    if (!r.label.empty())
      s += "set label " + gnuplot_quote(r.label) + (r.vertical ? " at " + num(r.value) + ", graph 0.95 rotate by 90 right"
                                                               : " at graph 0.01, first " + num(r.value) + " offset 0,0.5") +
           " tc rgb " + gnuplot_quote(r.color) + "\n";
  }
  for (const ChartSegment& g : c.segments) {
    s += "set arrow from " + num(g.x0) + "," + num(g.y0) + " to " + num(g.x1) + "," + num(g.y1) + " heads lw 2 lc rgb " +
         gnuplot_quote(g.color) + "\n";
    if (!g.label.empty())
      s += "set label " + gnuplot_quote(g.label) + " at " + num(g.x1) + "," + num(0.5 * (g.y0 + g.y1)) +
           " offset 1,0 tc rgb " + gnuplot_quote(g.color) + "\n";
  }
  std::vector<std::string> plots;
  int index = 0;
  for (const ChartSeries& sr : c.series) {
    // At most ~5000 points a series: a picture has no more pixels, and the SVG stays small.
    const size_t step = std::max<size_t>(1, sr.x.size() / 5000);
    for (size_t k = 0; k < sr.x.size() && k < sr.y.size(); k += step)
      *data += std::isfinite(sr.x[k]) && std::isfinite(sr.y[k]) ? num(sr.x[k]) + " " + num(sr.y[k]) + "\n" : "\n";
    *data += "\n\n";  // the end of an index block
    plots.push_back(gnuplot_quote(file) + " index " + std::to_string(index++) + " using 1:2 with lines " +
                    line_style(sr.color, sr.width, sr.dashed) +
                    (sr.label.empty() ? " notitle" : " title " + gnuplot_quote(sr.label)));
  }
  for (const ChartPoint& p : c.points) {
    *data += num(p.x) + " " + num(p.y) + "\n\n\n";
    plots.push_back(gnuplot_quote(file) + " index " + std::to_string(index++) + " using 1:2 with points pt 7 ps 1.5 lc rgb " +
                    gnuplot_quote(p.color) + (p.label.empty() ? " notitle" : " title " + gnuplot_quote(p.label)));
  }
  if (plots.empty()) return s + kReset;  // nothing to draw: an empty panel keeps the layout
  s += "plot ";
  for (size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n     " : "") + plots[i];
  return s + "\n" + kReset;
}

// A heat map: on a log-spaced grid (x.log, y.log: the design maps) in log10 coordinates, as
// gnuplot's `with image` needs a regular grid, which a log-spaced one is in log10; on a linear grid
// as given. Excluded cells are NaN (drawn blank); the boundary and the marker when there are any.
std::string map_panel(const HeatMap& h, const std::string& file, std::string* data) {
  const size_t nx = h.xs.size(), ny = h.ys.size();
  const auto cx = [&h](double v) { return h.x.log ? std::log10(v) : v; };
  const auto cy = [&h](double v) { return h.y.log ? std::log10(v) : v; };
  for (size_t j = 0; j < ny; ++j) {
    for (size_t i = 0; i < nx; ++i) {
      const size_t k = j * nx + i;
      const bool shown = k < h.values.size() && std::isfinite(h.values[k]) && (k >= h.mask.size() || h.mask[k]);
      *data += num(cx(h.xs[i])) + " " + num(cy(h.ys[j])) + " " + (shown ? num(h.values[k]) : "NaN") + "\n";
    }
    *data += "\n";
  }
  *data += "\n";
  for (const auto& b : h.boundary) *data += num(cx(b[0])) + " " + num(cy(b[1])) + "\n";
  *data += "\n\n";
  ChartAxis x = h.x, y = h.y;
  if (x.log) x.label = "log10 " + x.label;
  if (y.log) y.label = "log10 " + y.label;
  x.log = y.log = false;
  std::string s = "set title " + gnuplot_quote(h.excluded_label.empty() ? h.title
                                                                         : h.title + " (white: " + h.excluded_label + ")") +
                  "\n" + axes(x, y);
  if (nx > 0 && ny > 0)
    s += "set xrange [" + num(cx(h.xs.front())) + ":" + num(cx(h.xs.back())) + "]\nset yrange [" + num(cy(h.ys.front())) +
         ":" + num(cy(h.ys.back())) + "]\n";
  s += "set cblabel " + gnuplot_quote(h.value_label) + "\nset palette rgb 33,13,10\nset key below\n";
  s += "plot " + gnuplot_quote(file) + " index 0 using 1:2:3 with image notitle";
  if (!h.boundary.empty())
    s += ", \\\n     " + gnuplot_quote(file) + " index 1 using 1:2 with points pt 7 ps 0.25 lc rgb 'black' title " +
         gnuplot_quote(h.boundary_label);
  if (h.has_marker)
    s += ", \\\n     '-' using 1:2 with points pt 8 ps 2.5 lw 3 lc rgb 'black' title " +
         gnuplot_quote(h.marker.label.empty() ? "optimum" : h.marker.label) + "\n" + num(cx(h.marker.x)) + " " +
         num(cy(h.marker.y)) + "\ne";
  return s + "\nunset cblabel\nset key default\n" + kReset;
}

}  // namespace

std::string gnuplot_quote(const std::string& text) {
  std::string q = "'";
  for (char c : text) {
    if (c == '\n' || c == '\r') c = ' ';
    q += c == '\'' ? std::string("''") : std::string(1, c);
  }
  return q + "'";
}

PlotJob gnuplot_job(const std::vector<ChartPanel>& panels, const std::string& title, bool png) {
  PlotJob job;
  int height = 0;
  for (const auto& p : panels) height += std::holds_alternative<HeatMap>(p) ? 420 : 220;
  height = std::max(height, 320);
  job.terminal = std::string(png ? "pngcairo size 900," : "svg size 900,") + std::to_string(height) +
                 (png ? " noenhanced font 'Helvetica,10'" : " dynamic noenhanced font 'Helvetica,11'");
  std::string s = "set multiplot layout " + std::to_string(std::max<size_t>(1, panels.size())) + ",1 title " +
                  gnuplot_quote(title) + "\nset grid\nset key top left\n";
  for (size_t i = 0; i < panels.size(); ++i) {
    const std::string file = "panel" + std::to_string(i) + ".dat";
    std::string data;
    s += std::holds_alternative<LineChart>(panels[i]) ? line_panel(std::get<LineChart>(panels[i]), file, &data)
                                                      : map_panel(std::get<HeatMap>(panels[i]), file, &data);
    job.data.emplace_back(file, data);
  }
  job.script = s + "unset multiplot\n";
  job.panels = static_cast<int>(std::max<size_t>(1, panels.size()));
  return job;
}

}  // namespace jointdyn::io
