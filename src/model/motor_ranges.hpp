// jointdyn/model/motor_ranges.hpp: the values DC joint motors have, for the plausibility warnings
// of a config (model::drive_plausibility_warnings) and of a fit (identify/record_checks.cpp): one
// table, so a config and a fit doubt the same resistance and torque constant.
#pragma once

namespace jointdyn::model {

constexpr double kMinResistanceOhm = 0.01;          //!< [ohm] below any DC motor winding
constexpr double kMaxResistanceOhm = 1000.0;        //!< [ohm] above any DC motor winding
constexpr double kMinTorqueConstantNmPerA = 1e-4;   //!< [N m/A]
constexpr double kMaxTorqueConstantNmPerA = 50.0;   //!< [N m/A]

}  // namespace jointdyn::model
