// jointdyn/identify/excitation.hpp: test inputs (step, PRBS, chirp) and synthetic records
// (exact-ZOH simulation plus seeded sensor noise and encoder quantisation), for `jointdyn
// simulate`, the datasets/ and the tests. Pure math: no files.
#pragma once
#include <string>
#include <vector>

#include "analysis/simulate.hpp"
#include "identify/measurement.hpp"
#include "model/joint.hpp"

namespace jointdyn::identify {

enum class InputKind { Step, Prbs, Chirp };
const char* to_string(InputKind k);  //!< "step", "prbs", "chirp"
//! The inverse of to_string; false when the word is none of them.
bool parse_input_kind(const std::string& word, InputKind* out);

struct ExcitationOptions {
  InputKind kind = InputKind::Step;
  double duration_s = 1.0;      //!< record length
  double dt_s = 1e-4;           //!< sample period
  double amplitude_V = 1.0;     //!< step height; PRBS +-amplitude about offset; chirp amplitude
  double offset_V = 0.0;        //!< added to the signal
  double step_time_s = 0.0;     //!< step instant (the input is offset before it)
  double prbs_bit_s = 0.01;     //!< PRBS bit duration (held)
  int prbs_order = 10;          //!< LFSR length: period 2^order - 1 bits (2..16)
  double chirp_f0_hz = 0.1;     //!< chirp start frequency
  double chirp_f1_hz = 50.0;    //!< chirp end frequency (linear sweep)
  bool IsValid(std::string* error) const;
};

//! Sample times 0, dt, ..., up to duration (inclusive when it falls on the grid).
std::vector<double> time_grid(double duration_s, double dt_s);
//! The input at each time.
std::vector<double> excitation(const std::vector<double>& t_s, const ExcitationOptions& o);

struct SensorOptions {
  double position_noise_rad = 0.0;   //!< white noise std on position
  double velocity_noise_rad_s = 0.0; //!< on velocity
  double current_noise_A = 0.0;      //!< on current
  int counts_per_rev = 0;            //!< > 0: position quantised to 2 pi / counts (after noise)
  bool position = true, velocity = false, current = true;  //!< channels written
  unsigned seed = 1;
  //! Glitches: this many samples (seeded, distinct, not the first) of a written channel (each
  //! picks one) get +-spike_sigmas times that channel's noise std (or its quantization step, or
  //! 1e-3 of its range when noiseless). Drawn from their own generator, so a record without spikes
  //! is the same as before.
  int spikes = 0;
  double spike_sigmas = 20.0;
};

//! Exact-ZOH simulation from rest of the joint at the given input, then sensor noise.
//! plant: the initial state and the motor terms (Coulomb friction, voltage offset and dead zone,
//! input delay) of the simulation (analysis/simulate.hpp).
Measurement synthesize(const model::JointParams& joint, const std::vector<double>& t_s,
                       const std::vector<double>& voltage_V, const SensorOptions& sensors,
                       const analysis::SimulateOptions& plant = {});

}  // namespace jointdyn::identify
