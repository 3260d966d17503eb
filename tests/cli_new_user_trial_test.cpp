// tests/cli_new_user_trial_test.cpp: gaps a new user met in the CLI, each pinned down: one message
// for a mistyped command or flag; bode's frequency flags (rad/s) against its Hz column; sweep's
// swept CSV column naming its unit; `not settled` instead of `inf` in arm step tables (null and
// "settled": false in JSON); a missing record CSV called RECORD; the arm config's warnings in JSON.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using nlohmann::json;

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// A mistype gets its did-you-mean and nothing else: not CLI11's "A subcommand is required" or
// "The following arguments were not expected" after it.
TEST(CliTypoMessage, OneMessageAndExitTwo) {
  struct Case {
    const char* args;
    const char* hint;
  };
  for (const Case& c : {Case{"margns configs/paper_joint1.yaml", "unknown command 'margns' (did you mean 'margins'?)"},
                        Case{"margins configs/paper_joint1.yaml --fromat json",
                             "unknown option '--fromat' for `jointdyn margins` (did you mean '--format'?)"},
                        Case{"margins configs/paper_joint1.yaml --fromat=json", "(did you mean '--format'?)"},
                        Case{"bode configs/paper_joint1.yaml --frequncies 1,10", "(did you mean '--frequencies'?)"}}) {
    const RunResult r = run_jointdyn(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.hint), std::string::npos) << r.err;
    EXPECT_EQ(count_of(r.err, "error: "), 1u) << r.err;
    EXPECT_EQ(r.err.find("not expected"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("subcommand is required"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--help` for more information"), std::string::npos) << r.err;
    EXPECT_EQ(count_of(r.err, "\n"), 2u) << "the hint and where to read more:\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // Without a suggestion to make, CLI11's own message stays (a stray positional, a short flag).
  const RunResult extra = run_jointdyn("margins configs/paper_joint1.yaml configs/paper_joint2.yaml");
  EXPECT_EQ(extra.exit_code, 2);
  EXPECT_NE(extra.err.find("not expected: configs/paper_joint2.yaml"), std::string::npos) << extra.err;
}

// --w-min/--w-max/--frequencies take rad/s with or without --units Hz; the Hz table's column is
// f Hz = w / (2 pi) (not "w Hz"), and --help says which unit each flag takes.
TEST(CliBodeUnits, GridFlagsAreRadPerSecondAndTheHzColumnIsF) {
  const RunResult hz = run_jointdyn("bode configs/paper_joint1.yaml --w-min 6.283185307179586 --w-max 628.3185307179586 "
                                    "--points 3 --units Hz");
  ASSERT_EQ(hz.exit_code, 0) << hz.err;
  std::istringstream in(hz.out);
  std::string header, rule, row;
  std::getline(in, header);
  std::getline(in, rule);
  EXPECT_EQ(header.rfind("joint  f Hz ", 0), 0u) << header;
  EXPECT_EQ(header.find("w Hz"), std::string::npos) << header;
  for (double f_expected : {1.0, 10.0, 100.0}) {  // 2 pi, 20 pi, 200 pi rad/s, log-spaced
    ASSERT_TRUE(std::getline(in, row)) << hz.out;
    std::istringstream cells(row);
    std::string joint;
    double f = 0;
    cells >> joint >> f;
    EXPECT_NEAR(f, f_expected, 1e-12 * f_expected) << row;
  }
  const RunResult si = run_jointdyn("bode configs/paper_joint1.yaml --frequencies 1 --units rad/s");
  ASSERT_EQ(si.exit_code, 0) << si.err;
  EXPECT_EQ(si.out.rfind("joint  w rad/s", 0), 0u) << si.out;
  const RunResult h = run_jointdyn("bode --help");
  ASSERT_EQ(h.exit_code, 0);
  for (const char* flag : {"--w-min", "--w-max", "--frequencies"}) {
    const size_t at = h.out.find(std::string("  ") + flag);
    ASSERT_NE(at, std::string::npos) << flag;
    const std::string line = h.out.substr(at, h.out.find("\n  -", at + 3) - at);
    EXPECT_NE(line.find("rad/s, also with --units Hz"), std::string::npos) << line;
  }
  EXPECT_NE(h.out.find("'f Hz' = w / (2 pi)"), std::string::npos) << h.out;
}

// The swept column names its unit like the others do (w_rad_s, pm_deg), by the joint field table.
TEST(CliSweepCsvHeader, SweptColumnNamesItsUnit) {
  struct Case {
    const char* param;
    const char* values;
    const char* column;
  };
  for (const Case& c : {Case{"B", "0.001,0.01", "B_Nms_per_rad"}, Case{"damping_Nms_per_rad", "0.001", "B_Nms_per_rad"},
                        Case{"J", "0.002", "J_kg_m2"}, Case{"Kp", "2", "Kp_V_per_rad"}, Case{"n", "2", "n"}}) {
    const RunResult r = run_jointdyn(std::string("sweep configs/paper_joint1.yaml --param ") + c.param + " --values " +
                                     c.values + " --format csv");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
              std::string("joint,") + c.column + ",gm,gm_db,pm_deg,peak_db,wg_rad_s,wp_rad_s,stable,paper_rule,engineering")
        << c.param;
  }
  const RunResult h = run_jointdyn("sweep --help");
  EXPECT_NE(h.out.find("B_Nms_per_rad"), std::string::npos) << h.out;
}

// A 0.5 rad step of the PUMA's shoulder at Kp = 250 V/rad has not settled after 0.2 s: the table says
// so instead of `inf`; JSON has settling_s null with "settled": false (no "inf" string); a run long
// enough to settle reports the time and "settled": true; a joint not stepped has both null.
TEST(CliArmSettling, NotSettledIsSaidInTheTableAndNullInJson) {
  const std::string base = "arm configs/puma560.yaml --simulate --step joint2=0.5 --loop-gain 250 --duration ";
  const RunResult t = run_jointdyn(base + "0.2");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(t.out.find("inf"), std::string::npos) << t.out;
  EXPECT_EQ(count_of(t.out, "not settled within 0.2 s  "), 2u) << "coupled and independent:\n" << t.out;
  EXPECT_NE(t.out.find("(--duration)"), std::string::npos) << t.out;
  const RunResult j = run_jointdyn(base + "0.2 --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  EXPECT_EQ(j.out.find("\"inf\""), std::string::npos) << j.out;
  const json js = json::parse(j.out);
  for (const char* run : {"coupled", "independent"}) {
    const json& f = js["joints"][1][run];
    EXPECT_TRUE(f["settling_s"].is_null()) << f.dump();
    EXPECT_EQ(f["settled"], false) << f.dump();
    EXPECT_NEAR(f["max_error_rad"].get<double>(), 0.5, 1e-9) << "still short of the band: the step itself";
    EXPECT_TRUE(js["joints"][0][run]["settled"].is_null()) << "not stepped";
  }
  const RunResult l = run_jointdyn(base + "2 --format json");
  ASSERT_EQ(l.exit_code, 0) << l.err;
  const json ls = json::parse(l.out);
  for (const char* run : {"coupled", "independent"}) {
    const json& f = ls["joints"][1][run];
    ASSERT_TRUE(f["settling_s"].is_number()) << f.dump();
    EXPECT_GT(f["settling_s"].get<double>(), 0.2) << "it had not settled by 0.2 s";
    EXPECT_LT(f["settling_s"].get<double>(), 2.0);
    EXPECT_EQ(f["settled"], true) << f.dump();
  }
  const RunResult lt = run_jointdyn(base + "2");
  EXPECT_EQ(lt.out.find("not settled"), std::string::npos) << lt.out;
}

// fit's positional takes a config or a record: a missing *.csv is a missing RECORD, a missing
// *.yaml a missing CONFIG; both exit 2 and write nothing.
TEST(CliFitRecordArg, MissingCsvIsCalledRecord) {
  RunResult r = run_jointdyn("fit nosuch.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: RECORD: no such file: nosuch.csv"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("CONFIG"), std::string::npos) << r.err;
  r = run_jointdyn("fit nosuch.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: CONFIG: no such file: nosuch.yaml"), std::string::npos) << r.err;
  r = run_jointdyn("fit datasets");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("datasets is a folder, not a file"), std::string::npos) << r.err;
  r = run_jointdyn("fit datasets/paper_joint1_step.csv --format json");  // an existing record still fits
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// The PUMA's two non-physical link inertias are warned about on stderr and listed in the JSON
// `warnings` of every arm mode (once each), a --q outside a range after them.
TEST(CliArmWarningsJson, ConfigWarningsAreInEveryModesJson) {
  for (const char* mode : {"--q 0,0.5,-1", "--workspace --grid 9", "--simulate --duration 0.05"}) {
    const RunResult r = run_jointdyn(std::string("arm configs/puma560.yaml --format json ") + mode);
    ASSERT_EQ(r.exit_code, 0) << mode << "\n" << r.err;
    const json w = json::parse(r.out)["warnings"];
    ASSERT_EQ(w.size(), 2u) << mode << ": " << w.dump();
    EXPECT_NE(w[0].get<std::string>().find("puma560.yaml:23:55: link 'link1'"), std::string::npos) << w.dump();
    EXPECT_NE(w[1].get<std::string>().find("link 'link3'"), std::string::npos) << w.dump();
    EXPECT_NE(w[1].get<std::string>().find("triangle inequality"), std::string::npos) << w.dump();
    EXPECT_EQ(count_of(r.err, "warning: "), 2u) << mode << ": printed once each\n" << r.err;
    EXPECT_NE(r.err.find("warning: " + w[1].get<std::string>()), std::string::npos) << r.err;
  }
  for (const char* mode : {"--q 0,5,-1", "--simulate --q 0,5,0 --duration 0.05"}) {
    const RunResult r = run_jointdyn(std::string("arm configs/puma560.yaml --format json ") + mode);
    ASSERT_EQ(r.exit_code, 0) << mode << "\n" << r.err;
    const json w = json::parse(r.out)["warnings"];
    ASSERT_GE(w.size(), 3u) << w.dump();
    EXPECT_EQ(w[2], "q[2] = 5 rad is outside joint 'joint2''s range [-1.91986, 1.91986]") << w.dump();
    EXPECT_EQ(count_of(r.err, "q[2] = 5 rad is outside"), 1u) << r.err;
  }
  const json dh = json::parse(run_jointdyn("arm configs/paper_arm_dh.yaml --q 0,0.3,0.5 --format json").out);
  EXPECT_TRUE(dh["warnings"].is_array() && dh["warnings"].empty()) << dh["warnings"].dump();
}

}  // namespace
}  // namespace jointdyn::test
