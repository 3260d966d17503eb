// jointdyn/io/render/gnuplot_chart.hpp: the gnuplot renderer of the chart data io/render/svg_chart.hpp's SVG writer
// draws (line charts and heat maps). A figure is built once as data (pipeline/figures.hpp) and drawn by
// either renderer: the report inlines the SVG writer's <svg>, the --plot flags run gnuplot on this
// script (io/render/plot.hpp). This is the only file that writes gnuplot commands.
#pragma once
#include <string>
#include <variant>
#include <vector>

#include "io/render/plot.hpp"
#include "io/render/svg_chart.hpp"

namespace jointdyn::io {

//! One panel of a figure: a line chart or a heat map.
using ChartPanel = std::variant<LineChart, HeatMap>;

//! The panels stacked top to bottom in one picture (gnuplot's multiplot), each panel's data in its own
//! file beside the script (panel<K>.dat; gnuplot `index` blocks per series). Non-finite values break a
//! line. A heat map on log axes is drawn in log10 coordinates, on linear ones as given. png: a
//! pngcairo terminal instead of SVG. The canvas grows with the panels (220 px per line chart of the
//! SVG writer's default height, 420 px per heat map).
PlotJob gnuplot_job(const std::vector<ChartPanel>& panels, const std::string& title, bool png = false);

//! A text as a gnuplot single-quoted string ('' for a quote; no other escape exists there).
std::string gnuplot_quote(const std::string& text);

}  // namespace jointdyn::io
