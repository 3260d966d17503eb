// tests/cli_simulate_test.cpp: `jointdyn simulate` writes a measurement CSV and a truth file
// that reproduce closed-form values.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

std::vector<std::vector<double>> rows_of(const std::string& csv, std::string* header) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> r;
    std::istringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  return rows;
}

TEST(CliSimulate, StepReachesTheClosedFormSteadyState) {
  const std::string dir = temp_dir();
  const RunResult r = run_jointdyn("simulate configs/paper_joint1.yaml --input step --amplitude 12 --duration 3 --dt 1e-3 "
                                   "--channels position,velocity,current --out " + dir + "/s.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  const auto rows = rows_of(slurp(dir + "/s.csv"), &header);
  EXPECT_EQ(header, "time_s,voltage_V,position_rad,velocity_rad_s,current_A");
  ASSERT_EQ(rows.size(), 3001u);
  // omega_ss = Kt V / (R B + Kt Ke) = 0.1 * 12 / (0.0025 + 0.01) = 96 rad/s; i_ss = B omega / Kt = 0.96 A
  EXPECT_NEAR(rows.back()[3], 96.0, 1e-3);
  EXPECT_NEAR(rows.back()[4], 0.96, 1e-5);
  EXPECT_EQ(rows.front()[2], 0.0);  // at rest at t = 0
  const std::string truth = slurp(dir + "/s.truth.yaml");
  EXPECT_NE(truth.find("resistance_ohm: 2.5"), std::string::npos) << truth;
  // The truth file is a model config.
  EXPECT_EQ(run_jointdyn("margins " + dir + "/s.truth.yaml").exit_code, 0);
}

TEST(CliSimulate, NoiseIsSeededAndQuantisationRoundsToCounts) {
  const std::string dir = temp_dir();
  const std::string base = "simulate configs/paper_joint1.yaml --input prbs --duration 0.2 --dt 1e-3 --quantize 1000 "
                           "--noise-current 0.01 ";
  ASSERT_EQ(run_jointdyn(base + "--seed 5 --out " + dir + "/a.csv").exit_code, 0);
  ASSERT_EQ(run_jointdyn(base + "--seed 5 --out " + dir + "/b.csv").exit_code, 0);
  ASSERT_EQ(run_jointdyn(base + "--seed 6 --out " + dir + "/c.csv").exit_code, 0);
  EXPECT_EQ(slurp(dir + "/a.csv"), slurp(dir + "/b.csv"));
  EXPECT_NE(slurp(dir + "/a.csv"), slurp(dir + "/c.csv"));
  std::string h;
  const auto rows = rows_of(slurp(dir + "/a.csv"), &h);
  const double q = 2 * M_PI / 1000;
  for (const auto& r : rows) EXPECT_NEAR(std::remainder(r[2], q), 0.0, 1e-9) << r[0];
}

TEST(CliSimulate, FrequencyResponseMatchesTheTransferFunction) {
  const std::string dir = temp_dir();
  ASSERT_EQ(run_jointdyn("simulate configs/paper_joint1.yaml --input frf --f0 0.01 --f1 100 --points 5 --out " + dir + "/f.csv")
                .exit_code,
            0);
  std::string h;
  const auto rows = rows_of(slurp(dir + "/f.csv"), &h);
  EXPECT_EQ(h, "frequency_hz,magnitude_db,phase_deg");
  ASSERT_EQ(rows.size(), 5u);
  // |G(jw)| = Kt / (w |(J jw + B)(L jw + R) + Kt Ke|) at w = 2 pi 0.01
  const double w = 2 * M_PI * 0.01;
  const double re = 0.001 * 2.5 + 0.01 - 0.001 * 0.004 * w * w, im = w * (0.001 * 2.5 + 0.001 * 0.004);
  EXPECT_NEAR(rows[0][1], 20 * std::log10(0.1 / (w * std::hypot(re, im))), 1e-6);
  EXPECT_NEAR(rows[0][2], -90.0 - std::atan2(im, re) * 180 / M_PI, 1e-6);
}

TEST(CliSimulate, BadInputsExitTwo) {
  EXPECT_EQ(run_jointdyn("simulate").exit_code, 2);
  EXPECT_EQ(run_jointdyn("simulate configs/paper_joint1.yaml --input prbs --bit 0 --out /tmp/x.csv").exit_code, 2);
  const std::string bad = write_temp("in.csv", "time_s,voltage_V\n0,1\n0,2\n");
  const RunResult r = run_jointdyn("simulate configs/paper_joint1.yaml --input " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("in.csv:3"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace jointdyn::test
