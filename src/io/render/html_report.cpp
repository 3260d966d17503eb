// jointdyn/io/render/html_report.cpp
#include "io/render/html_report.hpp"

#include "io/writers/output.hpp"
#include "io/text/text.hpp"

namespace jointdyn::io {
namespace {

// System fonts only (no font file, no @import): the page renders the same offline.
const char* kStyle = R"CSS(
:root { --good: #1a7f37; --warn: #9a6700; --bad: #cf222e; --ink: #1f2328; --muted: #59636e; --line: #d0d7de; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", "Liberation Sans", Arial, Helvetica, sans-serif; color: var(--ink);
       margin: 0 auto; max-width: 1120px; padding: 20px 28px 40px; font-size: 14px; line-height: 1.4; background: #fff; }
h1 { font-size: 24px; margin: 0 0 2px; }
h2 { font-size: 18px; margin: 28px 0 8px; border-bottom: 2px solid var(--line); padding-bottom: 3px; }
h3 { font-size: 15px; margin: 16px 0 6px; }
.subtitle { color: var(--muted); margin: 0 0 14px; font-size: 15px; }
.verdicts { display: flex; gap: 14px; margin: 10px 0 14px; }
.verdict { flex: 1 1 0; border: 1px solid var(--line); border-left: 8px solid var(--good); border-radius: 6px;
           padding: 10px 14px; background: #f6f8fa; }
.verdict.warn { border-left-color: var(--warn); } .verdict.bad { border-left-color: var(--bad); }
.verdict .q { font-size: 12px; text-transform: uppercase; letter-spacing: .05em; color: var(--muted); }
.verdict .a { font-size: 22px; font-weight: bold; margin: 2px 0 4px; }
.verdict.good .a { color: var(--good); } .verdict.warn .a { color: var(--warn); } .verdict.bad .a { color: var(--bad); }
.verdict .d { font-size: 13px; margin: 0 0 6px; }
.verdict table { border-collapse: collapse; font-size: 13px; }
.verdict td { padding: 1px 8px 1px 0; border: none; }
.verdict td.k { color: var(--muted); }
dl.run { display: grid; grid-template-columns: max-content 1fr; gap: 2px 14px; font-size: 12.5px; color: var(--muted);
         margin: 8px 0 0; padding: 8px 12px; border: 1px solid var(--line); border-radius: 6px; }
dl.run dt { font-weight: bold; } dl.run dd { margin: 0; font-family: "DejaVu Sans Mono", monospace; word-break: break-all; }
table.data { border-collapse: collapse; margin: 6px 0 10px; font-size: 13px; }
table.data caption { text-align: left; color: var(--muted); padding-bottom: 3px; }
table.data th, table.data td { border: 1px solid var(--line); padding: 3px 9px; text-align: right; }
table.data th { background: #f6f8fa; }
table.data td:first-child, table.data th:first-child { text-align: left; }
td.good { color: var(--good); font-weight: bold; } td.bad { color: var(--bad); font-weight: bold; }
td.warn { color: var(--warn); font-weight: bold; }
.warnbox { border: 1px solid #d4a72c; background: #fff8c5; border-radius: 6px; padding: 4px 14px 8px; }
.warnbox h2 { border-bottom-color: #d4a72c; margin-top: 8px; }
svg.chart { display: block; max-width: 100%; height: auto; margin: 4px 0 10px; font-size: 12px; }
svg.chart text { fill: var(--ink); font-family: "DejaVu Sans", Arial, sans-serif; }
svg.chart text.title { font-size: 14px; font-weight: bold; }
svg.chart text.axis { font-size: 12.5px; } svg.chart text.note { font-size: 11px; fill: var(--muted); }
svg.chart text.mark { font-size: 12.5px; font-weight: bold; }
svg.chart text.halo { paint-order: stroke; stroke: #ffffff; stroke-width: 3px; }
svg.chart line.grid { stroke: #e5e7ea; stroke-width: 1; }
footer { margin-top: 30px; color: var(--muted); font-size: 12px; border-top: 1px solid var(--line); padding-top: 6px; }
@page { size: A4; margin: 14mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 10.5pt; }
  .verdict { background: #fff; }
  section { break-inside: avoid-page; page-break-inside: avoid; }
  section.newpage { break-before: page; page-break-before: always; }
  svg.chart, table.data { break-inside: avoid; page-break-inside: avoid; }
  h2 { break-after: avoid; page-break-after: avoid; }
}
)CSS";

std::string e(const std::string& t) { return xml_escape(t); }

std::string figure_html(const ReportFigure& f) {
  std::string s = "<span class=\"fig\"";
  if (!f.key.empty()) s += " data-key=\"" + e(f.key) + "\" data-value=\"" + e(format_double(f.value)) + "\"";
  return s + ">" + e(figure_text(f)) + "</span>";
}

std::string cell_html(const ReportCell& c, const char* tag) {
  std::string s = std::string("<") + tag;
  if (!c.css_class.empty()) s += " class=\"" + e(c.css_class) + "\"";
  if (!c.background.empty()) s += " style=\"background:" + e(c.background) + "\"";
  s += ">" + (c.is_figure ? figure_html(c.figure) : e(c.text)) + "</" + tag + ">";
  return s;
}

std::string table_html(const ReportTable& t) {
  std::string s = "<table class=\"data\"" + (t.id.empty() ? std::string() : " id=\"" + e(t.id) + "\"") + ">\n";
  if (!t.caption.empty()) s += "<caption>" + e(t.caption) + "</caption>\n";
  s += "<thead><tr>";
  for (const auto& h : t.header) s += "<th>" + e(h) + "</th>";
  s += "</tr></thead>\n<tbody>\n";
  for (const auto& r : t.rows) {
    s += "<tr>";
    for (size_t k = 0; k < r.size(); ++k) s += cell_html(r[k], k == 0 ? "th" : "td");
    s += "</tr>\n";
  }
  return s + "</tbody></table>\n";
}

std::string verdict_html(const ReportVerdict& v) {
  const char* tone = v.tone == ReportVerdict::Tone::Good ? "good" : v.tone == ReportVerdict::Tone::Warn ? "warn" : "bad";
  std::string s = "<div class=\"verdict " + std::string(tone) + "\" id=\"verdict-" + e(v.id) + "\">\n";
  s += "<div class=\"q\">" + e(v.title) + "</div>\n<div class=\"a\">" + e(v.answer) + "</div>\n";
  if (!v.detail.empty()) s += "<p class=\"d\">" + e(v.detail) + "</p>\n";
  if (!v.figures.empty()) {
    s += "<table>";
    for (size_t k = 0; k < v.figures.size(); ++k)
      s += "<tr><td class=\"k\">" + e(k < v.figure_labels.size() ? v.figure_labels[k] : v.figures[k].key) + "</td><td>" +
           figure_html(v.figures[k]) + "</td></tr>";
    s += "</table>\n";
  }
  return s + "</div>\n";
}

std::string section_html(const ReportSection& sec) {
  std::string cls = sec.page_break_before ? "newpage" : "";
  if (sec.warning) cls += cls.empty() ? "warnbox" : " warnbox";
  std::string s = "<section id=\"" + e(sec.id) + "\"" + (cls.empty() ? "" : " class=\"" + cls + "\"") + ">\n";
  s += "<h2>" + e(sec.heading) + "</h2>\n";
  for (const auto& p : sec.paragraphs) s += "<p>" + e(p) + "</p>\n";
  for (const auto& t : sec.tables) s += table_html(t);
  for (const auto& c : sec.charts) s += svg_line_chart(c);
  for (const auto& m : sec.maps) s += svg_heat_map(m);
  return s + "</section>\n";
}

}  // namespace

std::string figure_text(const ReportFigure& f) {
  const std::string v = format_number(f.value, f.digits);
  if (v == "-" || f.unit.empty()) return v;
  return v + " " + f.unit;
}

std::string html_report(const HtmlReport& r) {
  std::string s = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  s += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  s += "<meta name=\"generator\" content=\"jointdyn report\">\n";
  s += "<title>" + e(r.title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  s += "<header id=\"summary\">\n<h1>" + e(r.title) + "</h1>\n";
  if (!r.subtitle.empty()) s += "<p class=\"subtitle\">" + e(r.subtitle) + "</p>\n";
  if (!r.verdicts.empty()) {
    s += "<div class=\"verdicts\">\n";
    for (const auto& v : r.verdicts) s += verdict_html(v);
    s += "</div>\n";
  }
  if (!r.run_info.empty()) {
    s += "<dl class=\"run\" id=\"run\">\n";
    for (const auto& [k, v] : r.run_info) s += "<dt>" + e(k) + "</dt><dd>" + e(v) + "</dd>\n";
    s += "</dl>\n";
  }
  s += "</header>\n<main>\n";
  for (const auto& sec : r.sections) s += section_html(sec);
  s += "</main>\n";
  if (!r.footer.empty()) s += "<footer>" + e(r.footer) + "</footer>\n";
  return s + "</body>\n</html>\n";
}

}  // namespace jointdyn::io
