// tests/cli_new_user_trial_test.cpp: gaps a new user met in the CLI, each pinned down: one message
// for a mistyped command or flag; bode's frequency flags (rad/s) against its Hz column; sweep's
// swept CSV column naming its unit; `not settled` instead of `inf` in arm step tables (null and
// "settled": false in JSON), an unsettled overshoot marked as the overshoot so far; a missing record
// CSV called RECORD; the arm config's warnings in JSON; sweep refusing a component the config's total
// replaces, and its note on what --param n moves when the totals are given.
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

// Not settled by --duration, the step has not yet moved past its reference: its overshoot is the
// overshoot so far (0 here, the joint still 0.5 rad short), said as such in the table, kept as the
// number in JSON beside "settled": false, and --help says overshoot is over --duration only.
TEST(CliArmSettling, UnsettledOvershootIsTheOvershootSoFar) {
  const std::string base = "arm configs/puma560.yaml --simulate --step joint2=0.5 --loop-gain 250 --duration ";
  const RunResult t = run_jointdyn(base + "0.2");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(count_of(t.out, "  0 (not settled)  "), 2u) << "coupled and independent:\n" << t.out;
  EXPECT_NE(t.out.find("its overshoot is the overshoot so far"), std::string::npos) << t.out;
  const json js = json::parse(run_jointdyn(base + "0.2 --format json").out);
  for (const char* run : {"coupled", "independent"}) {
    const json& f = js["joints"][1][run];
    ASSERT_TRUE(f["overshoot_pct"].is_number()) << f.dump();
    EXPECT_EQ(f["overshoot_pct"].get<double>(), 0.0) << f.dump();
    EXPECT_EQ(f["settled"], false) << f.dump();
  }
  const RunResult l = run_jointdyn(base + "2");  // settled: the overshoot is the step's, unmarked
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_EQ(l.out.find("(not settled)"), std::string::npos) << l.out;
  const RunResult h = run_jointdyn("arm --help");
  EXPECT_NE(h.out.find("overshoot, like settling, is over --duration only"), std::string::npos) << h.out;
}

// paper_joint1.yaml gives the totals J and B: sweeping a component would print identical rows, so it
// is refused (exit 2, nothing on stdout) like `margins --set Jm=` and `design --vary Jm=`, naming the
// config and the total to sweep instead; an arm config (components given) sweeps Jm and the rows move.
TEST(CliSweepComponents, RefusedWhenTheConfigGivesTheTotal) {
  struct Case {
    const char* param;
    const char* total;
  };
  for (const Case& c : {Case{"Jm", "J"}, Case{"Jl", "J"}, Case{"Bm", "B"}, Case{"Bl", "B"},
                        Case{"motor_inertia_kg_m2", "J"}}) {
    const std::string param = c.param, total = c.total;
    for (const char* format : {"csv", "table", "json"}) {
      const RunResult r = run_jointdyn("sweep configs/paper_joint1.yaml --param " + param +
                                       " --values 0.001,0.1,10 --format " + format);
      EXPECT_EQ(r.exit_code, 2) << param << " " << format << "\n" << r.out;
      EXPECT_TRUE(r.out.empty()) << r.out;
      EXPECT_NE(r.err.find("error: --param " + param + ": '" + param + "' would change nothing"), std::string::npos)
          << r.err;
      EXPECT_NE(r.err.find("configs/paper_joint1.yaml gives the total"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("use " + total + " instead (e.g. --param " + total + ")"), std::string::npos) << r.err;
    }
  }
  const RunResult arm = run_jointdyn("sweep configs/paper_arm.yaml --joint base --param Jm --values 0.001,0.1 "
                                     "--format json");
  ASSERT_EQ(arm.exit_code, 0) << arm.err;
  const json rows = json::parse(arm.out)["rows"];
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_GT(rows[0]["pm_deg"].get<double>(), rows[1]["pm_deg"].get<double>() + 0.1) << rows.dump();
}

// With the totals J = 0.001, B = 0.001 given, n moves only the back-EMF term n Ke Kt: the plant's
// denominator is [J L, J R + B L, B R + Kt n Ke, 0] (R = 2.5, L = 0.004, Kt = Ke = 0.1). The table
// and JSON "warnings" say so; a sweep of B, or of n on an arm config (components), has no warning.
TEST(CliSweepGearNote, NMovesOnlyTheBackEmfWhenTotalsAreGiven) {
  const RunResult j = run_jointdyn("sweep configs/paper_joint1.yaml --param n --values 1,10,100 --format json");
  ASSERT_EQ(j.exit_code, 0) << j.err;
  const json js = json::parse(j.out);
  for (const json& row : js["rows"]) {
    const double n = row["n"].get<double>();
    const json& den = row["transfer_function"]["den"];
    ASSERT_EQ(den.size(), 4u) << den.dump();
    EXPECT_NEAR(den[0].get<double>(), 0.001 * 0.004, 1e-15) << "J fixed at n = " << n;
    EXPECT_NEAR(den[1].get<double>(), 0.001 * 2.5 + 0.001 * 0.004, 1e-15) << "J, B fixed at n = " << n;
    EXPECT_NEAR(den[2].get<double>(), 0.001 * 2.5 + 0.1 * n * 0.1, 1e-12) << "n Ke Kt at n = " << n;
  }
  ASSERT_EQ(js["warnings"].size(), 1u) << js.dump();
  const std::string w = js["warnings"][0].get<std::string>();
  EXPECT_EQ(w.find("joint I: n moves only the back-EMF term n Ke Kt: configs/paper_joint1.yaml gives the totals J "
                   "(inertia_kg_m2) and B (damping_Nms_per_rad)"),
            0u)
      << w;
  const RunResult t = run_jointdyn("sweep configs/paper_joint1.yaml --param n --values 1,10");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("\nnote: " + w + "\n"), std::string::npos) << t.out;
  const RunResult c = run_jointdyn("sweep configs/paper_joint1.yaml --param n --values 1,10 --format csv");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.err.find("warning: " + w), std::string::npos) << "CSV has no room for it: stderr\n" << c.err;
  for (const char* quiet : {"sweep configs/paper_joint1.yaml --param B --values 1,10 --format json",
                            "sweep configs/paper_arm.yaml --param n --values 1,10 --format json"}) {
    const json q = json::parse(run_jointdyn(quiet).out);
    EXPECT_TRUE(q["warnings"].is_array() && q["warnings"].empty()) << quiet << ": " << q["warnings"].dump();
  }
  const RunResult b = run_jointdyn("sweep configs/paper_joint1.yaml --param B --values 1,10");
  EXPECT_EQ(b.out.find("note:"), std::string::npos) << b.out;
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
