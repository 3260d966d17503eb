// jointdyn/pipeline/validate.cpp: load the fitted model, predict or simulate each record, score.
#include "pipeline/validate.hpp"

#include <Eigen/Dense>

#include "analysis/simulate.hpp"
#include "core/error.hpp"
#include "identify/idim.hpp"
#include "io/config/fit_config.hpp"

namespace jointdyn::pipeline {
namespace {

MechanicalCheck check_mechanical(const io::MechanicalFit& fit, const Eigen::VectorXd& theta, const std::string& path,
                                 const ValidateOptions& o) {
  const io::ExperimentConfig& cfg = fit.experiment;
  const io::MechanicalData d = io::read_mechanical_data(cfg, path);
  MechanicalCheck r;
  r.path = path;
  r.samples = d.record.t_s.size();
  r.prediction = identify::predict_idim(d.record, cfg.idim, theta);
  if (r.prediction.status != identify::IdimStatus::Solved) return r;
  if (!cfg.controller || d.reference.empty() || !o.closed_loop) return r;
  const identify::PositionLoop loop{cfg.controller->kp_1_s, cfg.controller->kv, cfg.controller->saturation};
  const auto sim = identify::simulate_closed_loop(cfg.idim.terms, theta, cfg.idim.input_gain, loop, d.record.t_s,
                                                  d.reference, d.record.position.front(), o.closed_loop_substeps,
                                                  d.added_input);
  r.added_input = !d.added_input.empty();
  std::vector<double> F(r.samples), Fs(r.samples);
  for (size_t k = 0; k < r.samples; ++k) {
    F[k] = cfg.idim.input_gain * d.record.input[k];
    Fs[k] = cfg.idim.input_gain * sim.input[k];
  }
  // Measured speed for comparison: the same zero-phase filter and central differences as IDIM.
  const double fs = r.prediction.signals.sample_rate_Hz;
  const auto bw = identify::butterworth_lowpass(cfg.idim.filter_order, cfg.idim.cutoff_Hz, fs);
  const std::vector<double> v_meas = identify::central_difference(identify::filtfilt(bw, d.record.position), 1.0 / fs);
  r.closed_loop = true;
  r.position_error_pct = identify::relative_error_pct(d.record.position, sim.position);
  r.position_fit_pct = identify::fit_percent(d.record.position, sim.position);
  r.velocity_error_pct = identify::relative_error_pct(v_meas, sim.velocity);
  r.force_error_cl_pct = identify::relative_error_pct(F, Fs);
  return r;
}

ValidateSummary validate_mechanical(const io::MechanicalFit& fit, const std::vector<std::string>& data,
                                    const ValidateOptions& o) {
  ValidateSummary s;
  s.mechanical = true;
  s.max_error_pct = o.max_error_pct;
  const Eigen::VectorXd theta =
      Eigen::Map<const Eigen::VectorXd>(fit.values.data(), static_cast<Eigen::Index>(fit.values.size()));
  for (const auto& path : data) {
    MechanicalCheck r = check_mechanical(fit, theta, path, o);
    if (r.prediction.status != identify::IdimStatus::Solved) {
      s.failure = path + ": " + r.prediction.message;
      s.pass = false;
      return s;
    }
    if (o.max_error_pct >= 0.0 && !(r.prediction.relative_error_pct <= o.max_error_pct)) s.pass = false;
    s.mechanical_records.push_back(std::move(r));
  }
  return s;
}

VoltageCheck check_voltage(const model::Lumped<double>& p, const identify::Measurement& m) {
  analysis::SimulateOptions so;
  so.q0_rad = m.has_position() ? m.position_rad.front() : 0.0;
  so.qd0_rad_s = m.has_velocity() ? m.velocity_rad_s.front() : 0.0;
  const analysis::Trajectory tr = analysis::simulate(p, m.t_s, m.voltage_V, so);
  VoltageCheck r;
  r.source = m.source;
  r.samples = m.size();
  auto add = [&](const char* name, const char* unit, const std::vector<double>& y, const std::vector<double>& yh) {
    if (y.empty()) return;
    r.channels.push_back(
        {name, unit, identify::fit_percent(y, yh), identify::relative_error_pct(y, yh), m.t_s, y, yh});
  };
  add("position", "rad", m.position_rad, tr.position_rad);
  add("velocity", "rad/s", m.velocity_rad_s, tr.velocity_rad_s);
  add("current", "A", m.current_A, tr.current_A);
  return r;
}

ValidateSummary validate_voltage(const ValidationModel& model, const std::vector<std::string>& data,
                                 const ValidateOptions& o) {
  const io::LoadedData d = io::read_measurements(data, model.mapping);
  if (d.time.empty())
    throw InputError(data.front(), "validate compares time-domain records; this is a frequency response");
  ValidateSummary s;
  s.max_error_pct = o.max_error_pct;
  const model::Lumped<double> p = model::lump(model.voltage.joints[0]);
  for (const auto& m : d.time) {
    VoltageCheck r = check_voltage(p, m);
    for (const auto& c : r.channels)
      if (o.max_error_pct >= 0.0 && !(c.relative_error_pct <= o.max_error_pct)) s.pass = false;
    s.voltage_records.push_back(std::move(r));
  }
  return s;
}

}  // namespace

bool ValidateOptions::IsValid(std::string* error) const {
  if (closed_loop_substeps < 1) {
    if (error) *error = "closed_loop_substeps should be >= 1";
    return false;
  }
  return true;
}

ValidationModel load_validation_model(const std::string& fit_path, const std::string& data_config) {
  ValidationModel m;
  m.path = fit_path;
  m.mechanical = io::load_mechanical_fit(fit_path);
  if (m.mechanical) {
    if (!data_config.empty())
      throw InputError("--config " + data_config, "a mechanical fit carries its own experiment: columns; drop --config");
    return m;
  }
  try {
    m.voltage = io::load_model_config(fit_path);
  } catch (const InputError& e) {
    throw InputError(e.where(), e.message() + " (validate needs a fit result: a mechanical FIT.yaml from an "
                                              "experiment: config such as configs/emps.yaml, or a joint model)");
  }
  if (m.voltage.joints.size() != 1) throw InputError(fit_path, "validate takes one joint; this config has an arm");
  if (!data_config.empty()) m.mapping = io::load_fit_config(data_config).data;
  return m;
}

ValidateSummary validate(const ValidationModel& model, const std::vector<std::string>& data,
                         const ValidateOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError("validate", err);
  if (data.empty())
    throw InputError(model.path, model.is_mechanical()
                                     ? "no record given: pass --data OTHER.csv (e.g. --data "
                                       "../shared/data/real/emps/emps_test_pulses.csv)"
                                     : "no record given: pass --data OTHER.csv");
  return model.is_mechanical() ? validate_mechanical(*model.mechanical, data, options)
                               : validate_voltage(model, data, options);
}

}  // namespace jointdyn::pipeline
