// jointdyn/identify/first_order.hpp: the first-order speed model alpha/(tau s + 1) fitted by
// output error with the input held between samples (ZOH), the model lab kits and most
// speed-only identification reports quote. For a speed-only record it is reported beside the
// full model's combinations, so a user can compare with such references directly.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "identify/measurement.hpp"

namespace jointdyn::identify {

struct FirstOrderFit {
  bool ok = false;
  std::string message;
  double dc_gain = std::numeric_limits<double>::quiet_NaN();      //!< alpha [rad/s/V]
  double dc_gain_std = std::numeric_limits<double>::quiet_NaN();
  double tau_s = std::numeric_limits<double>::quiet_NaN();        //!< tau [s]
  double tau_std_s = std::numeric_limits<double>::quiet_NaN();
  double fit_percent = std::numeric_limits<double>::quiet_NaN();  //!< over all records, velocity
  int iterations = 0;
};

//! How the input moves between samples.
enum class InputHold {
  Zoh,     //!< held (what a PWM stage or a DAC applies): jointdyn's convention
  Linear,  //!< linear to the next sample (first-order hold), as scipy's lsim and MATLAB's lsim
           //!< with 'foh' interpolate; references fitted that way are matched with this
};

//! y[k+1] = a_k y[k] + (1 - a_k) alpha u[k], a_k = exp(-dt_k / tau) (ZOH; the exact FOH form
//! adds alpha (u[k+1] - u[k]) (1 - tau (1 - a_k) / dt_k)), one initial speed per
//! record; Levenberg-Marquardt with analytic sensitivities, started from an equation-error
//! (ARX) least-squares fit. Std devs from sigma^2 (J'J)^-1. Records must have velocity.
FirstOrderFit fit_first_order(const std::vector<Measurement>& records, InputHold hold = InputHold::Zoh);

}  // namespace jointdyn::identify
