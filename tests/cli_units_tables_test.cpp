// --units on the margins, design and validate tables and on fit --plot's axes: the printed figure
// is the SI value converted, to the printed digits; JSON stays SI. And sweep's fast path (no
// closed-loop figures for CSV/table) prints exactly what the full analysis gives.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "plot_util.hpp"

using jointdyn::test::run_jointdyn;
using jointdyn::test::temp_dir;
using nlohmann::json;

namespace {
//! The number right after the first `key` in `text` (e.g. key "wp = ").
double after(const std::string& text, const std::string& key) {
  const size_t k = text.find(key);
  if (k == std::string::npos) {
    ADD_FAILURE() << "no '" << key << "' in\n" << text;
    return NAN;
  }
  return std::stod(text.substr(k + key.size()));
}
//! The word right after the number that follows `key`: its unit.
std::string unit_after(const std::string& text, const std::string& key) {
  std::istringstream in(text.substr(text.find(key) + key.size()));
  std::string number, unit;
  in >> number >> unit;
  while (!unit.empty() && (unit.back() == ',' || unit.back() == ')')) unit.pop_back();
  return unit;
}
// Printed with `sig` significant digits: equal to that precision (half a unit in the last place).
void expect_printed(double printed, double exact, int sig, const std::string& what) {
  EXPECT_NEAR(printed, exact, 0.5001 * std::pow(10.0, std::floor(std::log10(std::abs(exact))) - sig + 1)) << what;
}
const double kTwoPi = 2.0 * M_PI;
}  // namespace

TEST(CliUnitsTables, MarginsTableInHzIsWOverTwoPiJsonStaysSi) {
  const auto j = run_jointdyn("margins configs/paper_joint1.yaml --format json --units Hz");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto js = json::parse(j.out);
  EXPECT_EQ(js["units"], "SI");
  const double wp = js["wp_rad_s"].get<double>(), wg = js["wg_rad_s"].get<double>();
  const double bw = js["closed_loop"]["bandwidth_rad_s"].get<double>();
  EXPECT_EQ(js["wp_rad_s"], json::parse(run_jointdyn("margins configs/paper_joint1.yaml --format json").out)["wp_rad_s"]);
  const auto hz = run_jointdyn("margins configs/paper_joint1.yaml --units Hz");
  ASSERT_EQ(hz.exit_code, 0) << hz.err;
  expect_printed(after(hz.out, "wp = "), wp / kTwoPi, 5, hz.out);
  expect_printed(after(hz.out, "wg = "), wg / kTwoPi, 5, hz.out);
  expect_printed(after(hz.out, "bandwidth "), bw / kTwoPi, 4, hz.out);
  EXPECT_EQ(unit_after(hz.out, "wp = "), "Hz");
  EXPECT_EQ(unit_after(hz.out, "bandwidth "), "Hz");
  const auto si = run_jointdyn("margins configs/paper_joint1.yaml");
  expect_printed(after(si.out, "wp = "), wp, 5, si.out);
  EXPECT_EQ(unit_after(si.out, "wp = "), "rad/s");
  EXPECT_EQ(unit_after(si.out, "resonant peak "), "dB");
  EXPECT_EQ(run_jointdyn("margins configs/paper_joint1.yaml --units rpm,furlong").exit_code, 2);
}

TEST(CliUnitsTables, DesignTableInHzJsonStaysSi) {
  const std::string cmd = "design configs/paper_joint1.yaml --objective crossover --global none";
  const auto j = run_jointdyn(cmd + " --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto js = json::parse(j.out);
  EXPECT_EQ(js["units"], "SI");
  const double obj = js["joints"][0]["objective"]["value"].get<double>();
  EXPECT_EQ(js["joints"][0]["objective"]["unit"], "rad/s");
  const auto hz = run_jointdyn(cmd + " --units Hz");
  ASSERT_EQ(hz.exit_code, 0) << hz.err;
  expect_printed(after(hz.out, "maximise crossover = "), obj / kTwoPi, 6, hz.out);
  EXPECT_EQ(unit_after(hz.out, "maximise crossover = "), "Hz");
  EXPECT_EQ(unit_after(hz.out, "wp = "), "Hz");
  // The crossover is the gain crossover: wp in the margins line is the objective.
  expect_printed(after(hz.out, "wp = "), obj / kTwoPi, 6, hz.out);
  // Every constraint row names its unit.
  EXPECT_NE(hz.out.find("gm_min_dB"), std::string::npos) << hz.out;
  std::istringstream in(hz.out);
  std::string line;
  int rows = 0;
  while (std::getline(in, line))
    if (line.rfind("    gm_min_dB", 0) == 0 || line.rfind("    pm_min_deg", 0) == 0) {  // the table's rows
      EXPECT_TRUE(line.find(" dB ") != std::string::npos || line.find(" deg ") != std::string::npos) << line;
      ++rows;
    }
  EXPECT_EQ(rows, 2) << hz.out;
  // The active-constraint note names the unit of the value it quotes.
  EXPECT_NE(hz.out.find("pm_min_deg (45 deg)"), std::string::npos) << hz.out;
}

TEST(CliUnitsTables, ValidateRmsErrorInDegAndMaIsTheSensorNoise) {
  // The model validated on its own simulation: the rms error is the sensor's, q / sqrt(12) for an
  // encoder of step q (rounding; the record starts at 0, a whole count), sigma for white noise.
  const std::string d = temp_dir();
  const auto sim = run_jointdyn("simulate configs/paper_joint1.yaml --input prbs --duration 2 --quantize 1024 "
                                "--noise-current 5e-3 --seed 4 --out " + d + "/rec.csv");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const std::string v = "validate configs/paper_joint1.yaml --data " + d + "/rec.csv";
  const auto j = run_jointdyn(v + " --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto ch = json::parse(j.out)["records"][0]["channels"];
  const double pos = ch["position"]["rms_error"].get<double>(), cur = ch["current"]["rms_error"].get<double>();
  const double q = 2 * M_PI / 1024;
  EXPECT_NEAR(pos, q / std::sqrt(12.0), 0.05 * q / std::sqrt(12.0));  // 20 001 samples
  EXPECT_NEAR(cur, 5e-3, 0.05 * 5e-3);
  EXPECT_EQ(ch["position"]["unit"], "rad");
  const auto t = run_jointdyn(v + " --units deg,mA");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  std::istringstream in(t.out);
  std::string line;
  int seen = 0;
  while (std::getline(in, line)) {
    std::istringstream cells(line);
    std::string rec, channel, unit;
    double fit = 0, rel = 0, rms = 0;
    if (!(cells >> rec >> channel >> fit >> rel >> rms >> unit)) continue;
    if (channel == "position") {
      expect_printed(rms, pos * 180.0 / M_PI, 4, line);
      EXPECT_EQ(unit, "deg");
      ++seen;
    }
    if (channel == "current") {
      expect_printed(rms, cur * 1e3, 4, line);
      EXPECT_EQ(unit, "mA");
      ++seen;
    }
  }
  EXPECT_EQ(seen, 2) << t.out;
  EXPECT_EQ(run_jointdyn(v + " --units parsec").exit_code, 2);
}

TEST(CliUnitsTables, FitPlotAxesAndDataInTheChosenUnits) {
  // A stand-in gnuplot that keeps the script and the first panel's data (position: the measured
  // trace is its first index block, ended by a blank line).
  const std::string rec = temp_dir(), prog = temp_dir() + "/fake-gnuplot";
  std::ofstream(prog) << "#!/bin/sh\ncp \"$1\" '" << rec << "/script'\ncp panel0.dat '" << rec << "/'\n"
                      << "out=$(sed -n \"s/^set output '\\(.*\\)'\\$/\\1/p\" \"$1\" | head -n 1)\n"
                      << "printf '<svg xmlns=\"http://www.w3.org/2000/svg\">fake</svg>\\n' > \"$out\"\n";
  ::chmod(prog.c_str(), 0755);
  const std::string fit = "fit --data datasets/paper_joint1_step.csv --quiet --plot " + temp_dir() + "/F.svg";
  std::vector<std::string> rad, deg;
  for (const char* units : {"", " --units deg,mA,ms"}) {
    jointdyn::test::ScopedEnv gp("JOINTDYN_GNUPLOT", prog);
    const auto r = run_jointdyn(fit + units);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::istringstream in(jointdyn::test::slurp(rec + "/panel0.dat"));
    (*units ? deg : rad).clear();
    for (std::string line; std::getline(in, line) && !line.empty();) (*units ? deg : rad).push_back(line);
  }
  const std::string script = jointdyn::test::slurp(rec + "/script");
  EXPECT_NE(script.find("position [deg]"), std::string::npos) << script;
  EXPECT_NE(script.find("residual [mA]"), std::string::npos) << script;
  EXPECT_EQ(script.find("[rad]"), std::string::npos) << script;
  EXPECT_NE(script.find("time [ms]"), std::string::npos) << script;
  // The plotted data: time times 1000, measured, fitted and residual times 180/pi.
  ASSERT_EQ(rad.size(), deg.size());
  ASSERT_GT(rad.size(), 100u);
  for (size_t i = 0; i < rad.size(); i += rad.size() / 7) {
    std::istringstream a(rad[i]), b(deg[i]);
    double ta, tb, ya, yb;
    a >> ta >> ya;
    b >> tb >> yb;
    EXPECT_NEAR(tb, 1e3 * ta, 1e-9 * std::abs(1e3 * ta) + 1e-12);
    EXPECT_NEAR(yb, ya * 180.0 / M_PI, 1e-5 * std::abs(ya * 180.0 / M_PI) + 1e-12) << rad[i] << " | " << deg[i];
  }
}

TEST(CliSweepFastPath, CsvAndTableEqualTheFullAnalysisToEveryPrintedDigit) {
  // CSV/table skip the closed-loop figures; JSON (and margins) run the full analysis.
  const std::string list = "1e-05,0.0003,0.0102,0.5,10";
  const size_t n = 5;
  const std::string base = "sweep configs/paper_joint1.yaml --param B --values " + list;
  const auto csv = run_jointdyn(base + " --format csv");
  const auto js = run_jointdyn(base + " --format json");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  ASSERT_EQ(js.exit_code, 0) << js.err;
  const auto rows = json::parse(js.out)["rows"];
  ASSERT_EQ(rows.size(), n);
  std::istringstream in(csv.out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "joint,B_Nms_per_rad,gm,gm_db,pm_deg,peak_db,wg_rad_s,wp_rad_s,stable,paper_rule,engineering");
  auto num = [](const json& v) { return v.is_null() ? NAN : v.get<double>(); };
  for (size_t i = 0; i < n; ++i) {
    ASSERT_TRUE(std::getline(in, line));
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    ASSERT_EQ(c.size(), 11u) << line;
    const auto& r = rows[i];
    const auto m = json::parse(run_jointdyn("margins configs/paper_joint1.yaml --format json --set B=" + c[1]).out);
    // The shortest round-trip text of the same double: equal strings <=> equal bits.
    const std::vector<std::pair<const char*, size_t>> keys{{"gm", 2}, {"gm_db", 3}, {"pm_deg", 4}, {"peak_db", 5},
                                                           {"wg_rad_s", 6}, {"wp_rad_s", 7}};
    for (const auto& [key, col] : keys) {
      const double x = std::stod(c[col]);
      for (const json* full : {&r, &m}) {
        const double y = num((*full)[key]);
        if (std::isnan(y)) EXPECT_TRUE(std::isnan(x) || std::isinf(x)) << key << " " << line;
        else EXPECT_EQ(x, y) << key << " at B = " << c[1];
      }
    }
    EXPECT_EQ(c[8], r["stable"].get<bool>() ? "true" : "false") << line;
    EXPECT_EQ(c[8], m["stable"].get<bool>() ? "true" : "false") << line;
    EXPECT_EQ(c[9], r["paper_rule"].get<bool>() ? "true" : "false") << line;
    EXPECT_EQ(c[10], m["verdict"]["engineering"].get<bool>() ? "true" : "false") << line;
  }
}
