// jointdyn/io/writers/loop_json.cpp
#include "io/writers/loop_json.hpp"

namespace jointdyn::io {

namespace {
Json coefficients(const Poly& p) {
  Json a = Json::array();
  for (double c : p) a.push_back(c);
  return a;
}
}  // namespace

Json loop_json(const std::string& name, const model::TransferFunction& tf, bool from_joint,
               const analysis::LoopReport& r, const AnalysisSettings& a) {
  const auto& m = r.margins;
  Json j;
  j["name"] = name;
  // dt_s = 0: num/den in s; dt_s > 0: in z (a discrete loop sampled every dt_s).
  j["transfer_function"] = {{"num", coefficients(tf.num)}, {"den", coefficients(tf.den)}, {"delay_s", tf.delay_s},
                            {"dt_s", tf.dt_s},
                            {"output", from_joint ? analysis::to_string(a.output) : "given"}};
  j["gm"] = json_number(m.gm);
  j["gm_db"] = json_number(m.gm_dB);
  j["wg_rad_s"] = json_number(m.wg_rad_s);
  j["pm_deg"] = json_number(m.pm_deg);
  j["wp_rad_s"] = json_number(m.wp_rad_s);
  if (tf.discrete()) j["nyquist_rad_s"] = json_number(3.14159265358979323846 / tf.dt_s);
  j["stable"] = m.closed_loop_stable;
  j["stability_method"] = m.stability_method;
  Json cr = Json::array();
  for (const auto& c : m.phase_crossings)
    cr.push_back({{"type", "phase"}, {"w_rad_s", json_number(c.w_rad_s)}, {"gm", json_number(c.gm)},
                  {"gm_db", json_number(c.gm_dB)}});
  for (const auto& c : m.gain_crossings)
    cr.push_back({{"type", "gain"}, {"w_rad_s", json_number(c.w_rad_s)}, {"pm_deg", json_number(c.pm_deg)}});
  j["crossings"] = cr;
  // A delay has endless phase crossings: the list stops at max_delay_crossings, and says so.
  j["crossings_capped"] = tf.delay_s > 0 && static_cast<int>(m.phase_crossings.size()) >= a.margins.max_delay_crossings;
  j["band_rad_s"] = {json_number(a.margins.band_lo_rad_s), json_number(a.margins.band_hi_rad_s)};
  j["peak_db"] = json_number(r.peak.value_dB);
  j["peak_w_rad_s"] = json_number(r.peak.w_rad_s);
  j["peak_definition"] = r.peak.definition;
  j["peak_description"] = r.peak.description;
  j["Kv_per_s"] = json_number(analysis::velocity_constant(tf));  // what peak:paper ranks by [1/s]
  j["closed_loop"] = {{"stable", r.closed_loop.stable},
                      {"dc_gain", json_number(r.closed_loop.dc_gain)},
                      {"resonant_peak_db", json_number(r.closed_loop.resonant_peak_dB)},
                      {"resonant_w_rad_s", json_number(r.closed_loop.resonant_w_rad_s)},
                      {"bandwidth_rad_s", json_number(r.closed_loop.bandwidth_rad_s)},
                      {"method", r.closed_loop.method}};
  j["verdict"] = {{"paper_rule", analysis::paper_rule(r)},
                  {"engineering", analysis::engineering_rule(r, a.min_gm_dB, a.min_pm_deg)},
                  {"min_gm_db", a.min_gm_dB},
                  {"min_pm_deg", a.min_pm_deg}};
  return j;
}

}  // namespace jointdyn::io
