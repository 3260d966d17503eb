// jointdyn/analysis/sampled_margins.hpp: margins from a sampled frequency response (a measured
// FRF, or G(jw) on a grid), for data that has no transfer function. Crossings are located between
// samples by linear interpolation of dB and unwrapped phase in log w, so their accuracy is set by
// the sampling density (about 0.01 dB and 0.01 deg at 200 points per decade on a smooth FRF).
#pragma once
#include <vector>

#include "analysis/margins.hpp"

namespace jointdyn::analysis {

//! w ascending and > 0; magnitude_dB and continuous (unwrapped) phase_deg at each w.
//! Same conventions as stability_margins (GM closest to 0 dB, PM with the smallest |PM|, inf and
//! NaN when there is no crossing); closed_loop_stable is not decided (false) and
//! stability_method says so.
Margins sampled_margins(const std::vector<double>& w_rad_s, const std::vector<double>& magnitude_dB,
                        const std::vector<double>& phase_deg);

}  // namespace jointdyn::analysis
