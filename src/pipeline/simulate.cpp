// jointdyn/pipeline/simulate.cpp
#include "pipeline/simulate.hpp"

#include <cmath>
#include <cstdint>
#include <random>

#include "analysis/frequency_response.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "identify/excitation.hpp"
#include "io/text/text.hpp"
#include "model/transfer_function.hpp"

namespace jointdyn::pipeline {
namespace {

bool is_test_input(const std::string& input) {
  identify::InputKind k;
  return identify::parse_input_kind(input, &k);
}

identify::ExcitationOptions excitation_options(const SimulateRequest& r) {
  identify::ExcitationOptions e;
  if (!identify::parse_input_kind(r.input, &e.kind)) e.kind = identify::InputKind::Chirp;
  e.duration_s = r.duration_s;
  e.dt_s = r.dt_s;
  e.amplitude_V = r.amplitude_V;
  e.offset_V = r.offset_V;
  e.step_time_s = r.step_time_s;
  e.prbs_bit_s = r.prbs_bit_s;
  e.prbs_order = r.prbs_order;
  e.chirp_f0_hz = r.f0_hz;
  e.chirp_f1_hz = r.f1_hz;
  return e;
}

// The sensors: noise, quantisation, seed and the channels of r.channels. False with the message
// when a channel is unknown or none is given.
bool sensor_options(const SimulateRequest& r, identify::SensorOptions* s, std::string* error) {
  s->position_noise_rad = r.noise_position_rad;
  s->velocity_noise_rad_s = r.noise_velocity_rad_s;
  s->current_noise_A = r.noise_current_A;
  s->counts_per_rev = r.counts_per_rev;
  s->seed = static_cast<unsigned>(r.seed);
  s->position = s->velocity = s->current = false;
  for (const auto& ch : io::split(r.channels, ',')) {
    if (ch == "position") s->position = true;
    else if (ch == "velocity") s->velocity = true;
    else if (ch == "current") s->current = true;
    else {
      *error = "--channels " + r.channels + ": unknown channel '" + ch + "'; use position, velocity, current";
      return false;
    }
  }
  if (!s->position && !s->velocity && !s->current) {
    *error = "--channels: give at least one channel";
    return false;
  }
  return true;
}

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

SimulateResult frequency_record(const model::JointParams& p, const SimulateRequest& r) {
  const model::Lumped<double> m = model::lump(p);
  const model::TransferFunction g = r.frf_output == "velocity" ? model::voltage_to_velocity(m)
                                    : r.frf_output == "current" ? model::voltage_to_current(m)
                                                                : model::voltage_to_position(m);
  const auto w = analysis::log_grid(r.f0_hz * units::kRadPerSecPerHz, r.f1_hz * units::kRadPerSecPerHz, r.frf_points);
  const auto fr = analysis::frequency_response(g, w);
  std::mt19937_64 rng(static_cast<uint64_t>(r.seed));
  std::normal_distribution<double> gn(0.0, 1.0);
  SimulateResult out;
  out.header = {"frequency_hz", "magnitude_db", "phase_deg"};
  out.columns.assign(3, {});
  for (const auto& pt : fr) {
    out.columns[0].push_back(pt.w_rad_s / units::kRadPerSecPerHz);
    // Magnitude noise is drawn before phase noise at each frequency (the seeded sequence).
    out.columns[1].push_back(pt.magnitude_dB + r.noise_magnitude_dB * gn(rng));
    out.columns[2].push_back(pt.phase_deg + r.noise_phase_deg * gn(rng));
  }
  return out;
}

SimulateResult time_record(const model::JointParams& p, const SimulateRequest& r) {
  std::vector<double> t, V;
  if (is_test_input(r.input)) {
    const identify::ExcitationOptions e = excitation_options(r);
    t = identify::time_grid(e.duration_s, e.dt_s);
    V = identify::excitation(t, e);
  } else {
    io::VoltageInput in = io::read_voltage_input(r.input);
    t = std::move(in.t_s);
    V = std::move(in.voltage_V);
  }
  identify::SensorOptions s;
  std::string err;
  if (!sensor_options(r, &s, &err)) throw InputError("", err);  // IsValid checked it already
  if (is_test_input(r.input) && r.rest_s > 0)
    for (size_t k = 0; k < t.size(); ++k)
      if (t[k] < r.rest_s || t[k] > t.back() - r.rest_s) V[k] = 0.0;
  analysis::SimulateOptions plant;
  plant.coulomb_Nm = r.coulomb_Nm;
  plant.voltage_offset_V = r.voltage_offset_V;
  plant.deadzone_V = r.deadzone_V;
  plant.input_delay_samples = r.input_delay_samples;
  s.spikes = r.spikes;
  s.spike_sigmas = r.spike_sigmas;
  identify::Measurement m = identify::synthesize(p, t, V, s, plant);
  if (r.current_step_A > 0)
    for (double& i : m.current_A) i = r.current_step_A * std::round(i / r.current_step_A);
  SimulateResult out;
  out.header = {"time_s", "voltage_V"};
  out.columns = {std::move(t), std::move(V)};
  if (s.position) {
    out.header.push_back("position_rad");
    out.columns.push_back(std::move(m.position_rad));
  }
  if (s.velocity) {
    out.header.push_back("velocity_rad_s");
    out.columns.push_back(std::move(m.velocity_rad_s));
  }
  if (s.current) {
    out.header.push_back("current_A");
    out.columns.push_back(std::move(m.current_A));
  }
  return out;
}

// The meta: block of the truth file: the settings that shaped this kind of record.
io::TruthMeta truth_meta(const SimulateRequest& r) {
  io::TruthMeta meta;
  meta.add_word("input", r.input);
  if (r.is_frequency_response()) {
    meta.add_word("output", r.frf_output);
    meta.add_number("f0_hz", r.f0_hz);
    meta.add_number("f1_hz", r.f1_hz);
    meta.add_integer("points", r.frf_points);
    meta.add_number("noise_db", r.noise_magnitude_dB);
    meta.add_number("noise_phase_deg", r.noise_phase_deg);
  } else {
    meta.add_number("duration_s", r.duration_s);
    meta.add_number("dt_s", r.dt_s);
    meta.add_number("amplitude_V", r.amplitude_V);
    meta.add_number("offset_V", r.offset_V);
    meta.add_list("channels", r.channels);
    meta.add_number("noise_position_rad", r.noise_position_rad);
    meta.add_number("noise_velocity_rad_s", r.noise_velocity_rad_s);
    meta.add_number("noise_current_A", r.noise_current_A);
    meta.add_integer("quantize_counts_per_rev", r.counts_per_rev);
    // Only when used, so the other records' truth files stay as they were.
    if (r.rest_s > 0) meta.add_number("rest_s", r.rest_s);
    if (r.current_step_A > 0) meta.add_number("quantize_current_A", r.current_step_A);
    if (r.spikes > 0) meta.add_integer("spikes", r.spikes), meta.add_number("spike_sigmas", r.spike_sigmas);
    if (r.coulomb_Nm != 0) meta.add_number("Fc_Nm", r.coulomb_Nm);
    if (r.voltage_offset_V != 0) meta.add_number("voltage_offset_V", r.voltage_offset_V);
    if (r.deadzone_V != 0) meta.add_number("deadzone_V", r.deadzone_V);
    if (r.input_delay_samples != 0) meta.add_integer("input_delay_samples", r.input_delay_samples);
    if (r.input == "prbs") {
      meta.add_number("prbs_bit_s", r.prbs_bit_s);
      meta.add_integer("prbs_order", r.prbs_order);
    }
    if (r.input == "chirp") {
      meta.add_number("chirp_f0_hz", r.f0_hz);
      meta.add_number("chirp_f1_hz", r.f1_hz);
    }
  }
  meta.add_integer("seed", r.seed);
  return meta;
}

}  // namespace

bool SimulateRequest::IsValid(std::string* error) const {
  // The rows a record may have: what io::CsvOptions::max_rows reads back (README "Limits"); a
  // time record's samples are bounded the same way by identify::ExcitationOptions.
  constexpr double kMaxRows = 50'000'000;
  if (is_frequency_response() && frf_points > kMaxRows)
    return fail(error, "--points " + std::to_string(frf_points) + ": at most 50000000 frequencies (the rows a record may have)");
  if (is_frequency_response()) {
    if (!(f0_hz > 0 && f1_hz > f0_hz)) return fail(error, "--f0/--f1: need 0 < f0 < f1 (Hz)");
    if (frf_points < 3) return fail(error, "--points: need at least 3 frequencies");
    if (frf_output != "position" && frf_output != "velocity" && frf_output != "current")
      return fail(error, "--frf-output " + frf_output + ": use position, velocity or current");
    if (!(noise_magnitude_dB >= 0)) return fail(error, "--noise-db: need a std >= 0 (dB)");
    if (!(noise_phase_deg >= 0)) return fail(error, "--noise-phase: need a std >= 0 (deg)");
  } else {
    if (is_test_input(input)) {
      std::string err;
      if (!excitation_options(*this).IsValid(&err)) return fail(error, "--input " + input + ": " + err);
    }
    identify::SensorOptions s;
    std::string err;
    if (!sensor_options(*this, &s, &err)) return fail(error, err);
    if (!(noise_position_rad >= 0)) return fail(error, "--noise-position: need a std >= 0 (rad)");
    if (!(noise_velocity_rad_s >= 0)) return fail(error, "--noise-velocity: need a std >= 0 (rad/s)");
    if (!(noise_current_A >= 0)) return fail(error, "--noise-current: need a std >= 0 (A)");
    if (counts_per_rev < 0) return fail(error, "--quantize: need counts per revolution >= 0 (0: none)");
    if (!(rest_s >= 0)) return fail(error, "--rest: need a duration >= 0 (s)");
    if (!(current_step_A >= 0)) return fail(error, "--quantize-current: need an ADC step >= 0 (A)");
    if (spikes < 0) return fail(error, "--spikes: need a count >= 0");
    if (!(spike_sigmas > 0)) return fail(error, "--spike-size: need a size > 0 (noise stds)");
    if (!(coulomb_Nm >= 0) || !std::isfinite(coulomb_Nm)) return fail(error, "--coulomb: need Fc >= 0 (N m)");
    if (!std::isfinite(voltage_offset_V)) return fail(error, "--voltage-offset: need a finite offset (V)");
    if (!(deadzone_V >= 0) || !std::isfinite(deadzone_V)) return fail(error, "--dead-zone: need a half width >= 0 (V)");
    if (input_delay_samples < 0) return fail(error, "--input-delay: need a delay >= 0 (samples)");
  }
  if (seed < 0) return fail(error, "--seed: need a seed >= 0");
  return true;
}

SimulateResult simulate(const model::JointParams& joint, const SimulateRequest& request) {
  std::string err;
  if (!request.IsValid(&err)) throw InputError("", err);
  SimulateResult out = request.is_frequency_response() ? frequency_record(joint, request) : time_record(joint, request);
  // Noise or parameters beyond a double's range (--noise-position 1e308) give inf cells, which no
  // reader takes back: refused rather than written.
  for (size_t c = 0; c < out.columns.size(); ++c)
    for (size_t k = 0; k < out.columns[c].size(); ++k)
      if (!std::isfinite(out.columns[c][k]))
        throw InputError("", "column '" + out.header[c] + "' row " + std::to_string(k + 1) + " would be " +
                                 io::format_double(out.columns[c][k]) +
                                 ": the noise levels or the joint's parameters are too large for a double");
  out.truth = model::link_side_totals(joint);
  out.meta = truth_meta(request);
  return out;
}

}  // namespace jointdyn::pipeline
