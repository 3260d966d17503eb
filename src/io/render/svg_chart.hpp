// jointdyn/io/render/svg_chart.hpp: inline SVG charts for the HTML report (io/render/html_report.hpp): a line
// chart (linear or log axes, ticks, axis labels with units, legend, reference lines, marked
// segments and points) and a heat map over a log-log box (feasible mask, boundary, optimum).
// Plain data in, an <svg> element out: no script, no external reference, no font files (the
// generic "sans-serif" family), so a page embedding it is self-contained.
#pragma once
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "io/text/xml_text.hpp"  // xml_escape

namespace jointdyn::io {

struct ChartAxis {
  std::string label;  //!< e.g. "time"
  std::string unit;   //!< e.g. "s" (shown as "time [s]"; empty: no brackets)
  bool log = false;   //!< log10 scale (values <= 0 are dropped)
  double lo = std::numeric_limits<double>::quiet_NaN();  //!< NaN: from the data
  double hi = std::numeric_limits<double>::quiet_NaN();
};

struct ChartSeries {
  std::string label;  //!< legend text ("" = not in the legend)
  std::vector<double> x, y;  //!< same length; non-finite points break the line
  std::string color = "#1f77b4";
  double width = 1.5;  //!< stroke width [px]
  bool dashed = false;
};

//! A horizontal (y = value) or vertical (x = value) dashed reference line with a label.
struct ChartRule {
  bool vertical = false;
  double value = 0.0;
  std::string label;
  std::string color = "#777777";
};

//! A marked segment (e.g. a margin drawn from the curve to its reference line) with a label.
struct ChartSegment {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  std::string label;
  std::string color = "#d62728";
};

//! A marked point with a label.
struct ChartPoint {
  double x = 0, y = 0;
  std::string label;
  std::string color = "#d62728";
};

struct LineChart {
  std::string title;
  std::string id;  //!< id attribute of the <svg> (for tests and links)
  ChartAxis x, y;
  std::vector<ChartSeries> series;
  std::vector<ChartRule> rules;
  std::vector<ChartSegment> segments;
  std::vector<ChartPoint> points;
  int width_px = 1000;
  int height_px = 300;
};

//! A value over a log-log grid: xs (nx), ys (ny), values row-major [iy * nx + ix]; cells where
//! mask is 0 are drawn as "excluded" (light grey), as are non-finite values.
struct HeatMap {
  std::string title;
  std::string id;
  ChartAxis x, y;       //!< log: a log-spaced grid (the design maps; the SVG writer draws only these); else linear (gnuplot)
  std::string value_label;  //!< colour bar label, with its unit: "peak:paper [dB]"
  std::vector<double> xs, ys, values;
  std::vector<char> mask;  //!< 1: shown; 0: excluded (e.g. infeasible)
  std::string excluded_label = "infeasible";
  std::vector<std::array<double, 2>> boundary;  //!< (x, y) points drawn as small dots (not log10)
  std::string boundary_label = "feasible boundary";
  bool has_marker = false;
  ChartPoint marker;  //!< e.g. the optimum
  int width_px = 1000;
  int height_px = 520;
};

//! The chart as one <svg> element (viewBox sized width_px x height_px, scales with the page).
std::string svg_line_chart(const LineChart& chart);
std::string svg_heat_map(const HeatMap& map);


//! "Nice" tick positions covering [lo, hi]: linear (1, 2, 5 x 10^k steps, about `target` of them)
//! or, log, the decades (or every k-th decade when there are many).
std::vector<double> chart_ticks(double lo, double hi, bool log, int target = 6);

}  // namespace jointdyn::io
