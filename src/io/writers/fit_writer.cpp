// jointdyn/io/writers/fit_writer.cpp
#include "io/writers/fit_writer.hpp"

#include <cmath>
#include <sstream>

#include "io/writers/joint_writer.hpp"
#include "io/text/text.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::io {
namespace {
using identify::kNumParams;

std::string yq(const std::string& s) { return yaml_quoted(s); }
std::string ynum(double v) { return yaml_number(v); }
bool shown(const identify::FitSummary& s, int i) { return s.fixed[static_cast<size_t>(i)] || s.identifiable[static_cast<size_t>(i)]; }

//! The motor terms and the delay (issue 11) as lines of the text report; empty when off.
std::string motor_text(const identify::FitSummary& s) {
  std::ostringstream o;
  if (!s.motor_terms.empty()) o << "motor terms (voltage-driven model):\n";
  for (const auto& t : s.motor_terms) {
    o << "  " << t.name << " = ";
    if (t.fixed) o << format_number(t.value, 6) << " " << t.unit << " (fixed)";
    else if (!t.identifiable) o << "(" << format_number(t.value, 6) << ") " << t.unit << " NOT identifiable from these data";
    else o << format_number(t.value, 6) << " +- " << format_number(t.stddev, 3) << " " << t.unit;
    o << "  " << t.meaning << (t.at_bound ? ", at its bound 0" : "") << "\n";
  }
  if (s.has_delay()) {
    const auto& d = s.delay;
    o << "input delay: " << d.samples << " samples (" << format_number(d.seconds, 4) << " s)";
    if (d.estimated) {
      o << ", estimated over 0.." << d.max_samples;
      if (std::isfinite(d.stddev_samples)) o << ", std " << format_number(d.stddev_samples, 2) << " samples";
      o << (d.identifiable ? "" : ", NOT identifiable from these data");
    } else {
      o << ", given";
    }
    o << "\n";
  }
  return o.str();
}

Json motor_terms_json(const identify::FitSummary& s) {
  Json out = Json::object();
  for (const auto& t : s.motor_terms) {
    const bool known = t.fixed || t.identifiable;
    out[t.name] = {{"value", known ? json_number(t.value) : Json(nullptr)},
                   {"std", json_number(t.stddev)},
                   {"identifiable", t.identifiable},
                   {"fixed", t.fixed},
                   {"unit", t.unit},
                   {"meaning", t.meaning},
                   {"at_bound", t.at_bound}};
    if (!known) out[t.name]["representative"] = json_number(t.value);
  }
  return out;
}

Json input_delay_json(const identify::FitSummary& s) {
  const auto& d = s.delay;
  Json prof = Json::array();
  for (double v : d.profile) prof.push_back(json_number(v));
  return {{"samples", d.samples},
          {"seconds", json_number(d.seconds)},
          {"estimated", d.estimated},
          {"max_samples", d.max_samples},
          {"std_samples", json_number(d.stddev_samples)},
          {"fractional_samples", json_number(d.fractional_samples)},
          {"identifiable", d.estimated ? d.identifiable : false},
          {"profile_neg2_log_likelihood", prof}};
}
}  // namespace

std::string fit_yaml(const identify::FitSummary& s, const FitContext& c) {
  std::ostringstream o;
  o << "# Written by `jointdyn fit`: a joint model identified from data; `fit:` holds how well it is\n"
       "# determined. Load it with margins, bode, sweep, design or simulate.\n";
  if (!s.all_identifiable)
    o << "# WARNING: not every parameter is determined by the data (see fit.undetermined); those\n"
         "# values are one of many that fit equally well. " << s.advice << "\n";
  const model::JointParams joint = identify::fitted_joint(s, c.joint_name);  // link-side totals
  JointYamlOptions jo;
  jo.comment = [&](const model::JointField& f) -> std::string {
    const int i = identify::param_index(f.name);
    if (i < 0 || f.name != std::string(identify::param_name(i))) return "";
    const size_t u = static_cast<size_t>(i);
    if (s.fixed[u]) return "fixed";
    if (!s.identifiable[u]) return "NOT identifiable from these data";
    return "+- " + format_number(s.stddev[u], 3) + " (1 sigma)";
  };
  o << "joint:\n" << joint_yaml(joint, jo);
  o << "fit:\n";
  o << "  method: " << yq(c.method) << "\n";
  o << "  status: " << identify::to_string(s.status) << "\n";
  o << "  message: " << yq(s.message) << "\n";
  o << "  data_files: [";
  for (size_t k = 0; k < c.data_files.size(); ++k) o << (k ? ", " : "") << yq(c.data_files[k]);
  o << "]\n";
  if (!c.config.empty()) o << "  config: " << yq(c.config) << "\n";
  o << "  ke_tied_to_kt: " << (s.tied_ke ? "true" : "false") << "\n";
  o << "  identifiable: " << (s.all_identifiable ? "true" : "false") << "\n";
  o << "  undetermined: [";
  for (size_t k = 0; k < s.undetermined.size(); ++k) o << (k ? ", " : "") << s.undetermined[k];
  o << "]\n";
  o << "  parameters:\n";
  for (int i = 0; i < kNumParams; ++i) {
    const size_t u = static_cast<size_t>(i);
    o << "    " << identify::param_name(i) << ": {value: " << ynum(s.params[u]) << ", std: " << ynum(s.stddev[u])
      << ", identifiable: " << (s.identifiable[u] ? "true" : "false") << ", fixed: " << (s.fixed[u] ? "true" : "false")
      << ", unit: " << yq(identify::param_unit(i)) << "}\n";
  }
  for (const auto& t : s.motor_terms)
    o << "    " << t.name << ": {value: " << ynum(t.value) << ", std: " << ynum(t.stddev)
      << ", identifiable: " << (t.identifiable ? "true" : "false") << ", fixed: " << (t.fixed ? "true" : "false")
      << ", unit: " << yq(t.unit) << ", meaning: " << yq(t.meaning) << "}\n";
  if (s.has_delay())
    o << "  input_delay: {samples: " << s.delay.samples << ", seconds: " << ynum(s.delay.seconds)
      << ", estimated: " << (s.delay.estimated ? "true" : "false") << ", std_samples: " << ynum(s.delay.stddev_samples)
      << "}\n";
  o << "  combinations:\n";
  for (const auto& cb : s.combinations)
    o << "    " << cb.name << ": {value: " << ynum(cb.value) << ", std: " << ynum(cb.stddev)
      << ", determined: " << (cb.determined ? "true" : "false") << ", unit: " << yq(cb.unit) << "}\n";
  o << "  fit_percent:\n";
  for (const auto& ch : s.totals) o << "    " << ch.channel << ": " << ynum(ch.fit_percent) << "\n";
  o << "  rms:\n";
  for (const auto& ch : s.totals) o << "    " << ch.channel << ": " << ynum(ch.rms) << "\n";
  o << "  solver: {iterations: " << s.iterations << ", starts: " << s.starts << ", time_s: " << ynum(s.total_time_s)
    << ", termination: " << yq(s.termination) << ", reduced_chi2: " << ynum(s.reduced_chi2) << "}\n";
  return o.str();
}

Json fit_json(const identify::FitSummary& s, const FitContext& c) {
  Json j;
  j["status"] = identify::to_string(s.status);
  j["message"] = s.message;
  Json params = Json::object();
  for (int i = 0; i < kNumParams; ++i) {
    const size_t u = static_cast<size_t>(i);
    Json p;
    p["value"] = shown(s, i) ? json_number(s.params[u]) : Json(nullptr);
    p["std"] = json_number(s.stddev[u]);
    p["identifiable"] = s.identifiable[u];
    p["fixed"] = s.fixed[u];
    p["unit"] = identify::param_unit(i);
    if (!shown(s, i)) p["representative"] = json_number(s.params[u]);
    if (i == identify::kKe && s.tied_ke) p["tied_to"] = "Kt";
    params[identify::param_name(i)] = p;
  }
  // The motor terms (Fc, offset, deadzone) with the same fields as J..Ke and the IDIM-LS path.
  const Json terms = motor_terms_json(s);
  for (auto it = terms.begin(); it != terms.end(); ++it) params[it.key()] = it.value();
  j["parameters"] = params;
  if (s.has_delay()) j["input_delay"] = input_delay_json(s);
  Json comb = Json::object();
  for (const auto& cb : s.combinations) {
    comb[cb.name] = {{"value", json_number(cb.value)},
                     {"std", json_number(cb.stddev)},
                     {"determined", cb.determined},
                     {"unit", cb.unit},
                     {"formula", cb.formula}};
  }
  j["combinations"] = comb;
  Json fp = Json::object(), rms = Json::object(), noise = Json::object();
  for (const auto& ch : s.totals) {
    fp[ch.channel] = json_number(ch.fit_percent);
    rms[ch.channel] = json_number(ch.rms);
    noise[ch.channel] = {{"value", json_number(ch.noise)},
                         {"source", identify::to_string(ch.noise_source)},
                         {"start", json_number(ch.noise_start)},
                         {"lattice_step", json_number(ch.lattice_step)}};
  }
  j["fit_percent"] = fp;
  j["rms"] = rms;
  j["noise"] = noise;
  Json why = Json::object();
  for (const auto& u : s.undetermined)
    why[u] = "not determined by these data" + (s.advice.empty() ? std::string() : ": " + s.advice);
  j["not_identifiable"] = why;
  j["identifiable"] = s.all_identifiable;
  j["undetermined"] = s.undetermined;
  j["advice"] = s.advice;
  Json corr = Json::object();
  for (int a = 0; a < kNumParams; ++a) {
    Json row = Json::object();
    for (int b = 0; b < kNumParams; ++b) row[identify::param_name(b)] = json_number(s.correlation[static_cast<size_t>(a)][static_cast<size_t>(b)]);
    corr[identify::param_name(a)] = row;
  }
  j["correlation"] = corr;
  Json recs = Json::array();
  for (const auto& r : s.records) {
    Json jr;
    jr["source"] = r.source;
    Json chs = Json::object();
    for (const auto& ch : r.channels)
      chs[ch.channel] = {{"fit_percent", json_number(ch.fit_percent)}, {"rms", json_number(ch.rms)},
                         {"noise", json_number(ch.noise)}, {"noise_source", identify::to_string(ch.noise_source)},
                         {"lattice_step", json_number(ch.lattice_step)}, {"samples", ch.samples}};
    jr["channels"] = chs;
    jr["x0"] = {r.x0[0], r.x0[1], r.x0[2]};
    jr["offsets"] = {r.offsets[0], r.offsets[1], r.offsets[2]};
    recs.push_back(jr);
  }
  j["records"] = recs;
  Json outl = Json::array();
  for (const auto& o : s.outliers)
    outl.push_back({{"source", o.source}, {"channel", o.channel}, {"count", o.count}, {"samples", o.samples},
                    {"sigma", json_number(o.sigma)}, {"worst_sigmas", json_number(o.worst_sigmas)},
                    {"times_s", o.times_s}, {"lines", o.lines}});
  j["outliers"] = outl;
  Json sv = Json::array();
  for (double v : s.singular_values) sv.push_back(json_number(v));
  Json stages = Json::array();
  for (const auto& st : s.stages)
    stages.push_back({{"samples", static_cast<double>(st.samples)}, {"iterations", st.iterations}, {"starts", st.starts},
                      {"used", st.used}});
  j["solver"] = {{"iterations", s.iterations},
                 {"time_s", json_number(s.total_time_s)},
                 {"termination", s.termination},
                 {"starts", s.starts},
                 {"best_start", s.best_start + 1},
                 {"initial_cost", json_number(s.initial_cost)},
                 {"final_cost", json_number(s.final_cost)},
                 {"reduced_chi2", json_number(s.reduced_chi2)},
                 {"covariance", s.covariance_source},
                 {"covariance_estimator", s.covariance_estimator},
                 {"num_residuals", s.num_residuals},
                 {"num_free", s.num_free},
                 {"noise_refits", s.noise_refits},
                 {"robust_refit", s.robust_refit},
                 {"coarse_stages", stages},
                 {"singular_values", sv}};
  j["data"] = c.data_files;
  j["method"] = c.method;
  return j;
}

std::vector<std::string> fit_warnings(const identify::FitResult& r, const FitContext& c) {
  std::vector<std::string> w = c.warnings;
  if (r.family == identify::ModelFamily::VoltageDriven) w.insert(w.end(), r.voltage.warnings.begin(), r.voltage.warnings.end());
  return w;
}

namespace {
std::string warnings_text(const std::vector<std::string>& w) {
  std::string t;
  for (const auto& x : w) t += "warning: " + x + "\n";
  return t;
}
}  // namespace

std::string fit_text(const identify::FitSummary& s, const FitContext& c) {
  std::string files;
  for (const auto& f : c.data_files) files += (files.empty() ? "" : ", ") + f;
  std::vector<std::string> w = c.warnings;
  w.insert(w.end(), s.warnings.begin(), s.warnings.end());
  return "jointdyn fit: " + files + "\n" + warnings_text(w) + s.FullReport() + motor_text(s);
}

std::string fit_csv(const identify::FitSummary& s) {
  std::vector<std::vector<std::string>> rows{{"parameter", "value", "std", "identifiable", "fixed", "unit"}};
  for (int i = 0; i < kNumParams; ++i) {
    const size_t u = static_cast<size_t>(i);
    rows.push_back({identify::param_name(i), shown(s, i) ? format_double(s.params[u]) : "",
                    std::isnan(s.stddev[u]) ? "" : format_double(s.stddev[u]), s.identifiable[u] ? "true" : "false",
                    s.fixed[u] ? "true" : "false", identify::param_unit(i)});
  }
  for (const auto& cb : s.combinations)
    rows.push_back({cb.name, format_double(cb.value), std::isnan(cb.stddev) ? "" : format_double(cb.stddev),
                    cb.determined ? "true" : "false", "false", cb.unit});
  return format_csv(rows);
}

// ---- mechanical (IDIM-LS) fits ----

Json mechanical_parameters_json(const std::vector<identify::FittedParameter>& ps, bool prismatic) {
  Json j = Json::object();
  for (const auto& p : ps)
    j[p.name] = {{"value", json_number(p.value)},
                 {"std", json_number(p.stddev)},
                 {"identifiable", p.identifiable},
                 {"fixed", p.fixed},
                 {"unit", p.unit},
                 {"relative_std_pct", json_number(100.0 * p.stddev / std::abs(p.value))},
                 {"meaning", identify::mechanical_param_meaning(p.name, prismatic)}};
  return j;
}

std::vector<std::vector<std::string>> mechanical_parameters_rows(const std::vector<identify::FittedParameter>& ps,
                                                                 bool prismatic) {
  std::vector<std::vector<std::string>> rows{{"param", "value", "std", "rel. std %", "unit", "meaning"}};
  for (const auto& p : ps) {
    const bool no_std = std::isnan(p.stddev);
    rows.push_back({p.name, format_number(p.value, 6), no_std ? std::string("fixed") : format_number(p.stddev, 4),
                    no_std ? std::string("-") : format_number(100.0 * p.stddev / std::abs(p.value), 3), p.unit,
                    identify::mechanical_param_meaning(p.name, prismatic)});
  }
  return rows;
}

Json mechanical_not_identifiable_json(const ExperimentConfig& c) {
  const std::string why = std::string("the record is ") + to_string(c.input) + "-driven: the amplifier imposes the " +
                          (c.input == InputKind::Current ? "current" : "drive") +
                          ", so the armature voltage equation (R, L, back-EMF) never enters the data";
  Json j = Json::object();
  for (const char* p : {"R", "L", "Ke"}) j[p] = why;
  if (c.input == InputKind::Current)
    j["Kt"] = "not identified: given as drive_gain (" + format_double(c.idim.input_gain) +
              "); only the products J/Kt, B/Kt, ... are determined by a current-driven record";
  return j;
}

std::string idim_processing_text(const identify::IdimOptions& o) {
  return "Butterworth order " + std::to_string(o.filter_order) + " at " + format_number(o.cutoff_Hz, 4) +
         " Hz (filtfilt), central differences, " + std::to_string(o.edge_samples) +
         " edge samples dropped, decimation x" + std::to_string(o.decimation);
}

Json idim_processing_json(const identify::IdimOptions& o) {
  return {{"filter", "butterworth"},     {"filter_order", o.filter_order}, {"cutoff_Hz", o.cutoff_Hz},
          {"zero_phase", true},          {"derivatives", "central differences"},
          {"edge_samples", o.edge_samples}, {"decimation", o.decimation}};
}

namespace {

std::vector<identify::FittedParameter> idim_parameters(const identify::IdimSummary& s, bool prismatic) {
  std::vector<identify::FittedParameter> p;
  if (s.status != identify::IdimStatus::Solved) return p;
  for (size_t i = 0; i < s.names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const bool f = i < s.is_fixed.size() && s.is_fixed[i];
    p.push_back({s.names[i], identify::mechanical_param_unit(s.names[i], prismatic), s.theta(k), s.stddev(k), f,
                 !f && std::isfinite(s.stddev(k))});
  }
  return p;
}

double residual_rms(const identify::IdimSummary& s) {
  if (s.predicted.empty() || s.predicted.size() != s.signals.force.size()) return identify::kNaN;
  double ss = 0.0;
  for (size_t k = 0; k < s.predicted.size(); ++k) ss += std::pow(s.signals.force[k] - s.predicted[k], 2);
  return std::sqrt(ss / static_cast<double>(s.predicted.size()));
}

std::string files_text(const std::vector<std::string>& files) {
  std::string t;
  for (const auto& f : files) t += (t.empty() ? "" : ", ") + f;
  return t;
}

}  // namespace

Json mechanical_fit_json(const identify::IdimSummary& s, const FitContext& c) {
  const ExperimentConfig& e = *c.experiment;
  const bool solved = s.status == identify::IdimStatus::Solved;
  Json j;
  j["status"] = identify::to_string(s.status);
  j["message"] = s.message;
  j["parameters"] = mechanical_parameters_json(idim_parameters(s, e.prismatic), e.prismatic);
  j["not_identifiable"] = mechanical_not_identifiable_json(e);
  j["identifiable"] = solved;
  j["undetermined"] = s.weak;
  j["fit_percent"] = {{"force", json_number(s.fit_pct)}};
  j["rms"] = {{"force", json_number(residual_rms(s))}};
  j["relative_error_pct"] = json_number(s.relative_error_pct);
  j["condition_number"] = json_number(s.condition_number);
  j["residual_std"] = json_number(s.sigma);
  j["residual_unit"] = e.force_si();
  j["rows_used"] = s.rows_used;
  j["samples"] = s.signals.raw_rows;
  j["sample_rate_Hz"] = json_number(s.signals.sample_rate_Hz);
  j["experiment"] = e.name;
  j["model"] = identify::mechanical_model_equation(e.idim.terms);
  j["input"] = to_string(e.input);
  j["joint_type"] = e.prismatic ? "prismatic" : "revolute";
  j["drive_gain"] = e.idim.input_gain;
  j["processing"] = idim_processing_json(e.idim);
  const bool robust = s.loss != identify::LossKind::Squared;
  j["solver"] = {{"loss", identify::to_string(s.loss)},
                 {"loss_scale", robust ? json_number(e.idim.loss_scale) : Json(nullptr)},
                 {"loss_scale_force", json_number(s.loss_scale_force)},
                 {"irls_iterations", s.irls_iterations},
                 {"irls_converged", s.irls_converged},
                 {"downweighted_rows", s.downweighted_rows}};
  j["data"] = c.data_files;
  j["config"] = c.config;
  j["method"] = s.method;
  return j;
}

std::string mechanical_fit_text(const identify::IdimSummary& s, const FitContext& c) {
  const ExperimentConfig& e = *c.experiment;
  const std::string fu = e.force_si();
  std::string out = "jointdyn fit: " + c.config + " on " + files_text(c.data_files) + "\n";
  out += "experiment " + e.name + ": " + to_string(e.input) + "-driven " + (e.prismatic ? "prismatic" : "revolute") +
         " joint, gain " + format_double(e.idim.input_gain) + " " + fu + " per input unit\n";
  out += "method: " + s.method + " (" + idim_processing_text(e.idim) + ")\n";
  if (s.loss != identify::LossKind::Squared)
    out += "loss:   " + std::string(identify::to_string(s.loss)) + " at " + format_number(e.idim.loss_scale, 4) +
           " robust residual stds, by IRLS (" + std::to_string(s.irls_iterations) + " reweighted solves, " +
           std::to_string(s.downweighted_rows) + " rows down-weighted)\n";
  out += "model:  " + identify::mechanical_model_equation(e.idim.terms) + "\n";
  if (s.status != identify::IdimStatus::Solved) return out + "\n" + s.BriefReport() + "\n";
  out += "\n" + format_table(mechanical_parameters_rows(idim_parameters(s, e.prismatic), e.prismatic));
  out += "\nrelative error " + format_number(s.relative_error_pct, 4) + " % (100 ||F - X theta|| / ||F||), fit " +
         format_number(s.fit_pct, 4) + " %, residual std " + format_number(s.sigma, 4) + " " + fu +
         "\ncondition number of the regressor " + format_number(s.condition_number, 4) + ", " +
         std::to_string(s.rows_used) + " rows after decimation (" + std::to_string(s.signals.raw_rows) + " samples at " +
         format_number(s.signals.sample_rate_Hz, 5) + " Hz)\n";
  out += "not identifiable: R, L, Ke (a " + std::string(to_string(e.input)) +
         "-driven record carries no electrical dynamics)";
  if (e.input == InputKind::Current) out += "; Kt is the given drive_gain";
  return out + "\n";
}

std::string mechanical_fit_csv(const identify::IdimSummary& s, const FitContext& c) {
  std::vector<std::vector<std::string>> rows{{"parameter", "value", "std", "identifiable", "fixed", "unit"}};
  for (const auto& p : idim_parameters(s, c.experiment->prismatic))
    rows.push_back({p.name, format_double(p.value), std::isnan(p.stddev) ? "" : format_double(p.stddev),
                    p.identifiable ? "true" : "false", p.fixed ? "true" : "false", p.unit});
  return format_csv(rows);
}

// ---- either family ----

std::string fit_report(const identify::FitResult& r, const FitContext& c, ReportFormat format) {
  const bool mech = r.family == identify::ModelFamily::Mechanical;
  switch (format) {
    case ReportFormat::Json: {
      Json j = mech ? mechanical_fit_json(r.mechanical, c) : fit_json(r.voltage, c);
      j["warnings"] = fit_warnings(r, c);  // always present: [] when there is nothing to say
      j["units"] = "SI";  // the report's JSON never follows --units (each unit is in its key or "unit")
      return dump_json(j) + "\n";
    }
    case ReportFormat::Csv: return mech ? mechanical_fit_csv(r.mechanical, c) : fit_csv(r.voltage);
    case ReportFormat::Table:
      return mech ? warnings_text(c.warnings) + mechanical_fit_text(r.mechanical, c) : fit_text(r.voltage, c);
  }
  return "";
}

std::string fit_result_yaml(const identify::FitResult& r, const FitContext& c) {
  if (r.family == identify::ModelFamily::VoltageDriven) return fit_yaml(r.voltage, c);
  const identify::IdimSummary& s = r.mechanical;
  MechanicalFit fit;
  fit.experiment = *c.experiment;
  fit.method = s.method;
  fit.loss = identify::to_string(s.loss);
  fit.fitted_on = c.data_files.empty() ? "" : c.data_files.front();
  for (const auto& p : r.parameters) {
    fit.names.push_back(p.name);
    fit.values.push_back(p.value);
    fit.stddev.push_back(p.stddev);
    fit.units.push_back(p.unit);
    fit.fixed.push_back(p.fixed);
  }
  return mechanical_fit_yaml(fit, c.config, s.relative_error_pct, s.condition_number);
}

}  // namespace jointdyn::io
