// tests/cli_fit_undcmotor_test.cpp: speed-only real record (UNDCMotor PRBS, deg/s at 50 Hz,
// operating point removed) through the same `fit`. Runs only where ../shared/data/real (JOINTDYN_REAL_DATA_DIR) exists.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

TEST(CliFitUndcMotor, SpeedOnlyPrbsGivesTheVelocityCombinationsOnly) {
  const std::string data = real_data_dir() + "/undcmotor/DCmotor_prbs_open_exp.csv";
  struct stat st;
  if (stat(data.c_str(), &st) != 0) GTEST_SKIP() << "real data not present: " << data;
  const RunResult r = run_jointdyn("fit configs/undcmotor_prbs.yaml --data '" + data + "' --format json -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // Every physical parameter is undetermined by a speed-only record: never a confident number.
  for (const char* p : {"J", "B", "R", "L", "Kt", "Ke"}) {
    EXPECT_FALSE(j["parameters"][p]["identifiable"].get<bool>()) << p;
    EXPECT_TRUE(j["parameters"][p]["value"].is_null()) << p;
  }
  const double deg = 180.0 / 3.14159265358979323846;
  const auto& dc = j["combinations"]["dc_gain"];
  const auto& t1 = j["combinations"]["tau1"];
  ASSERT_TRUE(dc["determined"].get<bool>());
  ASSERT_TRUE(t1["determined"].get<bool>());
  EXPECT_EQ(dc["unit"], "rad/s/V");
  EXPECT_GT(dc["std"].get<double>(), 0.0);
  // Reference (README of the recording): the second-order least-squares refit of this record,
  // alpha/((tau1 s + 1)(tau2 s + 1)) = 1689.7 (deg/s)/V, tau1 = 0.4510 s, fit 79.7 %. The physical
  // model's speed transfer function is that second-order form: within 2 % and 5 %.
  EXPECT_NEAR(dc["value"].get<double>() * deg, 1689.7, 0.02 * 1689.7);
  EXPECT_NEAR(t1["value"].get<double>(), 0.4510, 0.05 * 0.4510);
  EXPECT_GE(j["fit_percent"]["velocity"].get<double>(), 78.0);
  // The brief's first-order figures (1748.9 (deg/s)/V, 0.491 s) are not what the better-fitting
  // second-order model gives; recorded here so a change is noticed: dc gain 3-5 % below it.
  EXPECT_LT(dc["value"].get<double>() * deg, 1748.9);
  // The first-order model alpha/(tau s + 1), reported beside it for speed-only records. The
  // recording's published first-order fit (alpha = 1748.87 (deg/s)/V, tau = 0.4914 s, fit 78.3 %)
  // interpolates the input linearly between samples, as lsim does: with that hold (FOH) jointdyn
  // lands within 2 % and 5 % of it. With the input held (ZOH, what the kit's 100 Hz PWM applies)
  // the same model fits the record better and its figures move by a few per cent.
  const auto& g1 = j["combinations"]["dc_gain_first_order_foh"];
  const auto& tau1st = j["combinations"]["tau_first_order_foh"];
  ASSERT_TRUE(g1.is_object()) << r.out;
  EXPECT_NEAR(g1["value"].get<double>() * deg, 1748.9, 0.02 * 1748.9);
  EXPECT_NEAR(tau1st["value"].get<double>(), 0.491, 0.05 * 0.491);
  EXPECT_GT(g1["std"].get<double>(), 0.0);
  EXPECT_GT(tau1st["std"].get<double>(), 0.0);
  EXPECT_EQ(tau1st["unit"], "s");
  const auto& gz = j["combinations"]["dc_gain_first_order"];
  const auto& tz = j["combinations"]["tau_first_order"];
  EXPECT_NEAR(gz["value"].get<double>() * deg, 1748.9, 0.03 * 1748.9);
  EXPECT_NEAR(tz["value"].get<double>(), 0.491, 0.05 * 0.491);
  EXPECT_LT(gz["value"].get<double>(), g1["value"].get<double>());
}

}  // namespace
}  // namespace jointdyn::test
