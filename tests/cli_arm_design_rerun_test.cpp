// tests/cli_arm_design_rerun_test.cpp: issue 22 item 6, "the designed arm is written by design --out
// D.yaml with its controller and drive, so that `arm D.yaml --simulate` with the same task reproduces
// the certificate's run". The written arm carries the loop the design was made for (its rate as
// analysis.sample_rate_hz, the task run's feed-forward as arm.feedforward), its header the command
// that reruns the task, and that command gives the certificate's drive figures to the last digit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

TEST(CliArmDesignRerun, WrittenArmRerunsTheCertificatesTask) {
  const std::string dir = temp_dir();
  const std::string out = dir + "/designed.yaml";
  const std::string task = " --move joint1=1:1 --move joint2=1:1 --move joint3=1:1";
  const RunResult d = run_jointdyn("design configs/puma560_re40.yaml --rate 1000 --tracking-tolerance 2 --feedforward gravity" +
                                   task + " --out " + out + " --format json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const auto dj = nlohmann::json::parse(d.out);
  ASSERT_EQ(dj["certified"], true);
  const std::string yaml = slurp(out);
  EXPECT_NE(yaml.find("sample_rate_hz: 1000"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("feedforward: gravity"), std::string::npos) << yaml;
  const std::string tag = "# Rerun the certificate's task with: jointdyn ";
  const auto at = yaml.find(tag);
  ASSERT_NE(at, std::string::npos) << yaml;
  const std::string command = yaml.substr(at + tag.size(), yaml.find('\n', at) - at - tag.size());
  EXPECT_EQ(command, "arm " + out + " --simulate" + task + " --duration 1.5");
  // The header's command, no rate or feed-forward flag: the file supplies both.
  const RunResult s = run_jointdyn(command + " --format json");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const auto sj = nlohmann::json::parse(s.out);
  EXPECT_EQ(sj["sample_rate_hz"], 1000.0);
  EXPECT_EQ(sj["feedforward"], "gravity");
  for (size_t i = 0; i < 3; ++i) {
    const auto& cert = dj["joints"][i]["drive"]["simulated"];
    const auto& run = sj["joints"][i];
    for (const char* k : {"peak_voltage_V", "peak_current_A", "rms_current_A", "peak_motor_speed_rad_s"})
      EXPECT_EQ(run["drive"][k].get<double>(), cert[k].get<double>()) << "joint " << i << " " << k;
    EXPECT_EQ(run["tracking"]["end_error_rad"].get<double>(), cert["end_error_rad"].get<double>()) << i;
  }
  // The same command without the file's loop (an explicit continuous loop, no feed-forward) is a
  // different run: the keys are what made it the certificate's.
  const RunResult c = run_jointdyn(command + " --sample-rate 0 --feedforward none --format json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(nlohmann::json::parse(c.out)["joints"][1]["drive"]["peak_current_A"].get<double>(),
            dj["joints"][1]["drive"]["simulated"]["peak_current_A"].get<double>());
  // design of the written arm reads its rate back: the same margins as the --rate 1000 design.
  const RunResult again = run_jointdyn("design " + out + task + " --tracking-tolerance 2 --format json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto aj = nlohmann::json::parse(again.out);
  EXPECT_EQ(aj["joints"][1]["drive"]["simulated"]["peak_current_A"], dj["joints"][1]["drive"]["simulated"]["peak_current_A"]);
  std::filesystem::remove_all(dir);
}

TEST(CliArmDesignRerun, ArmConfigAnalysisSectionSetsTheDesignRate) {
  // analysis.sample_rate_hz in a rigid-body arm config is the loop design analyses (it was ignored).
  const std::string dir = temp_dir();
  const std::string cfg = dir + "/arm.yaml";
  std::string y = slurp("configs/puma560_re40.yaml");
  const auto u = y.find("urdf: puma560.urdf");
  ASSERT_NE(u, std::string::npos);
  y.replace(u, std::string("urdf: puma560.urdf").size(),
            "urdf: " + std::filesystem::absolute("configs/puma560.urdf").string());
  y += "analysis:\n  sample_rate_hz: 1000\n";
  std::ofstream(cfg) << y;
  const RunResult file = run_jointdyn("design " + cfg + " --joint joint2 --format json");
  const RunResult flag = run_jointdyn("design configs/puma560_re40.yaml --rate 1000 --joint joint2 --format json");
  ASSERT_EQ(file.exit_code, flag.exit_code) << file.err;
  const auto fj = nlohmann::json::parse(file.out), gj = nlohmann::json::parse(flag.out);
  EXPECT_EQ(fj["joints"][0]["margins"]["gm_db"], gj["joints"][0]["margins"]["gm_db"]) << file.out;
  EXPECT_EQ(fj["joints"][0]["margins"]["pm_deg"], gj["joints"][0]["margins"]["pm_deg"]);
  // and not the continuous loop's (56.1 dB against 47.4 at 1 kHz, on the trial's joint2)
  const RunResult cont = run_jointdyn("design configs/puma560_re40.yaml --joint joint2 --format json");
  EXPECT_GT(nlohmann::json::parse(cont.out)["joints"][0]["margins"]["gm_db"].get<double>(),
            fj["joints"][0]["margins"]["gm_db"].get<double>() + 0.3);
  std::filesystem::remove_all(dir);
}

// Certified means the margins hold over the workspace (issue 22 item 6), not at the nominal pose
// only: Kp = 135 on the trial's joint1 keeps PM 46.9 deg at the nominal pose but 44.7 at its worst
// (a new-user trial got "certified" there). --robust workspace designs for every pose and is.
TEST(CliArmDesignRerun, CertifiedOnlyWhenTheWorstPoseKeepsTheMargins) {
  const std::string args = "design configs/puma560_re40.yaml --set joint1.Kp=135 --joint joint1 --vary n=120,121 "
                           "--move joint1=1:1 --tracking-tolerance 50";
  const RunResult r = run_jointdyn(args + " --format json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["certified"], false);
  EXPECT_EQ(j["joints"][0]["certified"], false);
  const auto& w = j["joints"][0]["workspace_margins"];
  EXPECT_EQ(w["margins_met"], false);
  EXPECT_GT(j["joints"][0]["margins"]["pm_deg"].get<double>(), 45.0);  // the nominal pose's
  EXPECT_NE(r.err.find("joint joint1: the margins hold at the nominal pose but not over the workspace: worst PM 44.68 "
                       "deg (min 45) at q = [0, -0.004689, -1.566] rad; design --robust workspace designs for every pose"),
            std::string::npos)
      << r.err;
  const RunResult t = run_jointdyn(args);
  EXPECT_NE(t.out.find("\ncertified   NO: 1 reason"), std::string::npos) << t.out;
  const RunResult robust = run_jointdyn(args + " --robust workspace");
  EXPECT_EQ(robust.exit_code, 0) << robust.err;
  EXPECT_NE(robust.out.find("\ncertified   yes: the margins hold over the workspace"), std::string::npos) << robust.out;
  // The report on the same joint: its margins verdict is the worst pose's.
  const RunResult rep = run_jointdyn("report configs/puma560_re40.yaml --set joint1.Kp=135 --out " + temp_dir() + "/r.html");
  EXPECT_NE((rep.out + rep.err).find("Stability margins met? NOT met"), std::string::npos) << rep.out << rep.err;
}

}  // namespace
}  // namespace jointdyn::test
