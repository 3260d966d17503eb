// tests/pipeline_design_drive_test.cpp: design with drive data and a task (issue 22 item 5, "the
// optimum lies inside it"): pipeline::run_design searches each joint's n only inside its drive's
// gear interval for the task (within the --vary n box), and a box that misses it is refused
// (exit 1) naming the limit and by how much, with the design at the closest n.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/design_prep.hpp"

namespace jointdyn::pipeline {
namespace {

const char* kTrial = "configs/puma560_re40.yaml";

DesignSettingsArgs trial(const std::string& vary_n) {
  DesignSettingsArgs a;
  a.config = kTrial;
  a.vary = {"n=" + vary_n};
  a.rate.rate_hz = 1000.0;
  a.drive.task.moves = {"joint1=1:1", "joint2=1:1", "joint3=1:1"};
  a.tracking_tolerance_pct = 2.0;
  return a;
}

// The trial with --vary n=1:500: every joint's designed n inside the interval its drive
// allows (the certificate's own check, gear_ratio_min/max over the full search), and the searched
// range is that interval (the box does not bind: 1 and 500 are outside every joint's interval).
TEST(DesignDrive, TrialDesignsEveryNInsideItsInterval) {
  const DesignInputs in = design_inputs(trial("1:500"));
  const DesignOutcome o = run_design(in);
  ASSERT_EQ(o.run.joints.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const io::Json& j = o.json["joints"][i];
    const io::Json& d = j["drive"];
    const double n = o.run.joints[i].summary.joint.gear_ratio, lo = d["gear_ratio_min"].get<double>(),
                 hi = d["gear_ratio_max"].get<double>();
    SCOPED_TRACE(o.run.joints[i].problem.name);
    EXPECT_TRUE(o.run.joints[i].summary.ok()) << o.run.joints[i].summary.message;
    EXPECT_GE(n, lo * (1 - 1e-12));
    EXPECT_LE(n, hi * (1 + 1e-12));
    EXPECT_EQ(d["inside"], true);
    EXPECT_NEAR(d["n_searched"]["lo"].get<double>(), lo, 1e-9 * lo);
    EXPECT_NEAR(d["n_searched"]["hi"].get<double>(), hi, 1e-9 * hi);
    EXPECT_EQ(d["n_searched"]["vary_hi"], 500.0);
    EXPECT_GT(lo, 1.0);
    EXPECT_LT(hi, 500.0);
  }
  EXPECT_NE(o.search_text.find("n of joint2 searched in ["), std::string::npos) << o.search_text;
  EXPECT_NE(o.search_text.find("holding_current sets the lower end"), std::string::npos) << o.search_text;
  for (const auto& e : o.drive_errors) EXPECT_EQ(e.find("below the drive's range"), std::string::npos) << e;
}

// n in [1, 20] cannot hold the shoulder (holding needs n >= about 190 with 3 A continuous): refused
// naming holding_current and its excess, designed at the closest n (20, the box's end), exit 1.
TEST(DesignDrive, ABoxMissingTheIntervalNamesTheLimitAndDesignsTheClosest) {
  DesignSettingsArgs a = trial("1:20");
  a.joint = "joint2";
  const DesignOutcome o = run_design(design_inputs(a));
  EXPECT_FALSE(o.all_ok);
  ASSERT_FALSE(o.drive_errors.empty());
  const std::string& e = o.drive_errors.front();
  EXPECT_NE(e.find("joint joint2: no gear ratio in the --vary n box [1, 20] meets every limit"), std::string::npos) << e;
  EXPECT_NE(e.find("holding_current"), std::string::npos) << e;
  EXPECT_NE(e.find("closest n = 20"), std::string::npos) << e;
  ASSERT_EQ(o.run.joints.size(), 1u);
  EXPECT_NEAR(o.run.joints[0].summary.joint.gear_ratio, 20.0, 1e-6);
  EXPECT_EQ(o.json["joints"][0]["certified"], false);
  EXPECT_EQ(o.json["joints"][0]["drive"]["n_searched"]["inside"], false);
  EXPECT_EQ(o.certified, false);
}

}  // namespace
}  // namespace jointdyn::pipeline
