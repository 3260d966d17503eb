// jointdyn/identify/measurement.hpp: recorded data as the fit sees it, in SI units. Plain structs
// (no I/O): io/data/measurement.cpp fills them from CSV files, tests and benchmarks build them directly.
#pragma once
#include <limits>
#include <string>
#include <vector>

namespace jointdyn::identify {

//! One time-domain record: voltage in (held between samples, ZOH), any of position, velocity,
//! current out. An absent channel is an empty vector; a present one has t_s.size() samples.
struct Measurement {
  std::string source;                  //!< file name, for messages and reports
  std::vector<double> t_s;             //!< [s] strictly increasing
  std::vector<double> voltage_V;       //!< [V] applied over [t_k, t_k+1)
  std::vector<double> position_rad;    //!< [rad] link position, or empty
  std::vector<double> velocity_rad_s;  //!< [rad/s] link speed, or empty
  std::vector<double> current_A;       //!< [A] armature current, or empty
  std::vector<int> line;               //!< 1-based file line of each sample (may be empty)
  //! Noise std per channel when known (NaN: estimated from the data by fit()).
  double position_noise_rad = std::numeric_limits<double>::quiet_NaN();
  double velocity_noise_rad_s = std::numeric_limits<double>::quiet_NaN();
  double current_noise_A = std::numeric_limits<double>::quiet_NaN();

  size_t size() const { return t_s.size(); }
  bool has_position() const { return !position_rad.empty(); }
  bool has_velocity() const { return !velocity_rad_s.empty(); }
  bool has_current() const { return !current_A.empty(); }
};

//! Which output a frequency response measures (input is always the voltage).
enum class FrfOutput { Position, Velocity, Current };
const char* to_string(FrfOutput o);
//! The inverse of to_string ("position", "velocity", "current"); false when the word is none of them.
bool parse_frf_output(const std::string& word, FrfOutput* out);
//! The words parse_frf_output takes, in enum order.
const std::vector<std::string>& frf_output_names();

//! One frequency-response record: G(j w) = output / voltage at each frequency.
struct FrequencyMeasurement {
  std::string source;
  FrfOutput output = FrfOutput::Position;
  std::vector<double> w_rad_s;      //!< [rad/s] > 0
  std::vector<double> magnitude;    //!< |G| as a ratio (SI units of output per V)
  std::vector<double> phase_deg;    //!< [deg] unwrapped (any multiple of 360 is re-aligned by fit())
  std::vector<double> weight;       //!< per-point weight (empty: all 1)
  std::vector<int> line;
  size_t size() const { return w_rad_s.size(); }
};

}  // namespace jointdyn::identify
