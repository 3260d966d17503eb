// tests/cli_arm_drive_test.cpp: `jointdyn arm` with drive data end to end (the issue-22 trial,
// configs/puma560_re40.yaml): --simulate with --move and --units rpm, its JSON drive block and
// warnings; --gear-range feasible (exit 0) and a task no ratio can do (exit 1 naming the limit);
// flags refused where they do not belong (exit 2).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

const std::string kTrial = "arm configs/puma560_re40.yaml";

TEST(CliArmDrive, SimulatedMovesReportTheDriveAndTracking) {
  const RunResult r = run_jointdyn(kTrial + " --simulate --move joint2=1:1 --duration 1.2 --sample-rate 1000 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& d = j["joints"][1]["drive"];
  EXPECT_LE(d["peak_voltage_V"].get<double>(), 48.0 + 1e-9);
  EXPECT_LE(d["peak_current_A"].get<double>(), 10.0 + 1e-9);
  EXPECT_GT(d["rms_current_A"].get<double>(), 0.0);
  EXPECT_GT(d["peak_motor_speed_rad_s"].get<double>(), 300.0);  // n = 300, 1.875 rad/s peak less the lag
  EXPECT_EQ(d["limits"]["continuous_current_A"], 3.0);
  EXPECT_EQ(j["joints"][1]["reference"]["profile"], "minimum-jerk");
  EXPECT_TRUE(j["joints"][1]["tracking"]["end_error_pct"].is_number());
  const RunResult t = run_jointdyn(kTrial + " --simulate --move joint2=1:1 --duration 1.2 --units rpm");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("max_speed_rpm"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("tracking"), std::string::npos) << t.out;
}

TEST(CliArmDrive, RatingsExceededAreWarnedWithJointAndTime) {
  // Kp 250 on 0.5 rad asks 125 V: the amplifier limits, and the unchecked plain PUMA says so.
  const RunResult r = run_jointdyn(kTrial + " --simulate --step joint2=0.5 --loop-gain 250 --duration 0.5 --gravity off");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: joint 'joint2': the amplifier limits the loop"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("supply_voltage_V = 48 V"), std::string::npos) << r.err;
  const RunResult p = run_jointdyn("arm configs/puma560.yaml --simulate --step joint2=0.5 --duration 0.2");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_NE(p.out.find("supply_voltage_V, peak_current_A, continuous_current_A, max_motor_speed_rad_s not given, unchecked"),
            std::string::npos)
      << p.out;
}

TEST(CliArmDrive, GearRangeFeasibleAndInfeasible) {
  const RunResult ok = run_jointdyn(kTrial + " --gear-range --move joint1=1:1 --move joint2=1:1 --move joint3=1:1 --format json");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["feasible"], true);
  EXPECT_EQ(j["joints"][1]["binding_min"], "holding_current");
  EXPECT_EQ(j["joints"][1]["binding_max"], "voltage");
  EXPECT_LT(j["joints"][1]["gear_ratio_min"].get<double>(), 300.0);
  const RunResult no = run_jointdyn(kTrial + " --gear-range --move joint2=1:0.1");
  EXPECT_EQ(no.exit_code, 1) << no.err;
  EXPECT_NE(no.err.find("error: joint joint2: no gear ratio meets every limit"), std::string::npos) << no.err;
  EXPECT_NE(no.err.find("peak_current"), std::string::npos) << no.err;
}

// design on the trial arm with a task: each joint's JSON has its drive block at the designed n;
// a free n that leaves the shoulder unable to hold the arm exits 1 naming the joint and the limit.
TEST(CliArmDrive, DesignChecksTheDesignedRatiosAgainstTheDrive) {
  const std::string task = " --move joint1=1:1 --move joint2=1:1 --move joint3=1:1 --format json";
  const RunResult fixed = run_jointdyn("design configs/puma560_re40.yaml --rate 1000 --tracking-tolerance 2" + task);
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  const auto j = nlohmann::json::parse(fixed.out);
  const auto& d = j["joints"][1]["drive"];
  EXPECT_EQ(d["gear_ratio"], 300.0);
  EXPECT_EQ(d["inside"], true);
  EXPECT_EQ(j["certified"], true);
  EXPECT_EQ(j["joints"][1]["certified"], true);
  EXPECT_TRUE(d["simulated"]["end_error_pct"].is_number());
  // The default 1 %: the shoulder's P loop sags 1.5 % under gravity, not certified (exit 1).
  const RunResult strict = run_jointdyn("design configs/puma560_re40.yaml --rate 1000" + task);
  EXPECT_EQ(strict.exit_code, 1) << strict.err;
  EXPECT_EQ(nlohmann::json::parse(strict.out)["certified"], false);
  EXPECT_NE(strict.err.find("joint joint2: the simulated task ends"), std::string::npos) << strict.err;
  for (const char* k : {"gear_ratio_min", "gear_ratio_max", "binding_min", "binding_max", "voltage_headroom", "peak_current_A",
                        "rms_current_A", "peak_voltage_V", "peak_motor_speed_rad_s", "holding_current_A"})
    EXPECT_TRUE(d.contains(k)) << k;
  // A free n is searched inside each joint's drive range (the table's first lines say which), so no
  // designed n falls outside it; a box below the shoulder's range exits 1 naming holding_current.
  const RunResult free = run_jointdyn("design configs/puma560_re40.yaml --vary B=1e-5:10 --vary n=1:500 --rate 1000" + task);
  const auto fj = nlohmann::json::parse(free.out);
  for (const auto& jj : fj["joints"]) EXPECT_EQ(jj["drive"]["inside"], true) << jj["name"];
  EXPECT_EQ(free.err.find("is below the drive's range"), std::string::npos) << free.err;
  const RunResult table = run_jointdyn("design configs/puma560_re40.yaml --vary n=1:500 --rate 1000 --move joint2=1:1");
  // After the free and fixed lines (n free; B, Kp fixed per joint).
  EXPECT_EQ(table.out.find("jointdyn design: configs/puma560_re40.yaml\n  free        n in [1, 500] (cli (--vary))\n"
                           "  fixed       joint1: B = "), 0u) << table.out;
  EXPECT_NE(table.out.find("V/rad (configs/puma560_re40.yaml:28:35)\n  n of joint1 searched in ["), std::string::npos)
      << table.out;
  const RunResult low = run_jointdyn("design configs/puma560_re40.yaml --vary n=1:20 --joint joint2" + task);
  EXPECT_EQ(low.exit_code, 1) << low.err;
  EXPECT_NE(low.err.find("design: joint joint2: no gear ratio in the --vary n box [1, 20] meets every limit"), std::string::npos)
      << low.err;
  EXPECT_NE(low.err.find("holding_current"), std::string::npos) << low.err;
  EXPECT_EQ(run_jointdyn("design configs/paper_joint1.yaml --move joint=1:1").exit_code, 2);
}

// report --move on the trial arm: per joint the speed-torque plane and the current over the task
// (the design's certificate run), and the drive block in its JSON; a joint config is refused.
TEST(CliArmDrive, ReportShowsTheSpeedTorquePlaneOfEachJoint) {
  const std::string html = write_temp("drive_report.html", "");
  const RunResult r = run_jointdyn("report configs/puma560_re40.yaml --move joint2=1:1 --out " + html + " --format json -q");
  // The P loop sags 1.48 % of the move under gravity: not certified, as `design --move` says, and the
  // page and the JSON say so (exit 1: the page is written).
  ASSERT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["certified"], false);
  ASSERT_GE(j["warnings"].size(), 2u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("NOT certified"), std::string::npos);
  EXPECT_NE(j["warnings"][1].get<std::string>().find("1.48 % of the move"), std::string::npos) << j["warnings"][1];
  const auto& d = j["joints"][1]["drive"];
  EXPECT_EQ(d["gear_ratio"], 300.0);
  EXPECT_LE(d["simulated"]["peak_current_A"].get<double>(), 10.0 + 1e-9);
  EXPECT_TRUE(d["certified"].is_boolean());
  const std::string page = slurp(html);
  for (const char* id : {"speed-torque-joint1", "speed-torque-joint2", "task-current-joint2"})
    EXPECT_NE(page.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_NE(page.find("supply +48 V"), std::string::npos);
  EXPECT_NE(page.find("NOT certified"), std::string::npos);
  EXPECT_EQ(run_jointdyn("report configs/paper_joint1.yaml --move joint=1:1 --out " + html).exit_code, 2);
}

// A joint config's implausible drive key loads with a warning naming its line (every command that
// reads a joint config through load_with_overrides).
TEST(CliArmDrive, ImplausibleDriveKeyWarnsOnStderr) {
  const std::string p = write_temp("rpm.yaml", "joint:\n  inertia_kg_m2: 0.001\n  resistance_ohm: 2.5\n  inductance_H: 0.004\n"
                                               "  torque_constant_Nm_per_A: 0.1\n  back_emf_V_s_per_rad: 0.1\n"
                                               "  max_motor_speed_rad_s: 12000\n");
  const RunResult r = run_jointdyn("margins " + p);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("rpm.yaml:7:26: 'joint.max_motor_speed_rad_s' = 12000 rad/s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is it in rpm?"), std::string::npos) << r.err;
}

TEST(CliArmDrive, MisplacedFlagsExit2) {
  EXPECT_EQ(run_jointdyn(kTrial + " --gear-range --move joint2=1:1 --loop-gain 5").exit_code, 2);
  EXPECT_EQ(run_jointdyn(kTrial + " --q 0,0,0 --voltage-headroom 0.2").exit_code, 2);
  const RunResult u = run_jointdyn(kTrial + " --simulate --step joint2=0.1 --units deg");
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_NE(u.err.find("angles, times and frequencies stay SI"), std::string::npos) << u.err;
  const RunResult m = run_jointdyn(kTrial + " --simulate --move joint2=1");
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_NE(m.err.find("expected JOINT=DELTA_RAD:DURATION_S"), std::string::npos) << m.err;
  EXPECT_EQ(run_jointdyn(kTrial + " --simulate --step joint2=0.1 --profile trapezoid").exit_code, 2);
  EXPECT_EQ(run_jointdyn(kTrial + " --gear-range --step joint2=0.1").exit_code, 2);
}

}  // namespace
}  // namespace jointdyn::test
