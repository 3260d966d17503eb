// tests/cli_report_test.cpp: `jointdyn report` end to end: the page's figures equal what
// `jointdyn fit --format json`, `jointdyn margins FIT.yaml --format json` and
// `jointdyn design --model FIT.yaml --format json` print for the same data; bad input exits 2.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <iterator>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using Json = nlohmann::json;

std::map<std::string, double> page_figures(const std::string& html) {
  std::map<std::string, double> f;
  const std::regex re("data-key=\"([^\"]+)\" data-value=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), re); it != std::sregex_iterator(); ++it)
    f[(*it)[1]] = std::strtod((*it)[2].str().c_str(), nullptr);
  return f;
}

Json parse(const RunResult& r) {
  try {
    return Json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.err;
    return Json::object();
  }
}

void expect_same(const std::map<std::string, double>& f, const std::string& key, const Json& v, double rel = 0.0) {
  ASSERT_TRUE(v.is_number()) << key;
  const auto it = f.find(key);
  ASSERT_NE(it, f.end()) << "no figure " << key;
  const double want = v.get<double>();
  if (rel == 0.0) EXPECT_EQ(it->second, want) << key;
  else EXPECT_NEAR(it->second, want, rel * std::abs(want)) << key;
}

TEST(CliReport, FiguresEqualFitMarginsAndDesignJson) {
  const std::string dir = temp_dir();
  const std::string data = "--data datasets/paper_joint1_step.csv";
  const auto rep = run_jointdyn("report " + data + " --out " + dir + "/r.html -q");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_NE(rep.out.find("wrote " + dir + "/r.html"), std::string::npos) << rep.out;
  const std::string html = slurp(dir + "/r.html");
  ASSERT_FALSE(html.empty());
  const auto f = page_figures(html);

  const auto fit = run_jointdyn("fit " + data + " --format json --out " + dir + "/fit.yaml -q");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const Json fj = parse(fit);
  for (const char* p : {"J", "B", "R", "L", "Kt"}) {
    expect_same(f, std::string("fit.parameters.") + p + ".value", fj["parameters"][p]["value"]);
    expect_same(f, std::string("fit.parameters.") + p + ".std", fj["parameters"][p]["std"]);
  }
  for (const auto& [ch, v] : fj["fit_percent"].items()) expect_same(f, "fit.fit_percent." + ch, v);

  // Through FIT.yaml (round-trip numbers): equal to the last digits.
  const auto m = run_jointdyn("margins " + dir + "/fit.yaml --format json");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const Json mj = parse(m);
  for (const char* k : {"gm_db", "wg_rad_s", "pm_deg", "wp_rad_s", "peak_db"})
    expect_same(f, std::string("margins.fitted.") + k, mj[k], 1e-9);

  const auto d = run_jointdyn("design --model " + dir + "/fit.yaml --format json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const Json dj = parse(d)["joints"][0];
  expect_same(f, "design.fitted.objective.value", dj["objective"]["value"], 1e-6);
  expect_same(f, "design.fitted.design.B", dj["design"]["B"], 1e-5);
  expect_same(f, "design.fitted.margins.gm_db", dj["margins"]["gm_db"], 1e-5);
}

TEST(CliReport, BadInputExitsTwoAndWritesNothing) {
  const std::string dir = temp_dir();
  auto r = run_jointdyn("report --out " + dir + "/r.html");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no data"), std::string::npos) << r.err;
  r = run_jointdyn("report --data datasets/paper_joint1_step.csv");
  EXPECT_EQ(r.exit_code, 2) << "--out is required";
  r = run_jointdyn("report configs/emps.yaml --data datasets/paper_joint1_step.csv --out " + dir + "/r.html");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("voltage-driven"), std::string::npos) << r.err;
  r = run_jointdyn("report --data datasets/paper_joint1_step.csv --vary X=1:2 --out " + dir + "/r.html");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(std::ifstream(dir + "/r.html").good());
}

// A design of a fit that leaves parameters undetermined is flagged in its headline (the position-only
// record fixes only combinations of J, B, R, L, Kt; `fit` says which, and the page says so too).
TEST(CliReport, DesignOfAnUndeterminedFitIsNotRecommendedAsIs) {
  const std::string page = write_temp("report_undetermined.html", "");
  const RunResult fit = run_jointdyn("fit --data datasets/heavy_position_only_prbs.csv --format json -q");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const Json f = parse(fit);
  ASSERT_FALSE(f["undetermined"].empty()) << fit.out.substr(0, 400);
  const RunResult r = run_jointdyn("report --data datasets/heavy_position_only_prbs.csv --quiet --out " + page);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(not to be trusted)"), std::string::npos) << r.out;
  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string names;
  for (const auto& n : f["undetermined"]) names += (names.empty() ? "" : ", ") + n.get<std::string>();
  EXPECT_NE(html.find("The fit leaves " + names + " undetermined"), std::string::npos) << names;
  // A determined fit's design carries no such note.
  const RunResult ok = run_jointdyn("report --data datasets/paper_joint1_step.csv --quiet --out " + page);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out.find("not to be trusted"), std::string::npos) << ok.out;
}

}  // namespace
}  // namespace jointdyn::test
