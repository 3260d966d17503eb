// jointdyn/io/fit_writer.cpp
#include "io/fit_writer.hpp"

#include <cmath>
#include <sstream>

#include "io/joint_writer.hpp"
#include "io/text.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::io {
namespace {
using identify::kNumParams;

std::string yq(const std::string& s) { return yaml_quoted(s); }
std::string ynum(double v) { return yaml_number(v); }
bool shown(const identify::FitSummary& s, int i) { return s.fixed[static_cast<size_t>(i)] || s.identifiable[static_cast<size_t>(i)]; }
}  // namespace

std::string fit_yaml(const identify::FitSummary& s, const FitContext& c) {
  std::ostringstream o;
  o << "# Written by `jointdyn fit`: a joint model identified from data; `fit:` holds how well it is\n"
       "# determined. Load it with margins, bode, sweep, design or simulate.\n";
  if (!s.all_identifiable)
    o << "# WARNING: not every parameter is determined by the data (see fit.undetermined); those\n"
         "# values are one of many that fit equally well. " << s.advice << "\n";
  model::JointParams joint;  // the fitted link-side totals J, B with R, L, Kt, Ke and the gear ratio
  joint.name = c.joint_name;
  for (int i = 0; i < kNumParams; ++i)
    model::set_field(&joint, *model::find_joint_field(identify::param_name(i)), s.params[static_cast<size_t>(i)]);
  joint.gear_ratio = s.gear_ratio;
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
  j["parameters"] = params;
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
    noise[ch.channel] = json_number(ch.noise);
  }
  j["fit_percent"] = fp;
  j["rms"] = rms;
  j["noise"] = noise;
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
                         {"noise", json_number(ch.noise)}, {"samples", ch.samples}};
    jr["channels"] = chs;
    jr["x0"] = {r.x0[0], r.x0[1], r.x0[2]};
    jr["offsets"] = {r.offsets[0], r.offsets[1], r.offsets[2]};
    recs.push_back(jr);
  }
  j["records"] = recs;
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
                 {"num_residuals", s.num_residuals},
                 {"num_free", s.num_free},
                 {"coarse_stages", stages},
                 {"singular_values", sv}};
  j["data"] = c.data_files;
  j["method"] = c.method;
  return j;
}

std::string fit_text(const identify::FitSummary& s, const FitContext& c) {
  std::string files;
  for (const auto& f : c.data_files) files += (files.empty() ? "" : ", ") + f;
  return "jointdyn fit: " + files + "\n" + s.FullReport();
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

}  // namespace jointdyn::io
