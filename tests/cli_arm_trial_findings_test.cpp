// tests/cli_arm_trial_findings_test.cpp: what a new user met on the arm commands with only the
// README and --help, each pinned down on configs/puma560_re40.yaml: a trajectory column the reader
// does not use is refused (a misspelled joint was dropped silently); a task outside a joint's range
// is warned about by --gear-range as by --simulate; the step table of a move or trajectory is
// against the reference at each instant; every JSON's warnings are what stderr got; --print-config
// lists the run's settings; an arm log whose time goes back, an implausible resistance and a
// misspelled joint section are told as the joint paths tell them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using nlohmann::json;

const char* kTrial = "configs/puma560_re40.yaml";

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The trial config with one line changed, its URDF found from anywhere.
std::string trial_config_with(const std::string& from, const std::string& to, const std::string& name) {
  std::string text = slurp(source_dir() + "/" + kTrial);
  const auto urdf = text.find("urdf: puma560.urdf");
  text.replace(urdf, 18, "urdf: " + source_dir() + "/configs/puma560.urdf");
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return write_temp(name, text);
}

TEST(ArmTrialFindings, TrajectoryColumnNotReadIsRefusedWithItsLineAndAHint) {
  const std::string typo = write_temp("task_typo.csv", "time_s,joint2_positon_rad,joint3_position_rad\n0,0,0\n0.5,0.1,-0.1\n1,0.2,-0.2\n");
  RunResult r = run_jointdyn(std::string("arm ") + kTrial + " --simulate --trajectory " + typo + " --duration 0.2");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("task_typo.csv:1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("column 'joint2_positon_rad'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'joint2_position_rad'"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const std::string extra = write_temp("task_cur.csv", "time_s,joint2_position_rad,joint2_current_A\n0,0,0\n1,0.2,1\n");
  r = run_jointdyn(std::string("arm ") + kTrial + " --gear-range --trajectory " + extra);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("task_cur.csv:1: column 'joint2_current_A'"), std::string::npos) << r.err;
  const std::string ms = write_temp("task_ms.csv", "time_ms,joint2_position_rad\n0,0\n1000,0.2\n");
  r = run_jointdyn(std::string("arm ") + kTrial + " --simulate --trajectory " + ms + " --duration 0.2");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("task_ms.csv:1: no 'time_s' column"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("column 'time_ms' is not read (did you mean 'time_s'?)"), std::string::npos) << r.err;
  // What `jointdyn excite --out` writes beside the positions is read as before.
  const std::string excite =
      write_temp("task_excite.csv", "time_s,joint2_position_rad,joint2_velocity_rad_s,joint2_acceleration_rad_s2\n0,0,0,0\n1,0.2,0,0\n");
  r = run_jointdyn(std::string("arm ") + kTrial + " --simulate --trajectory " + excite + " --duration 0.2 --sample-rate 1000 --format json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// The task's reference outside joint2's range [-1.91986, 1.91986] rad: the warning --simulate gives,
// in --gear-range's stderr and JSON too.
TEST(ArmTrialFindings, GearRangeWarnsOfAReferenceOutsideTheRange) {
  const RunResult r = run_jointdyn(std::string("arm ") + kTrial + " --gear-range --move joint2=5:1 --format json");
  const std::string w = "joint 'joint2': the reference q_ref = 5 rad is outside its range [-1.91986, 1.91986] rad";
  EXPECT_NE(r.err.find("warning: " + w), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  bool found = false;
  for (const auto& x : j["warnings"]) found = found || x.get<std::string>() == w;
  EXPECT_TRUE(found) << j["warnings"].dump();
  // Every warning printed is in the JSON (the URDF's inertia notes were missing: "warnings": []).
  EXPECT_EQ(j["warnings"].size(), count_of(r.err, "warning: ")) << r.err;
  EXPECT_GE(j["warnings"].size(), 2u);
  // A start outside a range too, as --simulate says it.
  const RunResult q = run_jointdyn(std::string("arm ") + kTrial + " --gear-range --q 0,2.5,0 --move joint2=-1:1 --format json");
  EXPECT_NE(q.err.find("q[2] = 2.5 rad is outside the range [-1.91986, 1.91986] of joint 'joint2'"), std::string::npos) << q.err;
  EXPECT_EQ(json::parse(q.out)["warnings"].size(), count_of(q.err, "warning: ")) << q.err;
}

// design with a task: the same range warning, and its JSON's warnings hold what stderr got (the
// key was missing; the task's tracking verdict went to stderr only).
TEST(ArmTrialFindings, DesignWarnsOfTheRangeAndItsJsonHasWarnings) {
  const RunResult r = run_jointdyn(std::string("design ") + kTrial + " --move joint2=5:1 --format json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const std::string w = "joint 'joint2': the reference q_ref = 5 rad is outside its range [-1.91986, 1.91986] rad";
  EXPECT_NE(r.err.find("warning: " + w), std::string::npos) << r.err;
  const json j = json::parse(r.out);
  ASSERT_TRUE(j.contains("warnings"));
  EXPECT_NE(j["warnings"].dump().find(w), std::string::npos) << j["warnings"].dump();  // after the URDF's notes
  EXPECT_NE(j["warnings"].dump().find("the simulated task ends"), std::string::npos) << j["warnings"].dump();
  EXPECT_EQ(j["warnings"].size(), count_of(r.err, "warning: ") + count_of(r.err, "design: joint ")) << r.err;
}

TEST(ArmTrialFindings, MoveErrorsAreAgainstTheReferenceAndStillJointsAreNotHeld) {
  const RunResult r = run_jointdyn(std::string("arm ") + kTrial +
                                   " --simulate --move joint2=1:1 --duration 1.5 --sample-rate 1000 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  const json& s = j["joints"][1];
  // The step table said 1 (the distance to the end of the move at t = 0); the config's P loop
  // (Kp 100 V/rad) lags the quintic by about 0.31 rad at most.
  EXPECT_EQ(s["coupled"]["max_error_rad"].get<double>(), s["tracking"]["max_error_rad"].get<double>());
  EXPECT_NEAR(s["coupled"]["max_error_rad"].get<double>(), 0.31, 0.02);
  EXPECT_LT(s["independent"]["max_error_rad"].get<double>(), 0.5);
  EXPECT_EQ(j["joints"][0]["reference"]["profile"], "still");
  EXPECT_EQ(s["reference"]["size_rad"].get<double>(), 1.0);
  EXPECT_EQ(j["warnings"].size(), count_of(r.err, "warning: ")) << r.err;
  const RunResult t = run_jointdyn(std::string("arm ") + kTrial + " --simulate --move joint2=1:1 --duration 1.5 --sample-rate 1000");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_EQ(t.out.find("held"), std::string::npos) << "no held joint in this arm:\n" << t.out;
  EXPECT_NE(t.out.find("still"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("step_rad"), std::string::npos) << t.out;
}

// A periodic trajectory (back at its start): its % are of its 0.3 rad peak-to-peak range, not of 0.
TEST(ArmTrialFindings, PeriodicTrajectoryTrackingIsOfItsRange) {
  const std::string task = write_temp("periodic.csv", "time_s,joint2_position_rad\n0,0\n0.25,0.2\n0.5,0\n0.75,-0.1\n1,0\n");
  const RunResult r = run_jointdyn(std::string("arm ") + kTrial + " --simulate --trajectory " + task +
                                   " --duration 1 --sample-rate 1000 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(r.out)["joints"][1];
  EXPECT_EQ(s["reference"]["move_rad"].get<double>(), 0.0);
  EXPECT_NEAR(s["reference"]["size_rad"].get<double>(), 0.3, 1e-15);
  const double e = s["tracking"]["max_error_rad"], pct = s["tracking"]["max_error_pct"];
  EXPECT_NEAR(pct, 100.0 * e / 0.3, 1e-9);
  EXPECT_LT(e, 0.2) << "against the spline, not against where it ends";
  const RunResult t = run_jointdyn(std::string("arm ") + kTrial + " --simulate --trajectory " + task + " --duration 1 --sample-rate 1000");
  EXPECT_NE(t.out.find("0.3 p-p"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("of its peak-to-peak range"), std::string::npos) << t.out;
}

TEST(ArmTrialFindings, PrintConfigListsTheRunsSettingsWithTheirSource) {
  const RunResult r = run_jointdyn(std::string("arm ") + kTrial + " --simulate --move joint2=1:1 --sample-rate 1000 --print-config");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* line : {"simulate.move", "cli (--move)", "simulate.sample_rate_hz", "cli (--sample-rate)",
                           "simulate.duration_s", "simulate.loop_gain_V_per_rad", "simulate.profile"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  EXPECT_NE(r.out.find("arm.joints.joint2.gear_ratio"), std::string::npos) << "the config's keys stay:\n" << r.out;
}

// Arm logs: time going back is refused at its line, as the joint fit's reader does.
TEST(ArmTrialFindings, ArmLogWithTimeGoingBackIsRefusedAtItsLine) {
  std::string csv = "time_s,joint1_position_rad,joint2_position_rad,joint3_position_rad,joint1_torque_Nm,joint2_torque_Nm,joint3_torque_Nm\n";
  for (int k = 0; k < 40; ++k) {
    const double t = k == 20 ? 0.0185 : 0.001 * k;  // line 22 goes back to before line 21's 0.019 s
    csv += std::to_string(t) + "," + std::to_string(0.01 * k) + ",0,0,1,2,3\n";
  }
  const std::string log = write_temp("log_back.csv", csv);
  const RunResult r = run_jointdyn("fit configs/puma560.yaml --data " + log + " --format json");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("log_back.csv:22"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("time goes backwards"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(ArmTrialFindings, ArmJointResistanceGetsThePlausibilityWarning) {
  const std::string cfg = trial_config_with("resistance_ohm: 1.16", "resistance_ohm: 1160", "a_R.yaml");
  const RunResult r = run_jointdyn("arm " + cfg + " --q 0,0,0 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string w = "'arm.joints.joint1.resistance_ohm' = 1160 ohm is above any DC motor winding";
  EXPECT_NE(r.err.find(w), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("a_R.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(json::parse(r.out)["warnings"].dump().find(w), std::string::npos) << r.out;
}

TEST(ArmTrialFindings, MisspelledJointSectionSuggestsTheJointWithout) {
  const std::string cfg = trial_config_with("    joint3: {", "    joint4: {", "a_typo.yaml");
  const RunResult r = run_jointdyn("arm " + cfg + " --q 0,0,0");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("'arm.joints.joint4'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean 'joint3'"), std::string::npos) << r.err;
}

// The JSON of the joint commands carries warnings too (the key was missing in margins and bode).
TEST(ArmTrialFindings, JointCommandsJsonHasWarnings) {
  for (const char* cmd : {"margins configs/paper_joint1.yaml --format json",
                          "bode configs/paper_joint1.yaml --frequencies 1,10 --format json"}) {
    const RunResult r = run_jointdyn(cmd);
    ASSERT_EQ(r.exit_code, 0) << cmd << r.err;
    const json j = json::parse(r.out);
    ASSERT_TRUE(j.contains("warnings")) << cmd;
    EXPECT_EQ(j["warnings"].size(), count_of(r.err, "warning: ")) << cmd;
  }
}

// --help as a new user reads it: where the design keys are, what --vary's values are in, what fit
// --out writes for an arm with a log that works, and one-liners that name the arm's modes.
TEST(ArmTrialFindings, HelpPointsAtTheDocsAndTheWorkingArmExample) {
  const RunResult d = run_jointdyn("design --help");
  EXPECT_EQ(d.out.find("design_config.hpp"), std::string::npos) << "a source header is no documentation";
  EXPECT_NE(d.out.find("configs/\nREADME.md, \"design:\""), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("B [N m s/rad]"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("--vary n=5,10,20,50"), std::string::npos) << d.out;
  const RunResult f = run_jointdyn("fit --help");
  EXPECT_NE(f.out.find("for a rigid-body arm JSON"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find("jointdyn fit configs/puma560_re40.yaml --data log.csv --out re40_fit.json --arm-config "
                       "re40_identified.yaml  # exit 0"), std::string::npos) << f.out;
  const RunResult top = run_jointdyn("--help");
  for (const char* w : {"--simulate", "--gear-range", "an arm's base parameters", "an arm's identification"})
    EXPECT_NE(top.out.find(w), std::string::npos) << w << "\n" << top.out;
}

}  // namespace
}  // namespace jointdyn::test

namespace jointdyn::test {
namespace {

// A non-finite --q value names the joint and what it got, with a --q of the arm's length.
TEST(CliArmTrialFindings, NonFiniteQNamesTheJointAndGivesAnExample) {
  const RunResult r = run_jointdyn("arm configs/puma560.yaml --q 0,nan,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--q: value 2 (joint 2 from the base) is nan; expected a finite number, e.g. --q 0,0.3,-0.5"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace jointdyn::test
