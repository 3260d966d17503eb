// An arm log as a real logger writes it (issue 25 item 1, "the usual data: mapping/units"): the arm
// config's data: section names the columns and their units (io/config/arm_log_mapping.hpp). A PUMA log
// with the time in ms and the positions in degrees under the logger's own names reads back as the
// SI log and identifies the same base parameters; bad mappings are errors at their config line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>

#include "arm_log_util.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "pipeline/arm_identify.hpp"

using namespace jointdyn;

namespace {

const std::string kPuma = std::string(JOINTDYN_SOURCE_DIR) + "/configs/puma560.yaml";

std::string write(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p) << text;
  return p;
}

// configs/puma560.yaml (a DH table: no file beside it) with a data: section appended.
std::string puma_with(const std::string& name, const std::string& data_section) {
  std::ifstream in(kPuma);
  std::stringstream s;
  s << in.rdbuf();
  return write(name, s.str() + data_section);
}

identify::ArmRecord puma_record() {
  const io::ArmConfig cfg = io::load_arm_config(kPuma);
  test::ArmFriction fr;
  fr.fv = Eigen::Vector3d(5.8, 9.5, 4.0), fr.fc = Eigen::Vector3d(2.0, 3.0, 1.5), fr.offset = Eigen::Vector3d(0.5, -1.0, 0.3);
  test::ArmLogOptions lo;
  lo.duration_s = 10.0;
  lo.noise_Nm = 0.5;
  return test::synthetic_arm_log(model::ArmDynamics(cfg.arm), fr, lo);
}

const char* kMapping =
    "data:\n"
    "  columns: {time: t_ms, joint1.position: q1, joint2.position: q2, joint3.position: q3,\n"
    "            joint1.torque: tau1, joint2.torque: tau2, joint3.torque: tau3}\n"
    "  units: {time: ms, position: deg}\n";

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST(ArmLogUnits, MillisecondsAndDegreesReadAsTheSiLog) {
  const identify::ArmRecord truth = puma_record();
  const double deg = 180.0 / 3.14159265358979323846;
  const std::string si = write("puma_si.csv", test::arm_log_csv(truth, {"time_s", "joint1_position_rad", "joint1_torque_Nm",
                                                                        "joint2_position_rad", "joint2_torque_Nm",
                                                                        "joint3_position_rad", "joint3_torque_Nm"}));
  const std::string logger = write("puma_logger.csv",
                                   test::arm_log_csv(truth, {"t_ms", "q1", "tau1", "q2", "tau2", "q3", "tau3"}, 1e3, deg));
  const std::string cfg_path = puma_with("puma_mapped.yaml", kMapping);
  const io::ArmConfig cfg = io::load_arm_config(cfg_path);
  const pipeline::ArmLog a = pipeline::read_arm_log(logger, cfg);
  ASSERT_EQ(a.record.t_s.size(), truth.t_s.size());
  for (size_t k = 0; k < truth.t_s.size(); k += 997) {
    EXPECT_NEAR(a.record.t_s[k], truth.t_s[k], 1e-12 * std::max(1.0, truth.t_s[k]));
    for (int j = 0; j < 3; ++j) {
      const Eigen::Index i = static_cast<Eigen::Index>(k);
      EXPECT_NEAR(a.record.q_rad(i, j), truth.q_rad(i, j), 1e-12);
      EXPECT_EQ(a.record.tau_Nm(i, j), truth.tau_Nm(i, j));
    }
  }
  // The same identification as from the SI log with the plain config.
  pipeline::ArmFitRequest rs, rm;
  rs.config = kPuma, rs.data = {si};
  rm.config = cfg_path, rm.data = {logger};
  const pipeline::ArmFitRun fs = pipeline::fit_arm_config(rs), fm = pipeline::fit_arm_config(rm);
  ASSERT_EQ(pipeline::exit_code(fm), 0) << fm.fit.message;
  ASSERT_EQ(fm.fit.theta.size(), fs.fit.theta.size());
  for (Eigen::Index i = 0; i < fs.fit.theta.size(); ++i)
    EXPECT_NEAR(fm.fit.theta[i], fs.fit.theta[i], 1e-6 * fs.fit.stddev[i]) << fs.base.combinations[static_cast<size_t>(i)];
  EXPECT_NEAR(fm.fit.signals.sample_rate_Hz, fs.fit.signals.sample_rate_Hz, 1e-6 * fs.fit.signals.sample_rate_Hz);
  // The identified arm config keeps the mapping: the logger's log reads with it as with the source.
  ASSERT_TRUE(fm.consistent.ok);
  const std::string id_yaml = ::testing::TempDir() + "/puma_mapped_identified.yaml";
  const pipeline::ArmConfigFiles files = pipeline::consistent_arm_config(fm, id_yaml);
  std::ofstream(files.urdf_path) << files.urdf;
  std::ofstream(id_yaml) << files.yaml;
  const pipeline::ArmLog b = pipeline::read_arm_log(logger, io::load_arm_config(id_yaml));
  ASSERT_EQ(b.record.t_s.size(), a.record.t_s.size());
  EXPECT_EQ(b.record.t_s.back(), a.record.t_s.back());
  EXPECT_EQ(b.record.q_rad(7, 1), a.record.q_rad(7, 1));
}

TEST(ArmLogUnits, BadMappingsAreErrorsAtTheirLine) {
  const std::string log = write("puma_small.csv", "t_ms,joint1_position_rad,joint1_torque_Nm\n0,0,0\n1,0,0\n");
  std::ifstream in(kPuma);
  const int first = 1 + static_cast<int>(std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n'));  // data:
  // An unknown unit, at its line, with a hint.
  const std::string u = puma_with("bad_unit.yaml", "data:\n  units: {time: ms, position: degree}\n");
  std::string e = what_of([&] { pipeline::read_arm_log(log, io::load_arm_config(u)); });
  EXPECT_NE(e.find(u + ":" + std::to_string(first + 1)), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'deg'"), std::string::npos) << e;
  // A joint the arm does not have.
  const std::string k = puma_with("bad_key.yaml", "data:\n  columns:\n    time: t_ms\n    joint4.position: q4\n");
  e = what_of([&] { pipeline::read_arm_log(log, io::load_arm_config(k)); });
  EXPECT_NE(e.find(k + ":" + std::to_string(first + 3)), std::string::npos) << e;
  EXPECT_NE(e.find("joint4.position"), std::string::npos) << e;
  // A mapped column the log lacks: at the mapping's line, naming the column and the log.
  const std::string c = puma_with("bad_column.yaml", "data:\n  columns:\n    time: t_ms\n    joint2.position: q2\n");
  e = what_of([&] { pipeline::read_arm_log(log, io::load_arm_config(c)); });
  EXPECT_NE(e.find(c + ":" + std::to_string(first + 3)), std::string::npos) << e;
  EXPECT_NE(e.find("'q2'"), std::string::npos) << e;
  EXPECT_NE(e.find(log), std::string::npos) << e;
}

// A log whose time is in ms under the SI name (0, 1, 2, ... labelled time_s): refused at the log's
// header naming the column, the step and the data: units that fix it; with `units: {time: ms}` it
// reads. A log spanning more than 1e4 s at a finer step (ms at 10 kHz) reads with a warning.
TEST(ArmLogUnits, TimeInMillisecondsLabelledSecondsIsRefused) {
  const identify::ArmRecord truth = puma_record();
  const std::vector<std::string> si{"time_s", "joint1_position_rad", "joint1_torque_Nm", "joint2_position_rad",
                                    "joint2_torque_Nm", "joint3_position_rad", "joint3_torque_Nm"};
  const std::string ms = write("puma_ms_as_s.csv", test::arm_log_csv(truth, si, 1e3));
  const io::ArmConfig cfg = io::load_arm_config(kPuma);
  const std::string e = what_of([&] { pipeline::read_arm_log(ms, cfg); });
  EXPECT_NE(e.find(ms + ":1"), std::string::npos) << e;
  EXPECT_NE(e.find("column 'time_s'"), std::string::npos) << e;
  EXPECT_NE(e.find("median time step is 1.4"), std::string::npos) << e;  // the jitter's 1.4 ms
  EXPECT_NE(e.find("`data: {units: {time: ms}}`"), std::string::npos) << e;
  const pipeline::ArmLog ok = pipeline::read_arm_log(ms, io::load_arm_config(puma_with("puma_ms.yaml", "data:\n  units: {time: ms}\n")));
  EXPECT_NEAR(ok.record.t_s.back(), truth.t_s.back(), 1e-9);
  EXPECT_TRUE(ok.warnings.empty());
  // ms at 2.5 kHz: 0.4 "s" steps, 12000 "s" in all.
  std::string text = "time_s,joint1_position_rad,joint1_torque_Nm,joint2_position_rad,joint2_torque_Nm,joint3_position_rad,joint3_torque_Nm\n";
  for (int k = 0; k <= 30000; ++k) {
    text += std::to_string(0.4 * k);
    for (int j = 1; j <= 3; ++j) text += "," + std::to_string(0.5 * std::sin(j * k * 1e-3)) + "," + std::to_string(j * std::cos(k * 1e-3));
    text += "\n";
  }
  const std::string fine = write("puma_ms_fine.csv", text);
  const pipeline::ArmLog w = pipeline::read_arm_log(fine, cfg);
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("more than 1e4 s: is the time in ms?"), std::string::npos) << w.warnings[0];
  pipeline::ArmFitRequest r;
  r.config = kPuma, r.data = {fine};
  const pipeline::ArmFitRun run = pipeline::fit_arm_config(r);
  ASSERT_EQ(run.warnings.size(), 1u);
  EXPECT_EQ(run.warnings[0].rfind(fine + ": column 'time_s'", 0), 0u) << run.warnings[0];
  EXPECT_EQ(pipeline::arm_fit_json(run)["warnings"].size(), 1u);
  EXPECT_EQ(pipeline::arm_fit_text(run).rfind("warning: " + fine, 0), 0u);
}
