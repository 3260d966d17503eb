// jointdyn/cli/mechanical_fit.cpp: placeholder until the mechanical (IDIM-LS) path lands.
#include "cli/fit_hooks.hpp"

namespace jointdyn::cli {
bool run_mechanical_fit(const FitRequestView&, int*) { return false; }
}  // namespace jointdyn::cli
