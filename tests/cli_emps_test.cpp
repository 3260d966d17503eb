// tests/cli_emps_test.cpp: the EMPS acceptance (issue 4) with the commands a user types:
//   jointdyn fit configs/emps.yaml --data ../shared/data/real/emps/emps_train.csv
//   jointdyn validate FIT.yaml --data ../shared/data/real/emps/emps_test_pulses.csv
// against Janot, Gautier, Brunot (2019). Skipped, with a message, without the recordings.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

std::string emps(const std::string& f) { return real_data_dir() + "/emps/" + f; }

class CliEmps : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::ifstream(emps("emps_train.csv")).good() || !std::ifstream(emps("emps_test_pulses.csv")).good())
      GTEST_SKIP() << "EMPS recordings not found under " << real_data_dir()
                   << "/emps/ (JOINTDYN_REAL_DATA_DIR); the EMPS acceptance test was skipped";
  }
};

TEST_F(CliEmps, FitReproducesThePublishedIdimLsEstimates) {
  const auto r = run_jointdyn("fit configs/emps.yaml --data '" + emps("emps_train.csv") + "' --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "IDIM-LS");
  EXPECT_EQ(j["joint_type"], "prismatic");
  const auto& p = j["parameters"];
  EXPECT_NEAR(p["J"]["value"].get<double>(), 95.1089, 0.01 * 95.1089);
  EXPECT_NEAR(p["B"]["value"].get<double>(), 203.50, 0.02 * 203.50);
  EXPECT_NEAR(p["Fc"]["value"].get<double>(), 20.39, 0.02 * 20.39);
  EXPECT_NEAR(p["offset"]["value"].get<double>(), -3.165, 0.05 * 3.165);
  // Published standard deviations 0.1085, 1.1460, 0.1012, 0.0444.
  EXPECT_NEAR(p["J"]["std"].get<double>(), 0.1085, 0.03);
  EXPECT_NEAR(p["B"]["std"].get<double>(), 1.146, 0.3);
  EXPECT_NEAR(p["Fc"]["std"].get<double>(), 0.1012, 0.03);
  EXPECT_NEAR(p["offset"]["std"].get<double>(), 0.0444, 0.012);
  EXPECT_EQ(p["J"]["unit"], "kg");
  EXPECT_EQ(p["B"]["unit"], "N s/m");
  EXPECT_EQ(p["Fc"]["unit"], "N");
  for (const char* e : {"R", "L", "Ke"}) EXPECT_TRUE(j["not_identifiable"].contains(e)) << e;
  EXPECT_FALSE(p.contains("R") || p.contains("L") || p.contains("Ke"));
  EXPECT_NEAR(j["relative_error_pct"].get<double>(), 4.08, 0.5);  // published 4.08 %
  EXPECT_NEAR(j["condition_number"].get<double>(), 25.99, 2.0);   // published 25.99
}

TEST_F(CliEmps, TheDocumentedCommandWorksFromTheRepoRoot) {
  if (!std::ifstream(source_dir() + "/../shared/data/real/emps/emps_train.csv").good())
    GTEST_SKIP() << "../shared/data/real/emps/emps_train.csv is not beside this checkout";
  const auto r = run_jointdyn("fit configs/emps.yaml --data ../shared/data/real/emps/emps_train.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("IDIM-LS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not identifiable: R, L, Ke"), std::string::npos) << r.out;
}

// The flags that apply to the IDIM-LS path keep working: --fix, -q, --out (read back by validate),
// --loss (IRLS); a voltage-only flag is refused naming it.
TEST_F(CliEmps, FixQuietOutAndLossApplyAndVoltageFlagsAreRefused) {
  const std::string dir = temp_dir(), fit = dir + "/emps_fit.yaml";
  const auto r = run_jointdyn("fit configs/emps.yaml --data '" + emps("emps_train.csv") +
                              "' --fix J=95 -q --format json --out " + fit);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["parameters"]["J"]["value"].get<double>(), 95.0);
  EXPECT_TRUE(j["parameters"]["J"]["fixed"].get<bool>());
  EXPECT_TRUE(j["parameters"]["J"]["std"].is_null());
  EXPECT_NEAR(j["parameters"]["B"]["value"].get<double>(), 203.50, 0.02 * 203.50);
  EXPECT_NEAR(j["parameters"]["Fc"]["value"].get<double>(), 20.39, 0.02 * 20.39);
  const auto v = run_jointdyn("validate " + fit + " --data '" + emps("emps_test_pulses.csv") +
                              "' --format json --no-closed-loop");
  ASSERT_EQ(v.exit_code, 0) << v.err;
  const auto jv = nlohmann::json::parse(v.out);
  EXPECT_EQ(jv["parameters"]["J"]["value"].get<double>(), 95.0);
  EXPECT_TRUE(jv["parameters"]["J"]["fixed"].get<bool>());
  EXPECT_LT(jv["records"][0]["force_relative_error_pct"].get<double>(), 6.5);

  const auto h = run_jointdyn("fit configs/emps.yaml --data '" + emps("emps_train.csv") + "' --loss huber -q --format json");
  ASSERT_EQ(h.exit_code, 0) << h.err;
  const auto jh = nlohmann::json::parse(h.out);
  EXPECT_EQ(jh["solver"]["loss"], "huber");
  EXPECT_GE(jh["solver"]["irls_iterations"].get<int>(), 1);
  EXPECT_NEAR(jh["parameters"]["J"]["value"].get<double>(), 95.1089, 0.01 * 95.1089);

  const auto u = run_jointdyn("fit configs/emps.yaml --data '" + emps("emps_train.csv") + "' --untie-ke --out " + fit +
                              ".2");
  EXPECT_EQ(u.exit_code, 2) << u.err;
  EXPECT_NE(u.err.find("--untie-ke does not apply to a force-driven (IDIM-LS) fit"), std::string::npos) << u.err;
  EXPECT_FALSE(std::ifstream(fit + ".2").good());
}

TEST_F(CliEmps, ValidateOnThePulsesRecordMeetsThePublishedError) {
  const std::string dir = temp_dir(), fit = dir + "/emps_fit.yaml", svg = dir + "/fit.svg";
  const auto f = run_jointdyn("fit configs/emps.yaml --data '" + emps("emps_train.csv") + "' --out " + fit);
  ASSERT_EQ(f.exit_code, 0) << f.err;
  const auto r = run_jointdyn("validate " + fit + " --data '" + emps("emps_test_pulses.csv") +
                              "' --format json --max-error 6.5 --plot " + svg);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto& rec = j["records"][0];
  const double err = rec["force_relative_error_pct"].get<double>();
  EXPECT_LE(err, 6.5);  // acceptance; published 5.98 %
  EXPECT_GT(err, 4.0);
  // Closed loop from the reference with the record's force pulses: published position 0.0080 %,
  // velocity 0.479 %, force 8.94 %.
  ASSERT_TRUE(rec["closed_loop"].is_object());
  EXPECT_TRUE(rec["closed_loop"]["added_input"].get<bool>());
  EXPECT_LT(rec["closed_loop"]["position_relative_error_pct"].get<double>(), 0.05);
  EXPECT_LT(rec["closed_loop"]["velocity_relative_error_pct"].get<double>(), 1.0);
  EXPECT_LT(rec["closed_loop"]["force_relative_error_pct"].get<double>(), 10.0);
  if (system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_NE(slurp(svg).find("<svg"), std::string::npos) << "no SVG at " << svg << ": " << r.err;
  }
}

}  // namespace
}  // namespace jointdyn::test
