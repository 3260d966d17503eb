// jointdyn/cli/design_presentation.hpp: `jointdyn design`'s text: one joint's optimum (what it
// is made of: variables at a bound, active constraints, the inertia-matching ratio beside n) and
// a robust design's certificate beside the nominal optimum.
#pragma once
#include <string>

#include "core/display_units.hpp"
#include "io/config/design_config.hpp"
#include "pipeline/design_joints.hpp"
#include "pipeline/design_prep.hpp"
#include "pipeline/robust_design.hpp"

namespace jointdyn::cli {

//! The preset's constraints as they are bounded: "GM >= 6 dB, PM >= 45 deg, closed loop stable".
std::string constraints_text(const design::DesignProblem& p);
//! One joint's design as a table with notes; frequencies (the crossover/bandwidth objective, wg,
//! wp, the crossover-band constraints) in shown's frequency unit, labelled.
//! n_ends (may be null): the drive's limits that set the ends of n's box (a task with drive data).
std::string summary_text(const pipeline::JointDesign& r, const io::DesignSettings& ds, const units::DisplayUnits& shown,
                         const pipeline::GearBoxEnds* n_ends = nullptr);
//! A robust design: summary_text of the robust optimum, the certificate table (worst value and
//! where, the dense check beside it) and the nominal optimum's worst case.
std::string robust_text(const pipeline::RobustJointDesign& r, const io::DesignSettings& ds,
                        const units::DisplayUnits& shown, const pipeline::GearBoxEnds* n_ends = nullptr);

}  // namespace jointdyn::cli
