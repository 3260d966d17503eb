// jointdyn/io/render/html_report.hpp: the one-page HTML report of `jointdyn report` (pipeline/report.hpp
// fills it). Plain data in, one self-contained page out: inline CSS and SVG (io/render/svg_chart.hpp), no
// script, no external reference (no URL, font, stylesheet or image), print rules (@media print,
// page breaks between sections). A figure a test or a reader may check carries its exact value:
// <span class="fig" data-key="fit.parameters.J.value" data-value="0.0010003">1.000e-03</span>,
// data-value in round-trip precision (format_double), the text in 4 significant digits.
#pragma once
#include <string>
#include <vector>

#include "io/render/svg_chart.hpp"

namespace jointdyn::io {

//! A number as shown: its data-key, the value, its unit.
struct ReportFigure {
  std::string key;    //!< e.g. "fit.parameters.J.value" (JSON path of the same number, see README)
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string unit;   //!< SI unit or ""
  int digits = 4;     //!< significant digits shown
};

//! One of the three verdicts at the top of the page.
struct ReportVerdict {
  std::string id;        //!< "identifiability", "margins", "design"
  std::string title;     //!< "Identifiable?"
  std::string answer;    //!< "yes", "no", "met", "NOT met", "B = ..."
  enum class Tone { Good, Warn, Bad } tone = Tone::Good;
  std::string detail;    //!< one sentence
  std::vector<ReportFigure> figures;  //!< the key numbers under it
  std::vector<std::string> figure_labels;  //!< same length as figures
};

//! A table cell: text, or a figure (a number with its exact value).
struct ReportCell {
  std::string text;
  bool is_figure = false;
  ReportFigure figure;
  std::string css_class;       //!< e.g. "good", "bad"
  std::string background;      //!< CSS colour, e.g. for the correlation matrix ("" = none)
};
inline ReportCell text_cell(std::string t, std::string css = "") { return {std::move(t), false, {}, std::move(css), ""}; }
inline ReportCell figure_cell(ReportFigure f, std::string css = "") { return {"", true, std::move(f), std::move(css), ""}; }

struct ReportTable {
  std::string id;
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<ReportCell>> rows;
};

//! A section of the page: a heading, paragraphs, tables, charts and heat maps, in that order.
struct ReportSection {
  std::string id;       //!< element id: "fit", "parameters", "correlation", "warnings", "bode", "design", ...
  std::string heading;
  std::vector<std::string> paragraphs;  //!< plain text (escaped)
  std::vector<ReportTable> tables;
  std::vector<LineChart> charts;
  std::vector<HeatMap> maps;
  bool page_break_before = false;  //!< start a new printed page
  bool warning = false;            //!< styled as a warning box
};

struct HtmlReport {
  std::string title;     //!< <title> and <h1>
  std::string subtitle;  //!< one line under it
  //! "What was run": (label, text) pairs: command, data files, date, version, method.
  std::vector<std::pair<std::string, std::string>> run_info;
  std::vector<ReportVerdict> verdicts;
  std::vector<ReportSection> sections;
  std::string footer;
};

//! The whole page (<!DOCTYPE html> ... </html>).
std::string html_report(const HtmlReport& report);

//! A number with `digits` significant digits and its unit ("1.234e-03 kg m^2", "inf dB", "-").
std::string figure_text(const ReportFigure& f);

}  // namespace jointdyn::io
