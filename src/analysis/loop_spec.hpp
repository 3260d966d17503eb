// jointdyn/analysis/loop_spec.hpp: the loop under analysis as one value: the joint (plant and
// controller gains), which of its outputs is fed back, the dead time and the sampling. margins,
// bode, sweep, design and the report all take their open loop from open_loop().
//
// Continuous (sample_rate_hz = 0): L(s) = C(s) G(s) e^(-s T), T = delay_s, with
//   C(s) = Kp                                 (P, the paper's unity-feedback loop for Kp = 1)
//   C(s) = Kp + Kd s/(Tf s + 1)               (PD)
//   C(s) = Kp + Ki/s + Kd s/(Tf s + 1)        (PID)
// (a term whose gain is 0 is left out, so a PD with Kd = 0 is the P loop bit for bit).
// Digital (sample_rate_hz > 0, dt = 1/rate): L(z) = C(z) Gzoh(z) z^-(T/dt + computation delay),
// Gzoh the exact zero-order-hold equivalent of G (model::sample_zoh) and C(z) the controller
// discretised by backward Euler, s <- (z - 1)/(z dt):
//   Ki/s            -> Ki dt z/(z - 1)
//   Kd s/(Tf s + 1) -> Kd (z - 1)/((Tf + dt) z - Tf)
// the difference equations a sampled controller runs (analysis/arm_simulation.cpp's
// control_voltage() runs the same ones), stable for every Tf >= 0 (its pole Tf/(Tf + dt) is in [0, 1)).
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "analysis/margins.hpp"
#include "model/joint.hpp"
#include "model/transfer_function.hpp"

namespace jointdyn::analysis {

//! Which transfer function of the joint the loop feeds back.
enum class PlantOutput { Position, Velocity, Current, Actuator };
//! "position", "velocity", "current", "actuator" and the inverse (false when unknown).
const char* to_string(PlantOutput o);
bool parse_plant_output(const std::string& word, PlantOutput* out);
const std::vector<std::string>& plant_output_names();

//! Everything of the loop but the joint: what a config's analysis: section states once for all
//! its joints (io::AnalysisSettings extends it with the margin options and verdicts).
struct LoopSettings {
  PlantOutput output = PlantOutput::Position;  //!< analysis.output
  double delay_s = 0.0;                        //!< T [s], dead time in the loop (analysis.delay_s)
  //! analysis.sample_rate_hz: 0 = continuous loop; > 0: a digital loop sampled at this rate, the
  //! plant seen through a zero-order hold (exact ZOH discretisation), margins on |z| = 1.
  double sample_rate_hz = 0.0;
  //! analysis.computation_delay_samples: 0 or 1; 1 = the controller's output is applied one
  //! sample after the measurement it is computed from (an extra z^-1 in the loop).
  int computation_delay_samples = 0;
  double sample_time_s() const { return sample_rate_hz > 0.0 ? 1.0 / sample_rate_hz : 0.0; }
};

//! The loop under analysis: a joint (its plant parameters and its controller, JointParams'
//! controller, loop_gain_V_per_rad, derivative_gain_V_s_per_rad, integral_gain_V_per_rad_s,
//! derivative_filter_s) closed as `settings` say.
struct LoopSpec {
  model::JointParams joint;
  LoopSettings settings;
};

//! G(s): the joint's transfer function from voltage to the settings' output (no controller, no delay).
model::TransferFunction plant_tf(const model::JointParams& p, PlantOutput output);
//! C(s) of the joint's controller (continuous), as the header states.
model::TransferFunction controller_tf(const model::JointParams& p);
//! C(z), backward Euler at dt_s > 0, as the header states.
model::TransferFunction controller_tf(const model::JointParams& p, double dt_s);

//! The open loop of the spec, as the header states. Throws InputError when a digital loop's delay
//! is not a whole number of samples or the rate is too fast for the plant (see sampled_loop).
model::TransferFunction open_loop(const LoopSpec& spec);

//! The figures a reader ranks loops by (issue: the paper's "peak gain" 20 log10 |L(j 1e-20)| is
//! 20 log10 Kv + 400 dB for a type-1 loop, a number that tells nothing on its own).
struct RankingFigures {
  double velocity_constant_per_s = std::numeric_limits<double>::quiet_NaN();  //!< Kv = lim s L(s) [1/s] (inf: type >= 2)
  double bandwidth_rad_s = std::numeric_limits<double>::quiet_NaN();  //!< closed-loop -3 dB bandwidth [rad/s]
  double crossover_rad_s = std::numeric_limits<double>::quiet_NaN();  //!< gain crossover wp [rad/s] (NaN: none)
};
//! Kv (analysis::velocity_constant), the closed-loop bandwidth (closed_loop_figures) and the gain
//! crossover (stability_margins with `margins`) of the open loop l.
RankingFigures ranking_figures(const model::TransferFunction& l, const MarginOptions& margins = {});

//! InputError at `where` when a digital loop's delay is not a whole number of samples.
void check_sampling(const LoopSettings& s, const std::string& where);
//! A continuous loop g (no delay, controller included) closed as `s` says: with s.delay_s when
//! continuous, else its ZOH equivalent times z^-(delay/dt + computation delay). For a loop given
//! by coefficients (--num/--den --rate). InputError when the rate is so fast (fastest pole or zero
//! below 1e-4 rad per sample) that the z-domain polynomials lose the plant in double precision.
model::TransferFunction sampled_loop(model::TransferFunction g, const LoopSettings& s);

}  // namespace jointdyn::analysis
