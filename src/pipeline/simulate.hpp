// jointdyn/pipeline/simulate.hpp: synthetic records (`jointdyn simulate`). A joint driven by a test
// input (step, PRBS, chirp: identify/excitation.hpp) or by the voltage column of a CSV
// (io::read_voltage_input), simulated from rest with the exact zero-order-hold model, then seeded
// white sensor noise and encoder quantisation (identify::synthesize); or the joint's frequency
// response on a log grid with seeded magnitude/phase noise. Returns the table and what its truth
// file states; writes nothing (io/data/simulation_files.hpp formats both files).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "io/data/simulation_files.hpp"
#include "model/joint.hpp"

namespace jointdyn::pipeline {

//! What to simulate. Fields mirror the `jointdyn simulate` flags (named in IsValid's messages).
struct SimulateRequest {
  //! step, prbs, chirp, frf (a frequency-response table), or the path of a CSV with time_s and
  //! voltage_V columns (the input; its sample times are the record's)
  std::string input = "step";
  double duration_s = 1.0;     //!< --duration: record length [s] (test inputs)
  double dt_s = 1e-4;          //!< --dt: sample period [s] (test inputs)
  double amplitude_V = 1.0;    //!< --amplitude: step height, PRBS +-level, chirp amplitude [V]
  double offset_V = 0.0;       //!< --offset: added to the input [V]
  double step_time_s = 0.0;    //!< --step-time: step instant [s]
  double prbs_bit_s = 0.01;    //!< --bit: PRBS bit duration [s]
  int prbs_order = 10;         //!< --order: PRBS LFSR order (period 2^order - 1 bits)
  double f0_hz = 0.1;          //!< --f0: chirp / frf start frequency [Hz]
  double f1_hz = 50.0;         //!< --f1: chirp / frf end frequency [Hz]
  int frf_points = 60;         //!< --points: frf frequencies, log-spaced (>= 3)
  std::string frf_output = "position";  //!< --frf-output: position, velocity or current
  double noise_position_rad = 0.0;      //!< --noise-position: position noise std [rad]
  double noise_velocity_rad_s = 0.0;    //!< --noise-velocity: velocity noise std [rad/s]
  double noise_current_A = 0.0;         //!< --noise-current: current noise std [A]
  double noise_magnitude_dB = 0.0;      //!< --noise-db: frf magnitude noise std [dB]
  double noise_phase_deg = 0.0;         //!< --noise-phase: frf phase noise std [deg]
  int counts_per_rev = 0;      //!< --quantize: > 0: position quantised to 2 pi / counts (after noise)
  long seed = 1;               //!< --seed: noise seed (>= 0)
  std::string channels = "position,current";  //!< --channels: comma-separated, of position, velocity, current
  // Real sensors and motors (issue 11); all 0 leaves a record as before, and its truth file too.
  double rest_s = 0.0;           //!< --rest: input 0 V for this long at each end of a test input [s]
  double current_step_A = 0.0;   //!< --quantize-current: > 0: current in ADC steps of this size [A] (after noise)
  int spikes = 0;                //!< --spikes: glitches in the written channels (identify::SensorOptions)
  double spike_sigmas = 20.0;    //!< --spike-size: their size in noise stds (or quantization steps)
  double coulomb_Nm = 0.0;       //!< --coulomb: Coulomb friction Fc [N m] (held per sample, stiction)
  double voltage_offset_V = 0.0; //!< --voltage-offset: added by the drive to the logged voltage [V]
  double deadzone_V = 0.0;       //!< --dead-zone: voltage dead zone half width [V]
  int input_delay_samples = 0;   //!< --input-delay: the joint sees V[k - d] [samples]

  //! False with "--flag: what is wrong" in *error (the checks that apply to this input).
  bool IsValid(std::string* error) const;
  bool is_frequency_response() const { return input == "frf"; }
};

//! A record (time_s, voltage_V and the chosen channels) or a frequency response (frequency_hz,
//! magnitude_db, phase_deg), with what its truth file states.
struct SimulateResult {
  std::vector<std::string> header;           //!< column names (SI suffixes)
  std::vector<std::vector<double>> columns;  //!< columns[c][r], in header order
  model::JointParams truth;                  //!< the joint as link-side totals (model::link_side_totals)
  io::TruthMeta meta;                        //!< how it was made (the truth file's meta: after data, model_config)
  size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
};

//! Simulate the joint. An invalid request (IsValid) and an unreadable input CSV are InputErrors.
SimulateResult simulate(const model::JointParams& joint, const SimulateRequest& request);

}  // namespace jointdyn::pipeline
