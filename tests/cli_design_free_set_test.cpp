// tests/cli_design_free_set_test.cpp: `jointdyn design`'s first lines (what is free, with its box and
// origin; what is fixed, at which value and from where; issue 22 item 8) and the trial's nits: n at an
// end of its drive's gear interval is named as such (not as the --vary box), a PID under a peak
// objective (Kv = inf) is warned about, an arm without drive data says gravity is unchecked, and the
// gear interval is printed with the table's 6 significant digits.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using Json = nlohmann::json;

std::string line_with(const std::string& text, const std::string& start) {
  const size_t p = text.find(start);
  if (p == std::string::npos) return "";
  return text.substr(p, text.find('\n', p) - p);
}

TEST(CliDesignFreeSet, TheTableStartsWithTheFreeAndFixedLines) {
  const auto r = run_jointdyn("design tests/data/design_geared.yaml --vary n=1:100 --vary Kp=0.1:100 --objective crossover");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string head = "jointdyn design: tests/data/design_geared.yaml\n"
                           "  free        n in [1, 100] (cli (--vary)), Kp in [0.1, 100] V/rad (cli (--vary))\n"
                           "  fixed       B = 0.002 N m s/rad (tests/data/design_geared.yaml:7:";
  EXPECT_EQ(r.out.rfind(head, 0), 0u) << r.out;
  // The same joint with n and Kp named in its design: section: the same design, digit for digit.
  const auto f = run_jointdyn("design tests/data/design_geared_vary.yaml --format json");
  const auto c = run_jointdyn("design tests/data/design_geared.yaml --vary n=1:100 --vary Kp=0.1:100 --objective crossover "
                              "--format json");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const Json jf = Json::parse(f.out), jc = Json::parse(c.out);
  EXPECT_EQ(jf["joints"][0]["design"], jc["joints"][0]["design"]);
  EXPECT_EQ(jf["joints"][0]["objective"], jc["joints"][0]["objective"]);
  EXPECT_EQ(jc["joints"][0]["design"]["B"], 0.002);
  ASSERT_EQ(jf["free"].size(), 2u);
  EXPECT_EQ(jf["free"][1]["name"], "Kp");
  EXPECT_EQ(jf["fixed"][0]["name"], "B");
  // --print-config: the default B's entry says it is no longer free, and why.
  const auto p = run_jointdyn("design tests/data/design_geared.yaml --vary n=1:100 --print-config");
  EXPECT_NE(p.out.find("design.vary.B = fixed (not named)"), std::string::npos) << p.out;
  EXPECT_NE(p.out.find("# cli (--vary): the named variables are the free set"), std::string::npos) << p.out;
}

// The trial: the shoulder's n lands on the lower end of its drive's gear interval for the task, set by
// the holding current; the table says so (not "widen --vary n"), and prints the interval in 6 digits.
TEST(CliDesignFreeSet, NAtTheDrivesIntervalEndNamesTheLimitAndShortDigits) {
  const auto r = run_jointdyn("design configs/puma560_re40.yaml --vary n=1:500 --rate 1000 --move joint2=1:1 --joint joint2");
  ASSERT_NE(r.exit_code, 2) << r.err;
  const std::string bound = line_with(r.out, "  at bound    n = ");
  EXPECT_NE(bound.find("lower end of its drive's gear range for the task, which the drive's holding_current limit sets"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(bound.find("widen --vary n"), std::string::npos) << bound;
  const std::string design = line_with(r.out, "  design      ");
  EXPECT_TRUE(std::regex_search(design, std::regex(R"(n = 194\.87\d* \(in \[194\.87\d*, 369\.\d*\]\))"))) << design;
  EXPECT_FALSE(std::regex_search(design, std::regex(R"(\d\.\d{7,})"))) << design;  // no 17-digit numbers
  EXPECT_EQ(line_with(r.out, "  free        "), "  free        n in [1, 500] (cli (--vary))") << r.out;
  // One joint of an arm designed (--joint): its fixed line still names it.
  EXPECT_EQ(line_with(r.out, "  fixed       ").rfind("  fixed       joint2: B = 0.0015 N m s/rad (n Bm + Bl/n with Bm = ", 0),
            0u)
      << r.out;
}

TEST(CliDesignFreeSet, PidUnderAPeakObjectiveWarnsOfTheInfiniteKv) {
  const auto r = run_jointdyn("design configs/puma560_re40_pid.yaml --vary Kp=10:1000 --joint joint1");
  ASSERT_NE(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("warning: the objective peak:paper ranks by the velocity constant Kv, but the PID's integrator "
                       "(joint joint1) makes the loop type 2"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("use --objective crossover"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find(" 1/s (a type-2 loop: the PID's integrator makes |G(jw)| w grow without bound"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("figures     Kv = inf 1/s"), std::string::npos) << r.out;
  // The crossover objective ranks a PID: no warning; JSON carries the warnings of a run.
  const auto c = run_jointdyn("design configs/puma560_re40_pid.yaml --vary Kp=10:1000 --joint joint1 --objective crossover "
                              "--format json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.err.find("type 2"), std::string::npos) << c.err;
  // (the URDF's two notes on its non-physical links come first, as `margins` and `arm` print them)
  const auto not_urdf = [](const Json& all) {
    Json w = Json::array();
    for (const auto& x : all)
      if (x.get<std::string>().find("puma560.urdf") == std::string::npos) w.push_back(x);
    return w;
  };
  EXPECT_TRUE(not_urdf(Json::parse(c.out)["warnings"]).empty()) << c.out;
  const auto j = run_jointdyn("design configs/puma560_re40_pid.yaml --vary Kp=10:1000 --joint joint1 --format json");
  const Json w = not_urdf(Json::parse(j.out)["warnings"]);
  ASSERT_EQ(w.size(), 1u) << j.out;
  EXPECT_NE(w[0].get<std::string>().find("type 2"), std::string::npos) << w[0];
}

TEST(CliDesignFreeSet, AnArmWithoutDriveDataSaysGravityIsUnchecked) {
  const auto r = run_jointdyn("design configs/puma560.yaml --joint joint2");
  ASSERT_NE(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("no joint has drive data (supply_voltage_V, peak_current_A, continuous_current_A, "
                       "max_motor_speed_rad_s): the design is each joint's linear loop at the pose only; holding the "
                       "links against gravity and the drive's limits are unchecked"),
            std::string::npos)
      << r.err;
  const auto d = run_jointdyn("design configs/puma560_re40.yaml --joint joint2");  // drive data: no such warning
  EXPECT_EQ(d.err.find("no joint has drive data"), std::string::npos) << d.err;
}

}  // namespace
}  // namespace jointdyn::test
