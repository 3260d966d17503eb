// jointdyn/identify/initial_guess.hpp: INTERNAL to identify. Where the fit starts when the caller
// gives no start values, and the noise levels that weigh each channel. (The time-record guess
// itself, identify::initial_guess, and estimate_noise are public in identify/fit.hpp.)
#pragma once
#include <array>
#include <vector>

#include "identify/fit.hpp"

namespace jointdyn::identify::internal {

//! First-order guess from frequency data: K from the low-frequency velocity gain, tau from the
//! -3 dB point, mapped to the physical parameters; given initial and fixed values override it.
ParamArray guess_from_frf(const std::vector<FrequencyMeasurement>& frf, const FitOptions& o);

//! The data-derived start: initial_guess() of the time records, or guess_from_frf() without any.
ParamArray data_guess(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                      const FitOptions& o);

//! Each record's noise levels [position, velocity, current]: given, or estimate_noise() of the
//! channel (NaN where the channel is absent).
std::vector<std::array<double, 3>> noise_levels(const std::vector<Measurement>& records);

}  // namespace jointdyn::identify::internal
