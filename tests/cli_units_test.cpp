// --units on tables (fit, sweep, bode), JSON unchanged and marked SI; value grids for sweep and
// bode (log:LO:HI:N, lin:LO:HI:N) and their errors.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "cli_util.hpp"

using jointdyn::test::run_jointdyn;
using nlohmann::json;

namespace {
//! The number after `key` on the line that starts with `line_start` (after blanks).
double number_after(const std::string& text, const std::string& line_start, const std::string& key) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const size_t a = line.find_first_not_of(' ');
    if (a == std::string::npos || line.compare(a, line_start.size(), line_start) != 0) continue;
    const size_t k = line.find(key);
    if (k == std::string::npos) continue;
    return std::stod(line.substr(k + key.size()));
  }
  ADD_FAILURE() << "no line '" << line_start << "' with '" << key << "' in\n" << text;
  return NAN;
}
}  // namespace

TEST(CliUnits, FitTableShowsRmsInChosenUnitsJsonStaysSi) {
  const std::string data = "fit --data datasets/paper_joint1_prbs.csv --starts 1";
  const auto j = run_jointdyn(data + " --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const auto js = json::parse(j.out);
  EXPECT_EQ(js["units"], "SI");
  const auto t = run_jointdyn(data + " --units deg,rpm,mA");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const double pos_rms = js["rms"]["position"].get<double>(), cur_rms = js["rms"]["current"].get<double>();
  // Printed with 4 significant digits: the converted value to that precision.
  EXPECT_NEAR(number_after(t.out, "position", "rms "), pos_rms * 180 / M_PI, 1e-3 * pos_rms * 180 / M_PI);
  EXPECT_NEAR(number_after(t.out, "current", "rms "), cur_rms * 1e3, 1e-3 * cur_rms * 1e3);
  EXPECT_NE(t.out.find(" deg noise"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find(" mA"), std::string::npos) << t.out;
  // Default: SI, each figure with its unit.
  const auto si = run_jointdyn(data);
  EXPECT_NE(si.out.find(" rad noise"), std::string::npos) << si.out;
  // JSON does not follow --units.
  const auto ju = run_jointdyn(data + " --format json --units deg,rpm,mA");
  ASSERT_EQ(ju.exit_code, 0) << ju.err;
  EXPECT_EQ(json::parse(ju.out)["rms"], js["rms"]);
}

TEST(CliUnits, UnknownUnitExitsTwoWithTheAcceptedList) {
  for (const char* cmd : {"sweep configs/paper_joint1.yaml --units furlong", "bode configs/paper_joint1.yaml --units kHz",
                          "fit --data datasets/paper_joint1_prbs.csv --units deg,rad"}) {
    const auto r = run_jointdyn(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_NE(r.err.find("--units"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("rpm"), std::string::npos) << r.err;
  }
}

TEST(CliUnits, BodeTableInHzIsRadPerSecondOverTwoPi) {
  const auto si = run_jointdyn("bode configs/paper_joint1.yaml --frequencies log:1:1000:4 --format csv");
  const auto hz = run_jointdyn("bode configs/paper_joint1.yaml --frequencies log:1:1000:4 --units Hz");
  ASSERT_EQ(si.exit_code, 0) << si.err;
  ASSERT_EQ(hz.exit_code, 0) << hz.err;
  EXPECT_NE(hz.out.find("f Hz"), std::string::npos) << hz.out;
  std::istringstream a(si.out), b(hz.out);
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  std::getline(b, lb);  // header and rule
  int rows = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    const double w = std::stod(la.substr(la.find(',') + 1));
    std::istringstream cells(lb);
    std::string joint;
    double f = 0;
    cells >> joint >> f;
    EXPECT_NEAR(f, w / (2 * M_PI), 1e-12 * w) << lb;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  const auto j = json::parse(run_jointdyn("bode configs/paper_joint1.yaml --frequencies 1 --units Hz --format json").out);
  EXPECT_EQ(j["units"], "SI");
  EXPECT_DOUBLE_EQ(j["joints"][0]["points"][0]["w_rad_s"].get<double>(), 1.0);
}

TEST(CliSweepGrid, LogAndLinGridsGiveNRowsWithExactEnds) {
  const auto r = run_jointdyn("sweep configs/paper_joint1.yaml --param B --values log:1e-5:10:1000 --format csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1001);
  EXPECT_NE(r.out.find("\nI,1e-05,"), std::string::npos);
  EXPECT_NE(r.out.find("\nI,10,"), std::string::npos);
  const auto l = json::parse(
      run_jointdyn("sweep configs/paper_joint1.yaml --param B --values lin:0.001:0.01:10 --format json").out);
  ASSERT_EQ(l["rows"].size(), 10u);
  EXPECT_EQ(l["units"], "SI");
  EXPECT_DOUBLE_EQ(l["rows"][1]["B"].get<double>(), 0.002);
  // The same rows as the list: CSV of a list and of a grid agree value by value.
  const auto list = run_jointdyn("sweep configs/paper_joint1.yaml --param B --values 0.001,0.01 --format csv");
  const auto grid = run_jointdyn("sweep configs/paper_joint1.yaml --param B --values lin:0.001:0.01:2 --format csv");
  EXPECT_EQ(list.out, grid.out);
  // Table: units on every column, frequencies in Hz on request.
  const auto t = run_jointdyn("sweep configs/paper_joint1.yaml --units Hz");
  EXPECT_NE(t.out.find("B [N m s/rad]"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("wg Hz"), std::string::npos) << t.out;
}

TEST(CliSweepGrid, BadGridsExitTwoNamingFlagAndValue) {
  for (const char* v : {"log:1e-5:10:1", "log:0:10:5", "lin:10:1:5", "log:1:10", "lin:a:1:3", "log:1:10:2.5"}) {
    const auto r = run_jointdyn(std::string("sweep configs/paper_joint1.yaml --values ") + v);
    EXPECT_EQ(r.exit_code, 2) << v;
    EXPECT_NE(r.err.find("--values"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(v), std::string::npos) << r.err;
  }
  const auto b = run_jointdyn("bode configs/paper_joint1.yaml --frequencies log:-1:10:5");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("--frequencies"), std::string::npos) << b.err;
}
