// End to end: the jointdyn binary on the shipped configs, parsed JSON, exit codes and messages.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "cli_util.hpp"

using jointdyn::test::run_jointdyn;
using jointdyn::test::write_temp;
using nlohmann::json;

TEST(CliMargins, JsonOnPaperJointI) {
  const auto r = run_jointdyn("margins configs/paper_joint1.yaml --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = json::parse(r.out);
  for (const char* k : {"gm", "gm_db", "wg_rad_s", "pm_deg", "wp_rad_s", "stable", "crossings", "peak_db",
                        "peak_definition"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["gm_db"].get<double>(), 37.9, 0.5);
  EXPECT_NEAR(j["pm_deg"].get<double>(), 42.3, 0.1);
  EXPECT_NEAR(j["peak_db"].get<double>(), 418, 0.5);
  EXPECT_EQ(j["peak_definition"], "paper");
  EXPECT_TRUE(j["stable"].get<bool>());
  EXPECT_EQ(j["crossings"].size(), 2u);
}

TEST(CliMargins, CoefficientsAndTextbookAnswer) {
  // 1/(s(s+1)(s+2)): GM = 6 at sqrt(2).
  const auto r = run_jointdyn("margins --num 1 --den \"1 3 2 0\" --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = json::parse(r.out);
  EXPECT_NEAR(j["gm"].get<double>(), 6.0, 1e-12);
  EXPECT_NEAR(j["wg_rad_s"].get<double>(), std::sqrt(2.0), 1e-12);
}

TEST(CliMargins, InfiniteMarginIsTheStringInfAndFrequencyNull) {
  const auto r = run_jointdyn("margins --num 0.5 --den \"1 1\" --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = json::parse(r.out);
  EXPECT_EQ(j["gm"], "inf");
  EXPECT_EQ(j["pm_deg"], "inf");
  EXPECT_TRUE(j["wg_rad_s"].is_null());
  EXPECT_TRUE(j["wp_rad_s"].is_null());
}

TEST(CliMargins, BandGivesThePapersDash) {
  const auto r = run_jointdyn("margins configs/paper_joint1.yaml --set B=10 --band 1e-2:1e5 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = json::parse(r.out);
  EXPECT_EQ(j["pm_deg"], "inf");
  EXPECT_NEAR(j["gm_db"].get<double>(), 128, 0.5);
  const auto exact = json::parse(run_jointdyn("margins configs/paper_joint1.yaml --set B=10 --format json").out);
  EXPECT_NEAR(exact["pm_deg"].get<double>(), 90.0, 0.05);
  EXPECT_NEAR(exact["wp_rad_s"].get<double>(), 0.0040, 0.00005);
}

TEST(CliMargins, CheckExitsOneWhenCriteriaFail) {
  EXPECT_EQ(run_jointdyn("margins configs/paper_joint1.yaml --check").exit_code, 1);   // PM 42.3 < 45
  EXPECT_EQ(run_jointdyn("margins configs/paper_joint2.yaml --check").exit_code, 0);   // PM 87.8
}

TEST(CliMargins, ArmConfigGivesThreeJoints) {
  const auto r = run_jointdyn("margins configs/paper_arm.yaml --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = json::parse(r.out);
  ASSERT_EQ(j["joints"].size(), 3u);
  EXPECT_EQ(j["joints"][2]["name"], "elbow");
  const auto one = json::parse(run_jointdyn("margins configs/paper_arm.yaml --joint elbow --format json").out);
  EXPECT_EQ(one["name"], "elbow");
}

TEST(CliMargins, PrintConfigShowsOrigins) {
  const auto r = run_jointdyn("margins configs/paper_joint1.yaml --set R=3 --print-config");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("joint.inductance_H = 0.004"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("configs/paper_joint1.yaml:8:17"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("joint.resistance_ohm = 3"), std::string::npos) << r.out;  // replaces the file's value
  EXPECT_NE(r.out.find("cli (--set)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("analysis.min_pm_deg = 45"), std::string::npos) << r.out;
}

TEST(CliSweep, Table3AndTable4AsJson) {
  const double gm3[] = {128, 65.5, 46.9, 37.9, 35.9}, gm4[] = {148, 88.6, 68.5, 52.5, 45};
  const double pm3[] = {NAN, 89.8, 78.5, 42.3, 34.6}, pm4[] = {NAN, 90, 87.8, 44.3, 19.7};
  for (int t = 0; t < 2; ++t) {
    const auto r = run_jointdyn(std::string("sweep configs/paper_joint") + (t ? "2" : "1") +
                                ".yaml --param B --values 10,0.1,0.01,0.001,1e-5 --format json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = json::parse(r.out);
    ASSERT_EQ(j["rows"].size(), 5u);
    for (size_t i = 0; i < 5; ++i) {
      const auto& row = j["rows"][i];
      EXPECT_TRUE(row.contains("B"));
      EXPECT_NEAR(row["gm_db"].get<double>(), (t ? gm4 : gm3)[i], 0.5);
      const double pm = (t ? pm4 : pm3)[i];
      if (!std::isnan(pm)) EXPECT_NEAR(row["pm_deg"].get<double>(), pm, 0.1);
      for (const char* k : {"gm", "wg_rad_s", "wp_rad_s", "peak_db", "paper_rule", "engineering"})
        EXPECT_TRUE(row.contains(k)) << k;
    }
  }
}

TEST(CliSweep, TableOnScreen) {
  const auto r = run_jointdyn("sweep configs/paper_joint1.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("37.87"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("paper rule"), std::string::npos);
}

TEST(CliBode, WritesCsvWithPointsAndNoPartialFileOnError) {
  const std::string dir = jointdyn::test::temp_dir();
  const auto r = run_jointdyn("bode configs/paper_joint1.yaml --points 50 --out " + dir + "/b.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = jointdyn::test::slurp(dir + "/b.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 51);
  EXPECT_EQ(csv.rfind("joint,w_rad_s,magnitude_dB,phase_deg,re,im", 0), 0u);
  // Exact frequencies: |G(j1)| of 1/(s(s+1)(s+2)) = 1/sqrt(10) -> -10 dB.
  const auto j = json::parse(run_jointdyn("bode --num 1 --den \"1 3 2 0\" --frequencies 1 --format json").out);
  EXPECT_NEAR(j["joints"][0]["points"][0]["magnitude_db"].get<double>(), -10.0, 1e-12);
  EXPECT_NEAR(j["joints"][0]["points"][0]["phase_deg"].get<double>(),
              -90 - (std::atan(1.0) + std::atan(0.5)) * 180 / M_PI, 1e-9);
  // A bad config: exit 2 and no output file.
  const std::string bad = write_temp("bad.yaml", "joint:\n  resistance_ohm: 1\n");
  const auto e = run_jointdyn("bode " + bad + " --out " + dir + "/never.csv");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir + "/never.csv"));
}

TEST(CliErrors, BadInputExitsTwoWithFileLineKey) {
  struct Case {
    std::string yaml, needle;
  };
  const std::string base =
      "joint:\n  inertia_kg_m2: 0.001\n  damping_Nms_per_rad: 0.001\n  resistance_ohm: 2.5\n"
      "  inductance_H: 0.004\n  torque_constant_Nm_per_A: 0.1\n  back_emf_V_s_per_rad: 0.1\n";
  const std::vector<Case> cases = {
      {"joint:\n  inertia_kg_m2: 0.001\n", "missing key 'joint.resistance_ohm'"},
      {base + "  gear_ration: 2\n", ":8:3: unknown key 'joint.gear_ration' (did you mean 'gear_ratio'?)"},
      {base + "  gear_ratio: 0\n", ":8:15: 'gear_ratio' = 0 should be a finite value > 0"},
      {base + "  gear_ratio: two\n", ":8:15: 'joint.gear_ratio': cannot parse \"two\" as a number"},
      {"", ":1: config file is empty"},
      {"just text\n", "config should be a YAML map"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string path = write_temp("c" + std::to_string(i) + ".yaml", cases[i].yaml);
    const auto r = run_jointdyn("margins " + path);
    EXPECT_EQ(r.exit_code, 2) << "case " << i << ": " << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << "case " << i << ": " << r.err;
    EXPECT_NE(r.err.find(cases[i].needle), std::string::npos) << "case " << i << ": " << r.err;
  }
}

TEST(CliErrors, UsageErrorsExitTwo) {
  EXPECT_EQ(run_jointdyn("margins configs/paper_joint1.yaml --no-such-flag").exit_code, 2);
  EXPECT_EQ(run_jointdyn("frobnicate").exit_code, 2);
  EXPECT_EQ(run_jointdyn("margins configs/does_not_exist.yaml").exit_code, 2);
  EXPECT_EQ(run_jointdyn("margins --num 1 --den \"1 x\"").exit_code, 2);
  EXPECT_EQ(run_jointdyn("margins --num \"1 2 3\" --den \"1 1\"").exit_code, 2);  // improper
  EXPECT_EQ(run_jointdyn("margins configs/paper_joint1.yaml --set Q=1").exit_code, 2);
  EXPECT_EQ(run_jointdyn("sweep configs/paper_joint1.yaml --param X").exit_code, 2);
  EXPECT_EQ(run_jointdyn("margins configs/paper_joint1.yaml --format yaml").exit_code, 2);
  const auto h = run_jointdyn("margins --help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("Examples"), std::string::npos);
}

// A typo in a command or a flag names the closest one and exits 2.
TEST(CliTypos, CommandAndFlagGetADidYouMean) {
  auto r = run_jointdyn("margins configs/paper_joint1.yaml --fromat json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown option '--fromat' for `jointdyn margins` (did you mean '--format'?)"), std::string::npos)
      << r.err;
  r = run_jointdyn("fit datasets/paper_joint1_step.csv --ouT x.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("(did you mean '--out'?)"), std::string::npos) << r.err;
  r = run_jointdyn("sweeep configs/paper_joint1.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command 'sweeep' (did you mean 'sweep'?)"), std::string::npos) << r.err;
}

// A missing or misnamed argument file and a number out of range say what was expected in one line
// (CLI11's own text named the positional CONFIG as --config and printed DBL_MAX in 300 digits).
TEST(CliErrors, ArgumentChecksSayWhatWasExpected) {
  auto r = run_jointdyn("margins no_such_config.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: CONFIG: no such file: no_such_config.yaml"), std::string::npos) << r.err;
  r = run_jointdyn("fit --data no_such_record.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--data: no such file: no_such_record.csv"), std::string::npos) << r.err;
  r = run_jointdyn("margins configs");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("configs is a folder, not a file"), std::string::npos) << r.err;
  r = run_jointdyn("simulate configs/paper_joint1.yaml --dt 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: --dt: expected a number > 0, got 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("jointdyn simulate --help"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 200u) << r.err;
  r = run_jointdyn("margins configs/paper_joint1.yaml --delay -1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--delay: expected a number >= 0, got -1"), std::string::npos) << r.err;
  EXPECT_EQ(run_jointdyn("margins configs/paper_joint1.yaml --delay 0").exit_code, 0);
  r = run_jointdyn("margins configs/paper_joint1.yaml --format xml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: --format: expected one of csv, json, table; got 'xml'"), std::string::npos) << r.err;
  EXPECT_EQ(run_jointdyn("margins configs/paper_joint1.yaml --format JSON").exit_code, 0);
  // A value list with an empty entry is a typo, not two values; a bad entry is called a value.
  r = run_jointdyn("sweep configs/paper_joint1.yaml --values 1,,2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--values: value 2 of \"1,,2\" is empty"), std::string::npos) << r.err;
  r = run_jointdyn("sweep configs/paper_joint1.yaml --values 1,x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--values: value 2 \"x\" is not a finite number"), std::string::npos) << r.err;
  r = run_jointdyn("sweep configs/paper_joint1.yaml --values \"0.01 0.1, 1\" --format csv");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4) << r.out;  // header + 3 rows
}

// `jointdyn report RECORD.csv` takes the record as --data, as `jointdyn fit RECORD.csv` does.
TEST(CliErrors, ReportTakesARecordWhereTheConfigStands) {
  const std::string out = write_temp("report_positional.html", "");
  std::filesystem::remove(out);
  const auto r = run_jointdyn("report datasets/paper_joint1_step.csv --quiet --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Recommended design B = 0.001369 N m s/rad"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out));
}
