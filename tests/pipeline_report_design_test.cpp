// tests/pipeline_report_design_test.cpp: `jointdyn report` designs as `jointdyn design` does
// (pipeline::run_design over the same inputs): with a task on a rigid-body arm with drive data a
// varied n is searched inside each joint's gear interval, and --objective, --rate and --feedforward
// reach the design; the report's design is the design command's, bit for bit.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "pipeline/design_prep.hpp"
#include "pipeline/report.hpp"

namespace jointdyn::pipeline {
namespace {

TEST(ReportDesign, NarrowsNToTheDrivesIntervalAndMatchesTheDesignCommand) {
  ReportRequest q;
  q.config = "configs/puma560_re40.yaml";
  q.vary = {"n=1:500"};
  q.moves = {"joint2=1:1"};
  q.objective = "crossover";
  q.rate.rate_hz = 1000.0;
  q.feedforward = "gravity";
  q.bode_points = 20;
  const ReportRun run = run_report(q);
  EXPECT_EQ(run.model.analysis.sample_rate_hz, 1000.0);
  DesignSettingsArgs a;
  a.config = q.config;
  a.vary = q.vary;
  a.objective = q.objective;
  a.rate = q.rate;
  a.drive.task.moves = q.moves;
  a.drive.feedforward = q.feedforward;
  const DesignOutcome d = run_design(design_inputs(a));
  ASSERT_EQ(run.joints.size(), 3u);
  ASSERT_EQ(d.run.joints.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const ReportJoint& j = run.joints[i];
    SCOPED_TRACE(j.name);
    const double n = j.design.summary.joint.gear_ratio;
    const double lo = j.drive["gear_ratio_min"].get<double>(), hi = j.drive["gear_ratio_max"].get<double>();
    EXPECT_EQ(j.design.summary.objective_name, "crossover");
    EXPECT_GT(lo, 1.0);  // the drive narrows the --vary box
    EXPECT_GE(n, lo * (1 - 1e-12));
    EXPECT_LE(n, hi * (1 + 1e-12));
    EXPECT_NEAR(j.drive["n_searched"]["lo"].get<double>(), lo, 1e-9 * lo);
    EXPECT_EQ(j.drive["n_searched"]["vary_hi"], 500.0);
    EXPECT_EQ(j.design.summary.x, d.run.joints[i].summary.x);  // the design command's, bitwise
  }
  ASSERT_TRUE(run.certified.has_value());
  EXPECT_EQ(*run.certified, *d.certified);
}

TEST(ReportDesign, FeedforwardWithoutATaskIsRefused) {
  ReportRequest q;
  q.config = "configs/puma560_re40.yaml";
  q.feedforward = "gravity";
  EXPECT_THROW(run_report(q), InputError);
  q.feedforward = "gravty";  // a typo with a task: refused as design refuses it
  q.moves = {"joint2=1:1"};
  try {
    run_report(q);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'gravity'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace jointdyn::pipeline
