// tests/pipeline_fit_settings_test.cpp: the command-line fit settings over a fit config
// (pipeline::apply_fit_settings): each given flag sets its option and records its key, value and
// origin "cli (FLAG)"; the joint-model flags an arm fit refuses, in the table's order.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/config/fit_config.hpp"
#include "pipeline/fit_prep.hpp"

namespace jointdyn::pipeline {
namespace {

FitSettings every_setting() {
  FitSettings a;
  a.data = {"a.csv", "b.csv"};
  a.fix = {"R=2.5", "Fc=0.01"};
  a.initial = {"J=1e-4"};
  a.bound = {"B=1e-5:1e-2"};
  a.untie_ke = a.estimate_x0 = a.estimate_offsets = a.remove_mean = true;
  a.voltage_offset = a.dead_zone = true;
  a.estimate_delay = 4;
  a.loss = "huber";
  a.loss_scale = 0.5;
  a.starts = 3;
  a.seed = 7;
  a.gear_ratio = 10;
  return a;
}

TEST(FitSettings, EachGivenSettingSetsItsOptionAndRecordsItsOrigin) {
  io::FitConfig c = io::load_fit_config("");
  apply_fit_settings(every_setting(), &c);
  const identify::FitOptions& o = c.options;
  EXPECT_EQ(o.fixed[static_cast<size_t>(identify::param_index("R"))], 2.5);
  EXPECT_EQ(o.motor_terms_given[identify::kFc], 0.01);
  EXPECT_EQ(o.initial[static_cast<size_t>(identify::param_index("J"))], 1e-4);
  EXPECT_EQ(o.lower[static_cast<size_t>(identify::param_index("B"))], 1e-5);
  EXPECT_FALSE(o.tie_ke_to_kt);
  EXPECT_TRUE(o.estimate_x0 && o.estimate_offsets && c.data.remove_mean);
  EXPECT_TRUE(o.estimate_motor_terms[identify::kOffset] && o.estimate_motor_terms[identify::kDeadzone]);
  EXPECT_EQ(o.max_input_delay_samples, 4);
  EXPECT_EQ(o.loss, identify::LossKind::Huber);
  EXPECT_EQ(o.loss_scale, 0.5);
  EXPECT_EQ(o.max_starts, 3);
  EXPECT_EQ(o.seed, 7u);
  EXPECT_EQ(o.gear_ratio, 10.0);
  struct Row {
    const char *key, *value, *origin;
  };
  const Row recorded[] = {
      {"identify.fix.R", "2.5", "cli (--fix)"},
      {"identify.fix.Fc", "0.01", "cli (--fix)"},
      {"identify.initial.J", "0.0001", "cli (--initial)"},
      {"identify.bounds", "B=1e-5:1e-2", "cli (--bound)"},
      {"identify.untie_ke", "true", "cli (--untie-ke)"},
      {"data.remove_mean", "true", "cli (--remove-mean)"},
      {"identify.loss", "huber", "cli (--loss)"},
      {"identify.loss_scale", "0.5", "cli (--loss-scale)"},
      {"identify.dead_zone", "true", "cli (--dead-zone)"},
      {"identify.max_input_delay_samples", "4", "cli (--estimate-delay)"},
      {"identify.starts", "3", "cli (--starts)"},
      {"identify.seed", "7", "cli (--seed)"},
      {"identify.gear_ratio", "10", "cli (--gear-ratio)"},
      {"data.files", "[a.csv, b.csv]", "cli (--data)"}};
  for (const Row& r : recorded) {
    const io::ConfigEntry* e = c.sources.find(r.key);
    ASSERT_NE(e, nullptr) << r.key;
    EXPECT_EQ(e->value, r.value) << r.key;
    EXPECT_EQ(e->origin, r.origin) << r.key;
  }
  EXPECT_EQ(c.sources.find("identify.coulomb"), nullptr) << "--coulomb was not given";
}

TEST(FitSettings, RowsCheckTheRowsBeforeThem) {
  io::FitConfig c = io::load_fit_config("");
  FitSettings a;
  a.fix = {"Fc=0.01"};
  a.coulomb = true;
  try {
    apply_fit_settings(a, &c);
    ADD_FAILURE() << "--coulomb over --fix Fc was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--coulomb: estimates Fc, which --fix holds"), std::string::npos) << e.what();
  }
  a = {};
  a.loss_scale = 2;
  EXPECT_THROW(apply_fit_settings(a, &c), InputError) << "a scale without a robust loss";
  a.input_delay = 1;
  a.estimate_delay = 2;
  a.loss_scale = -1;
  EXPECT_THROW(apply_fit_settings(a, &c), InputError);
}

TEST(FitSettings, JointSettingsGivenAreNamedByFlagAndDataIsNotOne) {
  EXPECT_TRUE(given_joint_settings(FitSettings{}).empty());
  FitSettings a;
  a.data = {"a.csv"};
  EXPECT_TRUE(given_joint_settings(a).empty()) << "--data is every fit's";
  const std::vector<std::string> all = given_joint_settings(every_setting());
  const std::vector<std::string> expected = {"--fix", "--initial", "--bound", "--untie-ke", "--estimate-x0",
                                             "--estimate-offsets", "--remove-mean", "--loss", "--loss-scale",
                                             "--voltage-offset", "--dead-zone", "--estimate-delay", "--starts",
                                             "--seed", "--gear-ratio"};
  EXPECT_EQ(all, expected);
}

}  // namespace
}  // namespace jointdyn::pipeline
