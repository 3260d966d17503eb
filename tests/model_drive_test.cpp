// tests/model_drive_test.cpp: the drive-limit table (model/drive.hpp): what is missing, what is
// invalid, and the plausibility notes, each naming the key and the value.
#include <gtest/gtest.h>

#include "model/drive.hpp"

namespace jointdyn::model {
namespace {

TEST(DriveLimits, MissingAndInvalidFieldsAreNamed) {
  DriveLimits d;
  EXPECT_FALSE(d.any());
  EXPECT_EQ(missing_drive_fields(d), "supply_voltage_V, peak_current_A, continuous_current_A, max_motor_speed_rad_s");
  d.peak_current_A = 10.0;
  EXPECT_TRUE(d.any());
  EXPECT_EQ(invalid_drive_field(d).first, "");
  d.continuous_current_A = 0.0;
  EXPECT_EQ(invalid_drive_field(d).first, "continuous_current_A");
  d.continuous_current_A = std::numeric_limits<double>::infinity();
  EXPECT_EQ(invalid_drive_field(d).first, "continuous_current_A");
  EXPECT_EQ(drive_field_keys().size(), 4u);
}

TEST(DriveLimits, PlausibilityNotes) {
  JointParams motor;
  motor.back_emf_V_s_per_rad = 0.0603;
  DriveLimits d;
  d.supply_voltage_V = 48.0;
  d.peak_current_A = 10.0;
  d.continuous_current_A = 3.0;
  d.max_motor_speed_rad_s = 1256.6;
  EXPECT_TRUE(drive_plausibility_warnings(d, motor).empty());  // the RE 40 and 48 V / 10 A
  d.continuous_current_A = 12.0;
  auto w = drive_plausibility_warnings(d, motor);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("continuous_current_A = 12 A is above peak_current_A = 10 A", 0), 0u) << w[0];
  d.continuous_current_A = 3.0;
  d.supply_voltage_V = 4800.0;  // mV
  w = drive_plausibility_warnings(d, motor);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("supply_voltage_V = 4800 V"), std::string::npos) << w[0];
  d.supply_voltage_V = 4.8;  // the no-load speed 80 rad/s is far below the 1257 rad/s limit
  w = drive_plausibility_warnings(d, motor);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("no-load speed V / Ke = 79.602 rad/s"), std::string::npos) << w[0];
  d.supply_voltage_V = 48.0;
  d.max_motor_speed_rad_s = 5.0;
  w = drive_plausibility_warnings(d, motor);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("below DC motors"), std::string::npos) << w[0];
}

}  // namespace
}  // namespace jointdyn::model
