// jointdyn/pipeline/validate_report.cpp
#include "pipeline/validate_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/writers/fit_writer.hpp"
#include "io/text/text.hpp"

namespace jointdyn::pipeline {
namespace {

io::Json threshold_json(const ValidateSummary& s) {
  return s.max_error_pct >= 0.0 ? io::json_number(s.max_error_pct) : io::Json(nullptr);
}

io::Json mechanical_json(const ValidationModel& model, const ValidateSummary& s) {
  const io::MechanicalFit& fit = *model.mechanical;
  const io::ExperimentConfig& cfg = fit.experiment;
  io::Json recs = io::Json::array();
  for (const auto& r : s.mechanical_records) {
    io::Json j = {{"data", r.path},
                  {"samples", r.samples},
                  {"rows_used", r.prediction.predicted.size()},
                  {"force_relative_error_pct", io::json_number(r.prediction.relative_error_pct)},
                  {"force_fit_percent", io::json_number(r.prediction.fit_pct)}};
    if (r.closed_loop)
      j["closed_loop"] = {{"added_input", r.added_input},
                          {"position_relative_error_pct", io::json_number(r.position_error_pct)},
                          {"position_fit_percent", io::json_number(r.position_fit_pct)},
                          {"velocity_relative_error_pct", io::json_number(r.velocity_error_pct)},
                          {"force_relative_error_pct", io::json_number(r.force_error_cl_pct)}};
    else
      j["closed_loop"] = nullptr;
    recs.push_back(j);
  }
  return {{"fit", model.path},
          {"fitted_on", fit.fitted_on},
          {"method", fit.method},
          {"model", identify::mechanical_model_equation(cfg.idim.terms)},
          {"parameters", io::mechanical_parameters_json(fit.parameters(), cfg.prismatic)},
          {"processing", io::idim_processing_json(cfg.idim)},
          {"records", recs},
          {"max_error_pct", threshold_json(s)},
          {"pass", s.pass}};
}

// rms of measured - simulated over every sample, in the channel's SI unit (c.unit).
double rms_error(const ChannelCheck& c) {
  double sum = 0.0;
  const size_t n = std::min(c.measured.size(), c.simulated.size());
  for (size_t k = 0; k < n; ++k) sum += (c.measured[k] - c.simulated[k]) * (c.measured[k] - c.simulated[k]);
  return n ? std::sqrt(sum / static_cast<double>(n)) : std::numeric_limits<double>::quiet_NaN();
}

io::Json voltage_json(const ValidationModel& model, const ValidateSummary& s) {
  io::Json recs = io::Json::array();
  for (const auto& r : s.voltage_records) {
    io::Json jc = io::Json::object();
    for (const auto& c : r.channels)
      jc[c.name] = {{"fit_percent", io::json_number(c.fit_pct)},
                    {"relative_error_pct", io::json_number(c.relative_error_pct)},
                    {"rms_error", io::json_number(rms_error(c))},
                    {"unit", c.unit}};
    recs.push_back({{"data", r.source}, {"samples", r.samples}, {"channels", jc}});
  }
  return {{"fit", model.path},
          {"method", "simulation (exact ZOH) from the record's voltage"},
          {"joint", model.voltage.joints[0].name},
          {"records", recs},
          {"max_error_pct", threshold_json(s)},
          {"pass", s.pass}};
}

std::string mechanical_text(const ValidationModel& model, const ValidateSummary& s) {
  const io::MechanicalFit& fit = *model.mechanical;
  const io::ExperimentConfig& cfg = fit.experiment;
  std::string out = "jointdyn validate: " + model.path + " (" + fit.method + ", fitted on " + fit.fitted_on + ")\n";
  out += "model: " + identify::mechanical_model_equation(cfg.idim.terms) + "\n";
  out += io::format_table(io::mechanical_parameters_rows(fit.parameters(), cfg.prismatic)) + "\n";
  std::vector<std::vector<std::string>> rows{
      {"record", "force rel. err %", "force fit %", "closed loop: q err %", "q' err %", "force err %"}};
  for (const auto& r : s.mechanical_records)
    rows.push_back({r.path, io::format_number(r.prediction.relative_error_pct, 4),
                    io::format_number(r.prediction.fit_pct, 4),
                    r.closed_loop ? io::format_number(r.position_error_pct, 3) : "-",
                    r.closed_loop ? io::format_number(r.velocity_error_pct, 3) : "-",
                    r.closed_loop ? io::format_number(r.force_error_cl_pct, 3) : "-"});
  out += io::format_table(rows);
  out += "force: the model's " + cfg.force_si() + " from the record's filtered motion (" +
         io::idim_processing_text(cfg.idim) +
         ") vs gain * input; relative error 100 ||F - F_model|| / ||F||, fit 100 (1 - ||F - F_model|| / ||F - "
         "mean F||)\n";
  if (!s.mechanical_records.empty() && s.mechanical_records.front().closed_loop)
    out += "closed loop: the model driven by the record's reference through the controller (kp " +
           io::format_number(cfg.controller->kp_1_s, 5) + " 1/s, kv " + io::format_number(cfg.controller->kv, 5) +
           "), compared with the measured position [" + cfg.position_si() + "], speed and force\n";
  if (s.max_error_pct >= 0.0)
    out += std::string(s.pass ? "PASS" : "FAIL") + ": force relative error " + (s.pass ? "<=" : ">") + " " +
           io::format_number(s.max_error_pct, 4) + " %\n";
  return out;
}

std::string voltage_text(const ValidationModel& model, const ValidateSummary& s, const units::DisplayUnits& shown) {
  std::vector<std::vector<std::string>> rows{{"record", "channel", "fit %", "rel. err %", "rms error", "unit"}};
  for (const auto& r : s.voltage_records)
    for (const auto& c : r.channels) {
      units::Quantity q{};
      const bool converts = units::channel_quantity(c.name, &q);
      rows.push_back({r.source, c.name, io::format_number(c.fit_pct, 4), io::format_number(c.relative_error_pct, 4),
                      io::format_number(converts ? shown.show(q, rms_error(c)) : rms_error(c), 4),
                      converts ? shown.label(q) : c.unit});
    }
  std::string out = "jointdyn validate: " + model.path + " (voltage-driven joint '" + model.voltage.joints[0].name +
                    "', simulated with each record's voltage, exact ZOH)\n" + io::format_table(rows) +
                    "fit 100 (1 - ||y - y_model|| / ||y - mean y||), relative error 100 ||y - y_model|| / ||y||, "
                    "rms error sqrt(mean (y - y_model)^2)\n";
  if (s.max_error_pct >= 0.0)
    out += std::string(s.pass ? "PASS" : "FAIL") + ": every channel's relative error " + (s.pass ? "<=" : "> ") + " " +
           io::format_number(s.max_error_pct, 4) + " %\n";
  return out;
}

}  // namespace

io::Json validate_json(const ValidationModel& model, const ValidateSummary& s) {
  return s.mechanical ? mechanical_json(model, s) : voltage_json(model, s);
}

std::string validate_csv(const ValidationModel&, const ValidateSummary& s) {
  if (s.mechanical) {
    std::vector<std::vector<std::string>> rows{{"data", "force_relative_error_pct", "force_fit_percent",
                                                "position_relative_error_pct", "velocity_relative_error_pct",
                                                "closed_loop_force_relative_error_pct"}};
    for (const auto& r : s.mechanical_records)
      rows.push_back({r.path, io::format_double(r.prediction.relative_error_pct), io::format_double(r.prediction.fit_pct),
                      io::format_double(r.position_error_pct), io::format_double(r.velocity_error_pct),
                      io::format_double(r.force_error_cl_pct)});
    return io::format_csv(rows);
  }
  std::vector<std::vector<std::string>> rows{{"data", "channel", "fit_percent", "relative_error_pct"}};
  for (const auto& r : s.voltage_records)
    for (const auto& c : r.channels)
      rows.push_back({r.source, c.name, io::format_double(c.fit_pct), io::format_double(c.relative_error_pct)});
  return io::format_csv(rows);
}

std::string validate_text(const ValidationModel& model, const ValidateSummary& s, const units::DisplayUnits& shown) {
  return s.mechanical ? mechanical_text(model, s) : voltage_text(model, s, shown);
}

}  // namespace jointdyn::pipeline
