// jointdyn/io/config/arm_log_mapping.hpp: the `data:` section of a rigid-body arm config: how its logs
// name and scale their columns, as a joint fit's data: section does (io/config/fit_config.hpp), per joint.
//   data:
//     columns: {time: t_ms, joint1.position: q1_deg, joint1.current: i1_mA}   # CHANNEL or JOINT.CHANNEL
//     units: {time: ms, position: deg, velocity: deg/s, current: mA, joint3.torque: mNm}
//     counts_per_rev: 4096      # for position: counts / velocity: counts/s
// Channels: time, position, velocity, torque, current. A column not mapped keeps its SI name
// (time_s, <joint>_position_rad, <joint>_velocity_rad_s, <joint>_torque_Nm, <joint>_current_A); a unit
// given for JOINT.CHANNEL overrides the one for CHANNEL. Units: io::allowed_units(channel).
#pragma once
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace jointdyn::io {

struct ArmLogMapping {
  std::string config;                          //!< the arm config's path ("" when none)
  std::map<std::string, std::string> columns;  //!< "time" / "joint1.position" -> column name
  std::map<std::string, std::string> units;    //!< "time" / "position" / "joint1.position" -> unit
  double counts_per_rev = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, std::string> where;    //!< "columns.joint1.position" -> file:line:col
  //! The column of a joint's channel (joint "" for time): the mapped name or the SI name.
  std::string column(const std::string& joint, const std::string& channel) const;
  //! The factor to SI of a joint's channel (joint "" for time).
  double factor(const std::string& joint, const std::string& channel) const;
  //! True when the column of this joint's channel was given in data.columns.
  bool mapped(const std::string& joint, const std::string& channel) const;
  //! Where data.columns' entry for it is ("" when not mapped).
  std::string where_of(const std::string& joint, const std::string& channel) const;
  bool empty() const { return columns.empty() && units.empty(); }
};

//! Read the data: section of an arm config (none: SI names and units). InputError at file:line:col
//! for an unknown channel or joint (with "did you mean"), an unknown unit, other keys.
ArmLogMapping load_arm_log_mapping(const std::string& config_path, const std::vector<std::string>& joints);

//! The mapping as the YAML data: section it was read from ("" when empty), for configs written from it.
std::string arm_log_mapping_yaml(const ArmLogMapping& m);

}  // namespace jointdyn::io
