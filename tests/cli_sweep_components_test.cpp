// tests/cli_sweep_components_test.cpp: the second round of the new-user trial: sweep refusing a
// component (Jm, Jl, Bm, Bl) the config's total replaces (it printed identical rows), its note on
// what --param n moves when the totals are given, and arm --simulate marking an unsettled step's
// overshoot as the overshoot so far.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

// The DH arm's shoulder at the default loop gain sags under gravity: its error grows past the
// 0.5 rad step (1.12 rad by 0.3 s), so it is said to move away, without the 'longer --duration'
// hint; the PUMA's joint 2 at 250 V/rad is only slow (error at most the step): the hint stays.
TEST(CliArmSettling, AJointMovingAwayIsNotCalledSlow) {
  const RunResult away = run_jointdyn("arm configs/paper_arm_dh.yaml --simulate --step shoulder=0.5 --duration 0.3");
  ASSERT_EQ(away.exit_code, 0) << away.err;
  EXPECT_NE(away.out.find("joint shoulder: its error grew to 1.121 rad, past the 0.5 rad step: it moved away"),
            std::string::npos)
      << away.out;
  EXPECT_EQ(away.out.find("a longer --duration shows when it settles"), std::string::npos) << away.out;
  const RunResult slow =
      run_jointdyn("arm configs/puma560.yaml --simulate --step joint2=0.5 --loop-gain 250 --duration 0.2");
  ASSERT_EQ(slow.exit_code, 0) << slow.err;
  EXPECT_EQ(slow.out.find("moved away"), std::string::npos) << slow.out;
  EXPECT_NE(slow.out.find("a longer --duration shows when it settles"), std::string::npos) << slow.out;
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

}  // namespace
}  // namespace jointdyn::test
