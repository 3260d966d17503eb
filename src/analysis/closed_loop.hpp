// jointdyn/analysis/closed_loop.hpp: unity-feedback closed loop T = G/(1+G): resonant peak
// and -3 dB bandwidth, exact from polynomial roots (no delay) or a refined grid (with a delay).
#pragma once
#include <limits>
#include <string>

#include "model/transfer_function.hpp"

namespace jointdyn::analysis {

struct ClosedLoopFigures {
  bool stable = false;
  double dc_gain = std::numeric_limits<double>::quiet_NaN();          //!< |T(0)|
  double resonant_peak_dB = std::numeric_limits<double>::quiet_NaN(); //!< max_w 20 log10 |T(jw)|
  double resonant_w_rad_s = std::numeric_limits<double>::quiet_NaN(); //!< 0 when the max is at DC
  double bandwidth_rad_s = std::numeric_limits<double>::quiet_NaN();  //!< first w with |T| = |T(0)|/sqrt(2)
  std::string method;
};

ClosedLoopFigures closed_loop_figures(const model::TransferFunction& g);

}  // namespace jointdyn::analysis
