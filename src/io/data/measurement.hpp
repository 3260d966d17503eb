// jointdyn/io/data/measurement.hpp: measurement CSVs -> identify::Measurement / FrequencyMeasurement.
// Time data: a header row with time_s, voltage_V and at least one of position_rad,
// velocity_rad_s, current_A (bare names time, voltage, position, velocity, current mean the same
// SI units). Frequency data (told apart by the header): frequency_hz or omega_rad_s, magnitude_db
// or magnitude, phase_deg. A `data:` block (DataMapping) maps other names and units.
// Every problem is an InputError naming file:line and the column.
#pragma once
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "identify/measurement.hpp"
#include "io/data/csv_table.hpp"

namespace jointdyn::io {

//! Column names and units of a recording (the YAML `data:` block; keys in datasets/README.md).
struct DataMapping {
  //! Canonical channel ("time", "voltage", "position", "velocity", "current") -> column name.
  std::map<std::string, std::string> columns;
  //! Canonical channel -> unit: time s|ms|us, voltage V|mV, position rad|deg|rev|counts,
  //! velocity rad/s|deg/s|rpm|rev/s|counts/s, current A|mA.
  std::map<std::string, std::string> units;
  double counts_per_rev = std::numeric_limits<double>::quiet_NaN();  //!< for counts units
  bool remove_mean = false;  //!< subtract each signal's mean (speed records around an operating point)
  //! Output a frequency-response file measures (position, velocity or current).
  identify::FrfOutput frf_output = identify::FrfOutput::Position;
  std::string where;  //!< file:line of the data: block (for unit errors found while reading)
  std::map<std::string, std::string> where_key;  //!< "units.velocity" -> file:line:col
};

//! Allowed units per channel, for messages and the README.
const std::vector<std::string>& allowed_units(const std::string& channel);
//! Factor to SI for a unit of a channel; throws InputError(where) for unknown units
//! (counts needs counts_per_rev).
double unit_factor(const std::string& channel, const std::string& unit, double counts_per_rev,
                   const std::string& where);

//! True when the header names a frequency response (frequency_hz / omega_rad_s column).
bool is_frequency_header(const std::vector<std::string>& header);

struct LoadedData {
  std::vector<identify::Measurement> time;
  std::vector<identify::FrequencyMeasurement> frequency;
};

//! InputError naming the second name of a file given twice (by any name: a link, "./a.csv"): a
//! record fitted twice counts its rows twice and makes every standard deviation sqrt(2) too small.
void refuse_repeated_files(const std::vector<std::string>& paths);

//! Read one time-domain CSV (text already parsed as a table; by value: read_measurements moves
//! its table in, and the columns move on into the measurement instead of being copied).
identify::Measurement to_measurement(CsvTable t, const DataMapping& map);
//! Read one frequency-response CSV.
identify::FrequencyMeasurement to_frequency_measurement(const CsvTable& t, const DataMapping& map);
//! Read files, each as time or frequency data according to its header. One file given twice (by
//! any path to it) is an InputError.
LoadedData read_measurements(const std::vector<std::string>& paths, const DataMapping& map);

}  // namespace jointdyn::io
