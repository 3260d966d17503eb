// tests/pipeline_validate_test.cpp: pipeline::validate without the CLI. A voltage-driven truth
// model predicts its own record (and a threshold it cannot meet fails), a mechanical fit result
// predicts another motion of the same joint, and bad requests are InputErrors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "pipeline/validate.hpp"

namespace jointdyn::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kJ = 0.02, kB = 0.15, kFc = 0.3, kOffset = 0.05;  // revolute, torque-driven

std::string motion_csv(double f1, double f2) {
  std::ostringstream s;
  s.precision(12);
  s << "t_s,q_rad,tau_Nm\n";
  for (int k = 0; k < 8000; ++k) {
    const double t = k * 1e-3, w1 = 2 * kPi * f1, w2 = 2 * kPi * f2;
    const double q = 0.8 * std::sin(w1 * t) + 0.2 * std::sin(w2 * t + 0.4);
    const double qd = 0.8 * w1 * std::cos(w1 * t) + 0.2 * w2 * std::cos(w2 * t + 0.4);
    const double qdd = -0.8 * w1 * w1 * std::sin(w1 * t) - 0.2 * w2 * w2 * std::sin(w2 * t + 0.4);
    s << t << "," << q << "," << kJ * qdd + kB * qd + kFc * (qd > 0 ? 1 : qd < 0 ? -1 : 0) + kOffset << "\n";
  }
  return s.str();
}

// A mechanical FIT.yaml at the truth, written by the io writer the fit command uses.
std::string write_fit(const std::string& dir) {
  const std::string exp_path = dir + "/exp.yaml";
  std::ofstream(exp_path) << "experiment:\n  input: torque\n  columns: {time: t_s, position: q_rad, input: tau_Nm}\n"
                             "  filter: {order: 4, cutoff_Hz: 50}\n  decimation: 5\n";
  io::MechanicalFit fit;
  fit.experiment = *io::load_experiment_config(exp_path);
  fit.method = "IDIM-LS";
  fit.fitted_on = "train.csv";
  fit.names = {"J", "B", "Fc", "offset"};
  fit.values = {kJ, kB, kFc, kOffset};
  fit.stddev = {1e-5, 1e-4, 1e-4, 1e-4};
  fit.units = {"kg m^2", "N m s/rad", "N m", "N m"};
  fit.fixed = {false, false, false, false};
  const std::string path = dir + "/fit.yaml";
  std::ofstream(path) << io::mechanical_fit_yaml(fit, exp_path, 0.1, 10.0);
  return path;
}

TEST(PipelineValidate, MechanicalFitPredictsAnotherMotion) {
  const std::string dir = test::temp_dir(), csv = dir + "/test.csv";
  std::ofstream(csv) << motion_csv(0.7, 2.1);
  const ValidationModel m = load_validation_model(write_fit(dir), "");
  ASSERT_TRUE(m.is_mechanical());
  ValidateOptions o;
  o.max_error_pct = 2.0;
  const ValidateSummary s = validate(m, {csv}, o);
  ASSERT_TRUE(s.failure.empty()) << s.failure;
  ASSERT_EQ(s.mechanical_records.size(), 1u);
  const auto& r = s.mechanical_records[0];
  EXPECT_EQ(r.samples, 8000u);
  EXPECT_LT(r.prediction.relative_error_pct, 2.0);
  EXPECT_GT(r.prediction.fit_pct, 98.0);
  EXPECT_FALSE(r.closed_loop);  // no controller: section
  EXPECT_TRUE(s.pass);
  o.max_error_pct = 1e-9;
  EXPECT_FALSE(validate(m, {csv}, o).pass);
  // A mechanical fit has its own columns: a data config is refused; so is an empty record list.
  EXPECT_THROW(load_validation_model(dir + "/fit.yaml", "configs/paper_joint1.yaml"), InputError);
  EXPECT_THROW(validate(m, {}, ValidateOptions{}), InputError);
}

TEST(PipelineValidate, VoltageTruthModelPredictsItsRecord) {
  const std::string src = test::source_dir() + "/datasets/servo_step";
  const ValidationModel m = load_validation_model(src + ".truth.yaml", "");
  ASSERT_FALSE(m.is_mechanical());
  const ValidateSummary s = validate(m, {src + ".csv"}, ValidateOptions{});
  ASSERT_TRUE(s.failure.empty()) << s.failure;
  ASSERT_EQ(s.voltage_records.size(), 1u);
  bool saw_position = false;
  for (const auto& c : s.voltage_records[0].channels) {
    EXPECT_EQ(c.t_s.size(), c.measured.size());
    EXPECT_EQ(c.simulated.size(), c.measured.size());
    if (c.name != "position") continue;
    saw_position = true;
    EXPECT_GT(c.fit_pct, 99.0);
  }
  EXPECT_TRUE(saw_position);
  EXPECT_TRUE(s.pass);
  ValidateOptions strict;
  strict.max_error_pct = 1e-9;
  EXPECT_FALSE(validate(m, {src + ".csv"}, strict).pass);
}

}  // namespace
}  // namespace jointdyn::pipeline
