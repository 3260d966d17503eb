// jointdyn/model/drive.cpp: the drive-limit table and its plausibility notes.
#include "model/drive.hpp"

#include <cmath>
#include <cstdio>

#include "core/format.hpp"
#include "core/units.hpp"
#include "model/motor_ranges.hpp"

namespace jointdyn::model {
namespace {
std::string g4(double v) { return core::format_g(v, 6); }
}  // namespace

const std::vector<DriveField>& drive_fields() {
  static const std::vector<DriveField> k = {
      {"supply_voltage_V", "V", "amplifier supply voltage", &DriveLimits::supply_voltage_V},
      {"peak_current_A", "A", "amplifier peak current", &DriveLimits::peak_current_A},
      {"continuous_current_A", "A", "motor continuous (thermal) current", &DriveLimits::continuous_current_A},
      {"max_motor_speed_rad_s", "rad/s", "maximum rotor speed", &DriveLimits::max_motor_speed_rad_s},
  };
  return k;
}

const std::vector<std::string>& drive_field_keys() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& f : drive_fields()) v.push_back(f.key);
    return v;
  }();
  return k;
}

std::string missing_drive_fields(const DriveLimits& d) {
  std::string s;
  for (const auto& f : drive_fields())
    if (!DriveLimits::given(d.*f.member)) s += (s.empty() ? "" : ", ") + std::string(f.key);
  return s;
}

std::pair<std::string, double> invalid_drive_field(const DriveLimits& d) {
  for (const auto& f : drive_fields()) {
    const double v = d.*f.member;
    if (DriveLimits::given(v) && !(v > 0.0 && std::isfinite(v))) return {f.key, v};
  }
  return {"", 0.0};
}

std::vector<std::string> drive_plausibility_warnings(const DriveLimits& d, const JointParams& motor) {
  std::vector<std::string> w;
  const auto given = DriveLimits::given;
  const double V = d.supply_voltage_V, Ip = d.peak_current_A, Ic = d.continuous_current_A, w_max = d.max_motor_speed_rad_s;
  // The motor's own constants, with the fit's plausibility ranges (model/motor_ranges.hpp).
  const double R = motor.resistance_ohm, Kt = motor.torque_constant_Nm_per_A;
  if (std::isfinite(R) && R > 0.0 && (R < kMinResistanceOhm || R > kMaxResistanceOhm))
    w.push_back("resistance_ohm = " + g4(R) + " ohm is " + (R > kMaxResistanceOhm ? "above" : "below") +
                " any DC motor winding (about 0.01-1000 ohm): is it in mohm or kohm?");
  if (std::isfinite(Kt) && Kt > 0.0 && (Kt < kMinTorqueConstantNmPerA || Kt > kMaxTorqueConstantNmPerA))
    w.push_back("torque_constant_Nm_per_A = " + g4(Kt) + " N m/A is outside any DC motor (about 1e-4-50 N m/A): is it in "
                "mN m/A, or the link side (n Kt)?");
  if (given(V) && (V < 1.0 || V > 1000.0))
    w.push_back("supply_voltage_V = " + g4(V) + " V is outside joint amplifiers (about 1-1000 V): is it in mV or kV?");
  for (const auto& [key, I] : {std::pair<const char*, double>{"peak_current_A", Ip}, {"continuous_current_A", Ic}})
    if (given(I) && (I < 1e-3 || I > 1000.0))
      w.push_back(std::string(key) + " = " + g4(I) + " A is outside joint drives (about 1e-3-1000 A): is it in mA?");
  if (given(w_max) && w_max > 1e4)
    w.push_back("max_motor_speed_rad_s = " + g4(w_max) + " rad/s is " + g4(w_max / units::kRadPerSecPerRpm) +
                " rpm, beyond DC motors: is it in rpm? (" + g4(w_max) + " rpm = " + g4(w_max * units::kRadPerSecPerRpm) + " rad/s)");
  if (given(w_max) && w_max < 10.0)
    w.push_back("max_motor_speed_rad_s = " + g4(w_max) + " rad/s is " + g4(w_max / units::kRadPerSecPerRpm) +
                " rpm, below DC motors (about 100-100 000 rpm): is it the link's speed, or in rev/s?");
  if (given(Ip) && given(Ic) && Ic > Ip)
    w.push_back("continuous_current_A = " + g4(Ic) + " A is above peak_current_A = " + g4(Ip) +
                " A: the amplifier never lets the motor reach its rating (rms <= peak)");
  if (given(V) && given(w_max) && motor.back_emf_V_s_per_rad > 0.0) {
    const double no_load = V / motor.back_emf_V_s_per_rad;  // rotor speed where the back-EMF eats the supply
    if (10.0 * no_load < w_max)
      w.push_back("max_motor_speed_rad_s = " + g4(w_max) + " rad/s is over 10x the no-load speed V / Ke = " + g4(no_load) +
                  " rad/s of this supply: the speed limit cannot bind (a unit slip in Ke or the speed?)");
  }
  return w;
}

}  // namespace jointdyn::model
