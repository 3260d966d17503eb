// jointdyn/core/units.hpp: unit conversions used at the edges (io); the math works in SI.
#pragma once
#include <cmath>

namespace jointdyn::units {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double kRadPerSecPerRpm = 2.0 * kPi / 60.0;
constexpr double kRadPerSecPerHz = 2.0 * kPi;
inline double to_dB(double ratio) { return 20.0 * std::log10(ratio); }
inline double from_dB(double dB) { return std::pow(10.0, dB / 20.0); }
//! Wrap an angle in degrees into [-180, 180).
inline double wrap180(double deg) {
  double r = std::fmod(deg + 180.0, 360.0);
  if (r < 0.0) r += 360.0;
  return r - 180.0;
}
}  // namespace jointdyn::units
