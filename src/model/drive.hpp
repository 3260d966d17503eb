// jointdyn/model/drive.hpp: what a joint's drive can deliver (issue 22 item 1): the amplifier's
// supply voltage and peak current, the motor's continuous (thermal) current and its maximum
// speed. All optional: NaN = not given, that rating unchecked (every output says so). Units SI,
// motor side: currents [A], the speed of the rotor [rad/s] (n |q'| for a link speed q').
#pragma once
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "model/joint.hpp"

namespace jointdyn::model {

struct DriveLimits {
  static constexpr double kNotGiven = std::numeric_limits<double>::quiet_NaN();
  double supply_voltage_V = kNotGiven;       //!< amplifier supply [V]: |V| <= this
  double peak_current_A = kNotGiven;         //!< amplifier current limit [A]: |i| <= this
  double continuous_current_A = kNotGiven;   //!< motor thermal rating [A], checked against the rms current
  double max_motor_speed_rad_s = kNotGiven;  //!< rotor speed limit [rad/s]
  static bool given(double v) { return !std::isnan(v); }
  bool any() const {
    return given(supply_voltage_V) || given(peak_current_A) || given(continuous_current_A) || given(max_motor_speed_rad_s);
  }
};

//! One field of DriveLimits: its YAML key (the same in a joint: section and arm.joints.NAME),
//! unit and meaning, for the readers, the outputs and "did you mean".
struct DriveField {
  const char* key;          //!< "supply_voltage_V"
  const char* unit;         //!< "V"
  const char* description;  //!< "amplifier supply voltage"
  double DriveLimits::*member;
};
const std::vector<DriveField>& drive_fields();
//! The keys of drive_fields() in order.
const std::vector<std::string>& drive_field_keys();
//! The keys of the fields not given ("" when all are): "supply_voltage_V, peak_current_A".
std::string missing_drive_fields(const DriveLimits& d);

//! A given value that is not finite and > 0: (key, value) of the first; key "" when all are fine.
std::pair<std::string, double> invalid_drive_field(const DriveLimits& d);

//! Plausibility notes, never errors (the fit's checks do the same for R, Kt and currents): the
//! motor's resistance_ohm outside 0.01-1000 ohm or torque_constant_Nm_per_A outside 1e-4-50 N m/A
//! (every joint of a joint, rod-arm or rigid-body arm config), a supply outside 1-1000 V, a current outside 1e-3-1000 A, a speed outside 10-10 000 rad/s
//! (95 000 rpm; a value above it is likely rpm), a continuous rating above the amplifier's peak
//! (the motor can never reach it), and a supply whose no-load speed V / Ke is below the motor's
//! maximum speed by more than 10x (the speed limit then never binds: a unit slip?).
//! Each note starts with the key and value.
std::vector<std::string> drive_plausibility_warnings(const DriveLimits& d, const JointParams& motor);

}  // namespace jointdyn::model
