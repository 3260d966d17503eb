// tests/cli_report_design_test.cpp: `jointdyn report` takes the design settings `jointdyn design`
// takes (--objective, --rate, --feedforward) and designs the same joint to the same numbers; on an
// arm identification page, which has no design, they are refused (exit 2).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using Json = nlohmann::json;

TEST(CliReportDesign, ObjectiveAndRateDesignAsTheDesignCommand) {
  const std::string dir = temp_dir();
  const auto r = run_jointdyn("report configs/paper_joint1.yaml --objective crossover --rate 1000 --out " + dir +
                              "/r.html --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = run_jointdyn("design configs/paper_joint1.yaml --objective crossover --rate 1000 --format json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const Json rj = Json::parse(r.out)["joints"][0]["design"], dj = Json::parse(d.out)["joints"][0];
  EXPECT_EQ(rj["objective"]["name"], "crossover");
  EXPECT_EQ(rj["design"], dj["design"]);
  EXPECT_EQ(rj["objective"]["value"], dj["objective"]["value"]);
  // Without --rate the continuous loop designs to another crossover.
  const auto c = run_jointdyn("report configs/paper_joint1.yaml --objective crossover --out " + dir + "/c.html --format json");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(Json::parse(c.out)["joints"][0]["design"]["objective"]["value"], rj["objective"]["value"]);
}

TEST(CliReportDesign, DesignFlagsOnAnArmIdentificationPageAreRefused) {
  const std::string dir = temp_dir();
  for (const char* flag : {"--objective crossover", "--rate 1000", "--feedforward gravity"}) {
    const auto r = run_jointdyn(std::string("report configs/puma560.yaml --data datasets/paper_joint1_step.csv ") + flag +
                                " --out " + dir + "/a.html");
    EXPECT_EQ(r.exit_code, 2) << flag << "\n" << r.err;
    EXPECT_NE(r.err.find("an arm identification page has no design"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace jointdyn::test
