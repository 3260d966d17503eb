// tests/pipeline_design_free_set_test.cpp: what a design leaves free (issue 22 item 8). One rule for
// every front end: the variables named (--vary, the design: section) are exactly the free set, the
// rest stay at their config values; none named: B alone. Named on the command line or in the file,
// the same free set gives the same design, bit for bit; the free and fixed lists say so.
#include <gtest/gtest.h>

#include <string>

#include "pipeline/design_prep.hpp"
#include "pipeline/design_prep_variables.hpp"

namespace jointdyn::pipeline {
namespace {

std::vector<std::string> names(const io::DesignSettings& ds) {
  std::vector<std::string> v;
  for (const auto& x : ds.variables) v.push_back(x.name);
  return v;
}

DesignSettingsArgs cli_named() {
  DesignSettingsArgs a;
  a.config = "tests/data/design_geared.yaml";
  a.vary = {"Kp=0.1:100", "n=1:100"};
  a.objective = "crossover";
  return a;
}

TEST(DesignFreeSet, CliVaryAndTheDesignSectionGiveTheSameFreeSetAndTheSameDesign) {
  const DesignInputs cli = design_inputs(cli_named());
  DesignSettingsArgs f;
  f.config = "tests/data/design_geared_vary.yaml";
  const DesignInputs file = design_inputs(f);
  // B is not free beside n and Kp (it was, on the command line only, before the one rule).
  EXPECT_EQ(names(cli.ds), (std::vector<std::string>{"n", "Kp"}));
  EXPECT_EQ(names(file.ds), names(cli.ds));
  for (size_t i = 0; i < cli.ds.variables.size(); ++i) {
    EXPECT_EQ(cli.ds.variables[i].lo, file.ds.variables[i].lo);
    EXPECT_EQ(cli.ds.variables[i].hi, file.ds.variables[i].hi);
  }
  const DesignOutcome a = run_design(cli), b = run_design(file);
  ASSERT_EQ(a.run.joints.size(), 1u);
  ASSERT_EQ(b.run.joints.size(), 1u);
  const design::DesignSummary &sa = a.run.joints[0].summary, &sb = b.run.joints[0].summary;
  ASSERT_TRUE(sa.ok()) << sa.message;
  ASSERT_EQ(sa.x.size(), 2u);
  EXPECT_EQ(sa.x, sb.x);  // bitwise
  EXPECT_EQ(sa.objective, sb.objective);
  EXPECT_EQ(sa.evaluations, sb.evaluations);
  EXPECT_EQ(sa.joint.total_damping_Nms_per_rad, 0.002);  // B stayed at the config's value
  EXPECT_EQ(sb.joint.total_damping_Nms_per_rad, 0.002);
  // The free and fixed lists: n and Kp free with their boxes and origins, B and nothing else fixed.
  ASSERT_EQ(a.json["free"].size(), 2u);
  EXPECT_EQ(a.json["free"][0]["name"], "n");
  EXPECT_EQ(a.json["free"][0]["hi"], 100.0);
  EXPECT_EQ(a.json["free"][1]["from"], "cli (--vary)");
  EXPECT_EQ(b.json["free"][1]["from"].get<std::string>().rfind("tests/data/design_geared_vary.yaml:17:", 0), 0u)
      << b.json["free"][1];
  ASSERT_EQ(a.json["fixed"].size(), 1u);  // a P controller: B only (n and Kp are free)
  EXPECT_EQ(a.json["fixed"][0]["name"], "B");
  EXPECT_EQ(a.json["fixed"][0]["value"], 0.002);
  EXPECT_EQ(a.json["fixed"][0]["from"].get<std::string>().rfind("tests/data/design_geared.yaml:7:", 0), 0u)
      << a.json["fixed"][0];
  ASSERT_EQ(b.json["fixed"].size(), 1u);
  EXPECT_EQ(b.json["fixed"][0]["value"], 0.002);
}

TEST(DesignFreeSet, NothingNamedFreesTheDefaultSetAndFixesNAndKpWithTheirOrigins) {
  DesignSettingsArgs a;
  a.config = "tests/data/design_geared.yaml";
  a.set = {"Kp=7"};
  const DesignInputs in = design_inputs(a);
  EXPECT_EQ(names(in.ds), std::vector<std::string>{"B"});
  EXPECT_FALSE(in.ds.variables_named);
  const DesignFreeSet s = design_free_set(in);
  ASSERT_EQ(s.fixed.size(), 2u);
  EXPECT_EQ(s.fixed[0].name, "n");
  EXPECT_EQ(s.fixed[0].value, 10.0);
  EXPECT_EQ(s.fixed[0].from.rfind("tests/data/design_geared.yaml:12:", 0), 0u) << s.fixed[0].from;
  EXPECT_EQ(s.fixed[1].name, "Kp");
  EXPECT_EQ(s.fixed[1].value, 7.0);
  EXPECT_NE(s.fixed[1].from.find("--set"), std::string::npos) << s.fixed[1].from;
  const std::string t = s.text();
  EXPECT_EQ(t.rfind("  free        B in [1e-05, 10] N m s/rad (default)\n", 0), 0u) << t;
  EXPECT_NE(t.find("  fixed       n = 10 (tests/data/design_geared.yaml:12:"), std::string::npos) << t;
  EXPECT_NE(t.find("Kp = 7 V/rad ("), std::string::npos) << t;
}

// --vary adds to the file's named set (a box given again replaces the file's); it never brings the
// default B back.
TEST(DesignFreeSet, VaryJoinsTheSectionsNamedSet) {
  DesignSettingsArgs a;
  a.config = "tests/data/design_geared_vary.yaml";
  a.vary = {"n=2:50"};
  DesignInputs in = design_inputs(a);
  EXPECT_EQ(names(in.ds), (std::vector<std::string>{"n", "Kp"}));
  EXPECT_EQ(in.ds.variables[0].lo, 2.0);
  EXPECT_EQ(in.ds.variable_where[0], "cli (--vary)");
  a.vary = {"B=1e-4:1"};
  in = design_inputs(a);
  EXPECT_EQ(names(in.ds), (std::vector<std::string>{"B", "n", "Kp"}));
}

// The rigid-body arm: B reflected from the motor's Bm (B = n Bm + Bl/n) is fixed with both origins.
TEST(DesignFreeSet, AnArmsReflectedDampingIsFixedWithItsParts) {
  DesignSettingsArgs a;
  a.config = "configs/puma560_re40.yaml";
  a.vary = {"n=1:500", "Kp=10:1000"};
  a.joint = "joint2";
  const DesignInputs in = design_inputs(a);
  EXPECT_EQ(names(in.ds), (std::vector<std::string>{"n", "Kp"}));
  const DesignFreeSet s = design_free_set(in);
  ASSERT_EQ(s.fixed.size(), 1u);
  EXPECT_EQ(s.fixed[0].joint, "joint2");
  EXPECT_NEAR(s.fixed[0].value, 300 * 5e-6, 1e-15);  // n Bm at the config's n = 300
  EXPECT_NE(s.fixed[0].from.find("Bm = 5e-06 (configs/puma560_re40.yaml:22:"), std::string::npos) << s.fixed[0].from;
  EXPECT_NE(s.fixed[0].from.find("moves with n"), std::string::npos) << s.fixed[0].from;
}

}  // namespace
}  // namespace jointdyn::pipeline
