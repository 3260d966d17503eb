// jointdyn/io/config/arm_identify_options.hpp: the arm.identify section of a rigid-body arm config, the
// settings of `jointdyn fit ARM_CONFIG` that belong to the arm:
//   arm:
//     identify:
//       com_box_m:                       # the consistent set's centre of mass per link, in its box
//         link2: {min: [-0.5, -0.05, 0.1], max: [0, 0.05, 0.35]}
// The box is in the link frame of the fit's consistent_parameters.com_m (pipeline/arm_identify.hpp:
// for a URDF the child link frame, for standard DH frame i-1 turned by q). Keys per moving link.
#pragma once
#include <string>
#include <vector>

#include "identify/arm_consistent.hpp"

namespace jointdyn::io {

struct ArmIdentifyOptions {
  //! Per moving link (in chain order); given = false where no box is set. Empty when no section.
  std::vector<identify::CenterOfMassBox> com_boxes;
  std::vector<std::string> where;  //!< per link, file:line:col of its box ("" when none)
};

//! InputError at file:line:col for a link not in the chain (did you mean), min >= max on an axis,
//! a box that is not {min: [x, y, z], max: [x, y, z]}, unknown keys.
ArmIdentifyOptions load_arm_identify_options(const std::string& config_path, const std::vector<std::string>& links);

}  // namespace jointdyn::io
