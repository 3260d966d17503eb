// tests/cli_csv_units_test.cpp: a CSV column's name that says its unit (time_ms, position_deg,
// current_mA) against the unit it is read in: a mapped column named in deg but read in rad is
// refused (it fitted J 3e-7 for 1e-3); several unknown columns named in units are all listed with
// one data: line that fits the record; a header without voltage is offered both routes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using nlohmann::json;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// datasets/paper_joint1_step.csv in ms, deg and mA under the given header.
std::string step_in_ms_deg_ma(const std::string& header) {
  std::ifstream in(source_dir() + "/datasets/paper_joint1_step.csv");
  std::string line, csv = header + "\n";
  std::getline(in, line);
  EXPECT_EQ(line, "time_s,voltage_V,position_rad,current_A");
  const double deg_per_rad = 180.0 / std::acos(-1.0);
  while (std::getline(in, line)) {
    double t = 0, v = 0, q = 0, i = 0;
    EXPECT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &v, &q, &i), 4) << line;
    csv += num(t * 1000.0) + "," + num(v) + "," + num(q * deg_per_rad) + "," + num(i * 1000.0) + "\n";
  }
  return write_temp("step_ms_deg_mA.csv", csv);
}

void expect_paper_joint1(const RunResult& fit, const std::string& what) {
  ASSERT_EQ(fit.exit_code, 0) << what << "\n" << fit.err;
  const json p = json::parse(fit.out)["parameters"];
  EXPECT_NEAR(p["J"]["value"].get<double>(), 0.001, 1e-5) << what;  // truth: datasets/README.md
  EXPECT_NEAR(p["R"]["value"].get<double>(), 2.5, 0.025) << what;
}

// position: position_deg mapped without units.position was read as rad and fitted silently wrong:
// now refused at the mapping's config line, with the data: line that declares deg; that line fits.
TEST(CliCsvColumnUnits, MappedColumnNamedInAnotherUnitIsRefused) {
  const std::string rec = step_in_ms_deg_ma("time_ms,voltage_V,position_deg,current_mA");
  const std::string cfg = write_temp("forgot_deg.yaml",
                                     "data:\n  columns: {time: time_ms, position: position_deg, current: current_mA}\n"
                                     "  units: {time: ms, current: mA}\n");
  const RunResult bad = run_jointdyn("fit '" + cfg + "' --data '" + rec + "' --format json");
  EXPECT_EQ(bad.exit_code, 2) << bad.out;
  EXPECT_NE(bad.err.find("forgot_deg.yaml:2"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("column 'position_deg' (data.columns.position) is named in deg but read in rad"),
            std::string::npos)
      << bad.err;
  EXPECT_NE(bad.err.find("step_ms_deg_mA.csv:1"), std::string::npos) << bad.err;
  const std::string fix =
      "data: {columns: {time: time_ms, position: position_deg, current: current_mA}, units: {time: ms, position: deg, "
      "current: mA}}";
  ASSERT_NE(bad.err.find("`" + fix + "`"), std::string::npos) << bad.err;
  expect_paper_joint1(run_jointdyn("fit '" + write_temp("fixed.yaml", fix + "\n") + "' --data '" + rec + "' --format json"),
                      fix);
  // A declared unit that contradicts the name is refused too; a name without a unit is read as declared.
  const RunResult contra = run_jointdyn(
      "fit '" + write_temp("contra.yaml", "data: {columns: {time: time_ms, position: position_deg, current: current_mA}, "
                                          "units: {time: s, position: deg, current: mA}}\n") +
      "' --data '" + rec + "'");
  EXPECT_EQ(contra.exit_code, 2);
  EXPECT_NE(contra.err.find("column 'time_ms' (data.columns.time) is named in ms but read in s (data.units.time)"),
            std::string::npos)
      << contra.err;
  const std::string plain = step_in_ms_deg_ma("t,voltage_V,theta,current_mA");
  expect_paper_joint1(
      run_jointdyn("fit '" + write_temp("plain.yaml", "data: {columns: {time: t, position: theta, current: current_mA}, "
                                                      "units: {time: ms, position: deg, current: mA}}\n") +
                   "' --data '" + plain + "' --format json"),
      "no suffix");
}

// Three unknown columns named in units: all three in one message and one data: line (pasting the
// first of three single-column lines and then a second gave a duplicate key); that line fits.
TEST(CliCsvColumnUnits, EveryUnknownColumnInOneDataLine) {
  const std::string rec = step_in_ms_deg_ma("time_ms,voltage_V,position_deg,current_mA");
  const RunResult bare = run_jointdyn("fit --data '" + rec + "'");
  EXPECT_EQ(bare.exit_code, 2);
  for (const char* c : {"'time_ms' (time in ms)", "'position_deg' (position in deg)", "'current_mA' (current in mA)"})
    EXPECT_NE(bare.err.find(c), std::string::npos) << c << "\n" << bare.err;
  EXPECT_EQ(bare.err.find("did you mean"), std::string::npos) << bare.err;
  const size_t at = bare.err.find("`data: {");
  ASSERT_NE(at, std::string::npos) << bare.err;
  ASSERT_EQ(bare.err.find("`data: {", at + 1), std::string::npos) << "one line to paste:\n" << bare.err;
  const std::string line = bare.err.substr(at + 1, bare.err.find('`', at + 1) - at - 1);
  expect_paper_joint1(run_jointdyn("fit '" + write_temp("merged.yaml", line + "\n") + "' --data '" + rec + "' --format json"),
                      line);
}

// `t,u,y` (u the voltage, as /work/shared/data/real/undcmotor) has no voltage column by name: the
// message offers the data: mapping (configs/undcmotor_prbs.yaml) and the experiment: route.
TEST(CliCsvColumnUnits, NoVoltageHeaderOffersMappingAndExperiment) {
  ASSERT_NE(slurp(source_dir() + "/configs/undcmotor_prbs.yaml").find("columns: {time: t, voltage: u, velocity: y}"),
            std::string::npos);
  const RunResult r = run_jointdyn("fit '" + write_temp("tuy.csv", "t,u,y\n0,0,0\n0.1,1,1\n0.2,1,2\n") + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown column 't'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("`data: {columns: {time: t, voltage: u, velocity: y}}` as configs/undcmotor_prbs.yaml does"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("needs an `experiment:` config, see configs/emps.yaml"), std::string::npos) << r.err;
  // No unknown column to map: only the experiment route.
  const RunResult q = run_jointdyn("fit '" + write_temp("q.csv", "time_s,position_rad\n0,0\n1,1\n2,2\n") + "'");
  EXPECT_EQ(q.exit_code, 2);
  EXPECT_EQ(q.err.find("undcmotor"), std::string::npos) << q.err;
  EXPECT_NE(q.err.find("configs/emps.yaml"), std::string::npos) << q.err;
}

// The channel part of a name is read in any case ("Current_mA" is a current in mA, not a typo of
// current_A to rename), and the SI unit in another case ("current_a") is a typo of the SI name.
TEST(CliCsvColumnUnits, TheChannelInAnyCaseAndTheSiUnitInAnotherCase) {
  const std::string mixed = step_in_ms_deg_ma("time_s,voltage_V,position_rad,Current_mA");
  const RunResult m = run_jointdyn("fit --data '" + mixed + "' --format json");
  EXPECT_EQ(m.exit_code, 2) << m.out;
  EXPECT_NE(m.err.find("current: mA"), std::string::npos) << "declare the unit:\n" << m.err;
  EXPECT_EQ(m.err.find("did you mean 'current_A'"), std::string::npos) << "not a rename:\n" << m.err;
  const std::string lower_a = write_temp("lower_a.csv", "time_s,voltage_V,position_rad,current_a\n0,1,0,0\n0.001,1,0,0.1\n");
  const RunResult l = run_jointdyn("fit --data '" + lower_a + "' --format json");
  EXPECT_EQ(l.exit_code, 2) << l.out;
  EXPECT_NE(l.err.find("did you mean 'current_A'"), std::string::npos) << l.err;
  EXPECT_EQ(l.err.find("A as A"), std::string::npos) << l.err;
}

}  // namespace
}  // namespace jointdyn::test
