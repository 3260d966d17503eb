// jointdyn/cli/fit_arm.hpp: `jointdyn fit ARM_CONFIG --data LOG.csv` on a rigid-body arm config (arm.urdf
// or arm.dh): the IDIM-WLS of its base parameters (pipeline/arm_identify.hpp), printed and written.
#pragma once
#include <string>
#include <vector>

namespace jointdyn::cli {

//! What the arm fit takes from fit's flags.
struct ArmFitArgs {
  std::string config;                //!< the arm config
  std::vector<std::string> data;     //!< --data
  std::string out;                   //!< --out: the identification's JSON (what validate reads)
  std::string arm_config;            //!< --arm-config: the consistent set as an arm config + URDF
  bool json = false;                 //!< --format json
  bool quiet = false;                //!< -q
  double cutoff_hz = -1;             //!< --cutoff-hz (> 0 given)
};

//! Runs the arm fit; `given` names the flags given that do not apply to an arm (refused, exit 2).
//! Returns the exit code: 0 solved, 1 otherwise (pipeline::exit_code).
int run_arm_fit(const ArmFitArgs& a, const std::vector<std::string>& given);

}  // namespace jointdyn::cli
