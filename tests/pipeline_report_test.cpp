// tests/pipeline_report_test.cpp: `jointdyn report`'s page (pipeline::run_report): self-contained
// (no URL, no script, no stylesheet link), tags balanced, the sections there, and its figures
// equal to the fit's JSON (io::fit_json) and to the loop's margins and design.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>

#include "core/error.hpp"
#include "io/writers/fit_writer.hpp"
#include "io/render/svg_chart.hpp"
#include "io/text/text.hpp"
#include "pipeline/report.hpp"

namespace jointdyn {
namespace {

std::string src(const std::string& rel) { return std::string(JOINTDYN_SOURCE_DIR) + "/" + rel; }

//! "" when every element is closed in order (void elements and <x/> excepted), else the first problem.
std::string unbalanced(const std::string& html) {
  static const std::set<std::string> kVoid = {"meta", "br", "hr", "img", "input", "link", "col", "wbr", "source"};
  std::vector<std::string> stack;
  size_t i = 0;
  while ((i = html.find('<', i)) != std::string::npos) {
    if (html.compare(i, 4, "<!--") == 0) {
      i = html.find("-->", i);
      if (i == std::string::npos) return "unterminated comment";
      continue;
    }
    const size_t end = html.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    const std::string tag = html.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty() || tag[0] == '!') continue;  // <!DOCTYPE html>
    const bool closing = tag[0] == '/';
    const size_t b = closing ? 1 : 0;
    size_t e = b;
    while (e < tag.size() && (std::isalnum(static_cast<unsigned char>(tag[e])) || tag[e] == '-')) ++e;
    const std::string name = tag.substr(b, e - b);
    if (name.empty()) return "bad tag <" + tag + ">";
    if (closing) {
      if (stack.empty() || stack.back() != name)
        return "</" + name + "> closes <" + (stack.empty() ? std::string("nothing") : stack.back()) + ">";
      stack.pop_back();
    } else if (tag.back() != '/' && !kVoid.count(name)) {
      stack.push_back(name);
      if (name == "style") {  // CSS is not markup: skip to its end tag
        i = html.find("</style>", i);
        if (i == std::string::npos) return "unterminated <style>";
      }
    }
  }
  return stack.empty() ? "" : "<" + stack.back() + "> never closed";
}

//! data-key -> data-value of every figure on the page.
std::map<std::string, std::string> figures(const std::string& html) {
  std::map<std::string, std::string> f;
  const std::regex re("data-key=\"([^\"]+)\" data-value=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator(); ++it)
    f[(*it)[1]] = (*it)[2];
  return f;
}

double value_of(const std::map<std::string, std::string>& f, const std::string& key) {
  const auto it = f.find(key);
  if (it == f.end()) {
    ADD_FAILURE() << "no figure " << key;
    return std::nan("");
  }
  double v = std::nan("");
  io::parse_double(it->second, &v);
  return v;
}

void expect_self_contained(const std::string& html) {
  for (const char* bad : {"http://", "https://", "<script", "<link ", "@import", "<img", "<iframe", "<object", "<embed"})
    EXPECT_EQ(html.find(bad), std::string::npos) << "the page holds " << bad;
  // url(...) only for in-page references (clip paths): url(#id).
  for (size_t i = html.find("url("); i != std::string::npos; i = html.find("url(", i + 1))
    EXPECT_EQ(html[i + 4], '#') << html.substr(i, 40);
  EXPECT_EQ(unbalanced(html), "");
}

pipeline::ReportRequest joint1_request() {
  pipeline::ReportRequest q;
  q.data = {src("datasets/paper_joint1_step.csv")};
  q.command_line = "jointdyn report --data datasets/paper_joint1_step.csv --out r.html";
  q.date_utc = "2026-01-01 00:00:00 UTC";
  q.version = "jointdyn test";
  return q;
}

TEST(Report, FitPageIsSelfContainedAndMatchesTheFitJson) {
  const pipeline::ReportRun run = pipeline::run_report(joint1_request());
  ASSERT_EQ(run.exit_code(), 0) << run.fit.message;
  ASSERT_TRUE(run.fitted);
  const std::string& html = run.html;
  expect_self_contained(html);
  for (const char* id : {"summary", "verdict-identifiability", "verdict-margins", "verdict-design", "run", "fit",
                         "parameters", "correlation", "bode-fitted", "design-fitted", "constraints-fitted",
                         "design-map-fitted", "bode-magnitude-fitted", "bode-phase-fitted", "fit-0-position"})
    EXPECT_NE(html.find("id=\"" + std::string(id) + "\""), std::string::npos) << id;
  // The verdicts come first: before any section.
  EXPECT_LT(html.find("verdict-identifiability"), html.find("<section"));
  for (const char* what : {"jointdyn report --data datasets/paper_joint1_step.csv", "2026-01-01", "jointdyn test",
                           "@media print", "page-break-before"})
    EXPECT_NE(html.find(what), std::string::npos) << what;

  const auto f = figures(html);
  const io::Json j = io::fit_json(run.fit.voltage, run.context);
  int compared = 0;
  for (const auto& [name, p] : j["parameters"].items()) {
    for (const char* field : {"value", "std", "representative"}) {
      if (!p.contains(field) || !p[field].is_number()) continue;
      EXPECT_EQ(value_of(f, "fit.parameters." + name + "." + field), p[field].get<double>()) << name << "." << field;
      ++compared;
    }
  }
  EXPECT_GE(compared, 6);
  for (const auto& [ch, v] : j["fit_percent"].items())
    EXPECT_EQ(value_of(f, "fit.fit_percent." + ch), v.get<double>()) << ch;
  for (const auto& [a, row] : j["correlation"].items())
    for (const auto& [b, v] : row.items()) {
      const std::string key = "fit.correlation." + a + "." + b;
      if (v.is_number() && f.count(key)) {
        EXPECT_EQ(value_of(f, key), v.get<double>()) << key;
      }
    }
  // Margins and design: the run's own figures (the CLI test checks them against `margins`/`design`).
  const auto& jr = run.joints.at(0);
  EXPECT_EQ(value_of(f, "margins.fitted.gm_db"), jr.margins.margins.gm_dB);
  EXPECT_EQ(value_of(f, "margins.fitted.pm_deg"), jr.margins.margins.pm_deg);
  EXPECT_EQ(value_of(f, "design.fitted.objective.value"), jr.design.summary.objective);
  EXPECT_EQ(value_of(f, "design.fitted.design.B"), jr.design.summary.x.at(0));
}

TEST(Report, ArmConfigGivesMarginsAndDesignPerJointWithHeatMaps) {
  pipeline::ReportRequest q;
  q.config = src("configs/design_arm.yaml");
  q.command_line = "jointdyn report configs/design_arm.yaml --out r.html";
  q.version = "jointdyn test";
  const pipeline::ReportRun run = pipeline::run_report(q);
  EXPECT_FALSE(run.fitted);
  ASSERT_EQ(run.joints.size(), 3u);
  expect_self_contained(run.html);
  EXPECT_EQ(run.html.find("id=\"fit\""), std::string::npos);
  EXPECT_NE(run.html.find("no fit"), std::string::npos);
  for (const auto& j : run.joints) {
    EXPECT_NE(run.html.find("id=\"bode-" + j.name + "\""), std::string::npos) << j.name;
    EXPECT_NE(run.html.find("id=\"design-map-" + j.name + "\""), std::string::npos) << j.name;
    ASSERT_TRUE(j.map.has_value()) << j.name;
    EXPECT_TRUE(j.map->two_variables()) << j.name;  // B and n varied: a heat map
  }
}

TEST(Report, NoDataAndNoConfigIsBadInput) {
  pipeline::ReportRequest q;
  EXPECT_THROW(pipeline::run_report(q), InputError);
}

TEST(SvgChart, TicksEscapingAndBrokenLines) {
  EXPECT_EQ(io::chart_ticks(0.0, 10.0, false, 5), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  EXPECT_EQ(io::chart_ticks(1e-2, 1e3, true), (std::vector<double>{1e-2, 1e-1, 1, 10, 100, 1000}));
  EXPECT_EQ(io::xml_escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
  io::LineChart c;
  c.id = "t";
  c.title = "x < y";
  c.x = {"time", "s"};
  c.y = {"speed", "rad/s"};
  c.series.push_back({"measured", {0, 1, 2, 3, 4}, {0, 1, std::nan(""), 3, 4}, "#000000", 1.0, false});
  const std::string s = io::svg_line_chart(c);
  EXPECT_EQ(unbalanced(s), "");
  EXPECT_NE(s.find("x &lt; y"), std::string::npos);
  EXPECT_NE(s.find("speed [rad/s]"), std::string::npos);
  // The NaN breaks the line: two "M" (move-to) commands.
  const size_t m1 = s.find("d=\"M"), m2 = s.find(" M", m1 + 4);
  EXPECT_NE(m1, std::string::npos);
  EXPECT_NE(m2, std::string::npos);
  io::HeatMap h;
  h.xs = {1, 10, 100};
  h.ys = {1, 10};
  h.values = {1, 2, 3, 4, 5, std::nan("")};
  h.mask = {1, 1, 0, 1, 1, 1};
  EXPECT_EQ(unbalanced(io::svg_heat_map(h)), "");
}

}  // namespace
}  // namespace jointdyn
