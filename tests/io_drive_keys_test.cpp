// tests/io_drive_keys_test.cpp: the drive keys (model/drive.hpp) in a joint: section, the rod
// arm's joints and a rigid-body arm's arm.joints: read when given, NaN (unchecked) when not, a bad
// value an error at its line, a misspelt key "did you mean", an implausible value a warning.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/model_config.hpp"

namespace jointdyn::io {
namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

const char* kJoint =
    "joint:\n"
    "  inertia_kg_m2: 0.001\n"
    "  resistance_ohm: 2.5\n"
    "  inductance_H: 0.004\n"
    "  torque_constant_Nm_per_A: 0.1\n"
    "  back_emf_V_s_per_rad: 0.1\n";

std::string error_of(const std::string& name, const std::string& text) {
  try {
    load_model_config(write_file(name, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DriveKeys, JointSectionReadsThemAndLeavesTheRestUnchecked) {
  const ModelConfig c = load_model_config(write_file("drive_ok.yaml", std::string(kJoint) +
                                                                          "  supply_voltage_V: 48\n"
                                                                          "  continuous_current_A: 3\n"));
  ASSERT_EQ(c.drives.size(), 1u);
  EXPECT_EQ(c.drives[0].supply_voltage_V, 48.0);
  EXPECT_EQ(c.drives[0].continuous_current_A, 3.0);
  EXPECT_TRUE(std::isnan(c.drives[0].peak_current_A));
  EXPECT_TRUE(std::isnan(c.drives[0].max_motor_speed_rad_s));
  EXPECT_EQ(model::missing_drive_fields(c.drives[0]), "peak_current_A, max_motor_speed_rad_s");
  EXPECT_TRUE(c.warnings.empty());
  const ModelConfig none = load_model_config(write_file("drive_none.yaml", kJoint));
  EXPECT_FALSE(none.drives[0].any());
}

TEST(DriveKeys, BadValueIsAnErrorAtItsLine) {
  std::string e = error_of("drive_neg.yaml", std::string(kJoint) + "  peak_current_A: -10\n");
  EXPECT_NE(e.find("drive_neg.yaml:7"), std::string::npos) << e;
  EXPECT_NE(e.find("'joint.peak_current_A' = -10 should be > 0"), std::string::npos) << e;
  e = error_of("drive_nan.yaml", std::string(kJoint) + "  supply_voltage_V: .nan\n");
  EXPECT_NE(e.find("drive_nan.yaml:7"), std::string::npos) << e;
  e = error_of("drive_text.yaml", std::string(kJoint) + "  supply_voltage_V: lots\n");
  EXPECT_NE(e.find("cannot parse \"lots\""), std::string::npos) << e;
}

TEST(DriveKeys, MisspeltKeyGetsDidYouMean) {
  const std::string e = error_of("drive_typo.yaml", std::string(kJoint) + "  supply_voltage: 48\n");
  EXPECT_NE(e.find("drive_typo.yaml:7"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'supply_voltage_V'"), std::string::npos) << e;
}

TEST(DriveKeys, ImplausibleValuesWarnWithTheirLine) {
  const ModelConfig c = load_model_config(write_file("drive_rpm.yaml", std::string(kJoint) +
                                                                           "  max_motor_speed_rad_s: 12000\n"
                                                                           "  peak_current_A: 5000\n"));
  ASSERT_EQ(c.warnings.size(), 2u);
  EXPECT_NE(c.warnings[0].find("drive_rpm.yaml:8"), std::string::npos) << c.warnings[0];  // table order: current first
  EXPECT_NE(c.warnings[0].find("'joint.peak_current_A' = 5000 A"), std::string::npos) << c.warnings[0];
  EXPECT_NE(c.warnings[1].find("drive_rpm.yaml:7"), std::string::npos) << c.warnings[1];
  EXPECT_NE(c.warnings[1].find("is it in rpm?"), std::string::npos) << c.warnings[1];
  EXPECT_NE(c.warnings[1].find("12000 rpm = 1256.64 rad/s"), std::string::npos) << c.warnings[1];
}

TEST(DriveKeys, RigidArmJointsReadThemPerJoint) {
  const ArmConfig a = load_arm_config("configs/puma560_re40.yaml");
  ASSERT_EQ(a.drives.size(), 3u);
  EXPECT_EQ(a.drives[2].peak_current_A, 10.0);
  const ArmConfig plain = load_arm_config("configs/puma560.yaml");
  ASSERT_EQ(plain.drives.size(), 3u);
  EXPECT_FALSE(plain.drives[0].any());
  // A typo in an arm joint.
  std::ifstream in("configs/puma560_re40.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("peak_current_A: 10");
  text.replace(at, 14, "peak_curent_A");
  std::string e;
  const std::string p = ::testing::TempDir() + "/puma_typo.yaml";
  std::ofstream(p) << text;
  std::ofstream(::testing::TempDir() + "/puma560.urdf") << std::ifstream("configs/puma560.urdf").rdbuf();
  try {
    load_arm_config(p);
  } catch (const InputError& ex) {
    e = ex.what();
  }
  EXPECT_NE(e.find("did you mean 'peak_current_A'"), std::string::npos) << e;
  EXPECT_NE(e.find("arm.joints.joint1.peak_curent_A"), std::string::npos) << e;
}

}  // namespace
}  // namespace jointdyn::io
