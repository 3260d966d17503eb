// jointdyn/io/config/urdf_reader.hpp: the chain between two links of a URDF, read with urdfdom (the
// only urdfdom code is io/config/urdf_reader.cpp; written against urdfdom alone, no ROS kdl_parser).
// Joints revolute, continuous ([-pi, pi]) or fixed; each joint's origin, axis and limits and each
// link's inertial (its origin rotation applied: I_link = R I R^T, CoM = origin xyz) become
// model::ArmSegment's, base to tip. The base link's own inertial is not part of the chain.
#pragma once
#include <string>
#include <vector>

#include "model/arm_model.hpp"

namespace jointdyn::io {

//! Segments from base_link (exclusive) to tip_link (inclusive). Throws InputError naming the file
//! and the element: a URDF urdfdom rejects (its message quoted), a missing link, a link that is
//! the child of two joints (a loop), tip not below base, a prismatic/floating/planar joint, a
//! revolute joint without limits, an axis of zero length.
std::vector<model::ArmSegment> read_urdf_chain(const std::string& urdf_path, const std::string& base_link,
                                               const std::string& tip_link);

}  // namespace jointdyn::io
