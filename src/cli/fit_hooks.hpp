// jointdyn/cli/fit_hooks.hpp: the seam between `jointdyn fit` (voltage-driven joints, issue 3)
// and the mechanical path for current/torque/force-driven records (issue 4, IDIM-LS).
#pragma once
#include <string>
#include <vector>

#include "cli/common.hpp"

namespace jointdyn::cli {

//! What the fit command was asked, as the mechanical path needs it.
struct FitRequestView {
  std::string config;              //!< CONFIG path (may be empty)
  std::vector<std::string> data;   //!< --data files
  Format format = Format::Table;
  std::string out;                 //!< --out FIT.yaml
  std::string plot;                //!< --plot FIT.svg
  std::vector<std::string> fix;    //!< --fix NAME=VALUE
  bool print_config = false;
};

//! True when the config describes a current-, torque- or force-driven experiment and the
//! mechanical path handled the request; *exit_code is then the command's exit code.
//! False (and nothing done) otherwise. Implemented in mechanical_fit.cpp.
bool run_mechanical_fit(const FitRequestView& request, int* exit_code);

}  // namespace jointdyn::cli
