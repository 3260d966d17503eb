// jointdyn/pipeline/config_overrides.cpp
#include "pipeline/config_overrides.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/text/text.hpp"
#include "io/config/arm_config.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::pipeline {

void apply_analysis_args(const AnalysisArgs& a, io::ModelConfig* cfg) {
  auto& an = cfg->analysis;
  if (!a.band.empty()) {
    parse_band(a.band, "--band", &an.margins);
    cfg->sources.set("analysis.band_rad_s", "[" + a.band + "]", "cli (--band)");
  }
  if (!a.peak.empty()) {
    analysis::parse_peak_definition(a.peak, &an.peak.definition);
    cfg->sources.set("analysis.peak_definition", a.peak, "cli (--peak)");
  }
  if (a.peak_w_lo > 0) {
    an.peak.w_lo_rad_s = a.peak_w_lo;
    cfg->sources.set("analysis.peak_w_lo_rad_s", io::format_double(a.peak_w_lo), "cli (--peak-w-lo)");
  }
  if (a.peak_w_hi > 0) {
    an.peak.w_hi_rad_s = a.peak_w_hi;
    cfg->sources.set("analysis.peak_w_hi_rad_s", io::format_double(a.peak_w_hi), "cli (--peak-w-hi)");
  }
  if (a.min_gm_dB > -1e299) {
    an.min_gm_dB = a.min_gm_dB;
    cfg->sources.set("analysis.min_gm_dB", io::format_double(a.min_gm_dB), "cli (--min-gm)");
  }
  if (a.min_pm_deg > -1e299) {
    an.min_pm_deg = a.min_pm_deg;
    cfg->sources.set("analysis.min_pm_deg", io::format_double(a.min_pm_deg), "cli (--min-pm)");
  }
  std::string err;
  if (!an.peak.IsValid(&err)) throw InputError("--peak-w-lo/--peak-w-hi", err);
}

void apply_rate_args(const RateArgs& r, io::ModelConfig* cfg) {
  auto& an = cfg->analysis;
  if (r.rate_hz >= 0.0) {
    an.sample_rate_hz = r.rate_hz;
    cfg->sources.set("analysis.sample_rate_hz", io::format_double(r.rate_hz), "cli (--rate)");
  }
  if (r.computation_delay) {
    an.computation_delay_samples = 1;
    cfg->sources.set("analysis.computation_delay_samples", "1", "cli (--computation-delay)");
  }
  if (an.computation_delay_samples > 0 && !(an.sample_rate_hz > 0.0))
    throw InputError("--computation-delay", "a computation delay needs a digital loop: give --rate HZ "
                                            "(or analysis.sample_rate_hz)");
  analysis::check_sampling(an, r.rate_hz >= 0.0 ? "--rate" : "--delay");
}

void parse_band(const std::string& text, const std::string& flag, analysis::MarginOptions* m) {
  const auto parts = io::split(text, ':');
  double lo, hi;
  if (parts.size() != 2 || !io::parse_double(parts[0], &lo) || !io::parse_double(parts[1], &hi) || !(lo >= 0.0) ||
      !(hi > lo))
    throw InputError(flag + " " + text, "expected LO:HI in rad/s with 0 <= LO < HI, e.g. 1e-2:1e5");
  m->band_lo_rad_s = lo;
  m->band_hi_rad_s = hi;
}

namespace {
// The total (J or B) that replaces a component field, or nullptr for any other field.
const model::JointField* total_of(const model::JointField& f) {
  using P = model::JointParams;
  if (f.member == &P::motor_inertia_kg_m2 || f.member == &P::link_inertia_kg_m2) return model::find_joint_field("J");
  if (f.member == &P::motor_damping_Nms_per_rad || f.member == &P::link_damping_Nms_per_rad)
    return model::find_joint_field("B");
  return nullptr;
}
}  // namespace

void refuse_shadowed_component(const std::string& flag, const std::string& name, const io::ModelConfig& cfg,
                               const std::string& joint, const std::string& example) {
  const model::JointField* f = model::find_joint_field(name);
  if (!f) return;
  const model::JointField* total = total_of(*f);
  if (!total) return;
  std::string e = example;
  for (size_t at = e.find('%'); at != std::string::npos; at = e.find('%', at + 1)) e.replace(at, 1, total->name);
  const std::string file = cfg.path.empty() ? std::string("config") : "config " + cfg.path;
  for (const model::JointParams& p : cfg.joints)
    if ((joint.empty() || p.name == joint) && !std::isnan(model::field_value(p, *total)))
      throw InputError(flag, "'" + name + "' would change nothing: joint " + p.name + "'s " + file +
                                 " gives the total '" + total->key + "' (" + total->name +
                                 "), which replaces the components; use " + total->name + " instead (e.g. " + e +
                                 ")");
}

void apply_set(const std::string& kv, std::vector<model::JointParams>* joints, io::ConfigSources* sources,
               const std::string& prefix, const io::ModelConfig* shadow_check) {
  const auto eq = kv.find('=');
  double v;
  if (eq == std::string::npos || !io::parse_double(kv.substr(eq + 1), &v))
    throw InputError("--set " + kv, "expected KEY=NUMBER or JOINT.KEY=NUMBER, e.g. --set B=0.001 or --set "
                                    "joint2.gear_ratio=80");
  std::string key = io::trim(kv.substr(0, eq));
  // JOINT.KEY: one joint of an arm; KEY alone: every joint.
  std::string only;
  const auto dot = key.find('.');
  if (dot != std::string::npos) {
    only = key.substr(0, dot);
    key = key.substr(dot + 1);
    std::vector<std::string> names;
    std::string list;
    for (const auto& p : *joints) names.push_back(p.name), list += (list.empty() ? "" : ", ") + p.name;
    if (std::find(names.begin(), names.end(), only) == names.end()) {
      const std::string hint = io::closest_match(only, names);
      throw InputError("--set " + kv, "no joint named '" + only + "'" +
                                          (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; joints: " + list);
    }
  }
  const model::JointField* f = model::find_joint_field(key);
  if (!f) {
    const std::string hint = io::closest_joint_param(key);
    throw InputError("--set " + kv, "unknown joint parameter '" + key + "'" +
                                        (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
  if (shadow_check) refuse_shadowed_component("--set " + kv, key, *shadow_check, only, "--set %=...");
  for (model::JointParams& p : *joints) {
    if (!only.empty() && p.name != only) continue;
    if (!model::field_applies(p, *f))
      throw InputError("--set " + kv, "'" + key + "' is a gain of a " +
                                          (f->member == &model::JointParams::integral_gain_V_per_rad_s ? "PID"
                                                                                                        : "PD or PID") +
                                          " controller and joint " + p.name + "'s controller is " +
                                          model::to_string(p.controller) + ": add --controller pid (or the joint "
                                          "key controller: pid; on a rigid-body arm config, its controller keys)");
    model::set_field(&p, *f, v);
    sources->set(prefix.empty() ? std::string("joint.") + f->key : prefix + p.name + "." + f->key,
                 io::format_double(v), "cli (--set)");
    const auto issues = model::validate(p);
    if (!issues.empty())
      throw InputError("--set " + kv, "'" + issues.front().field + "' = " + io::format_double(issues.front().value) +
                                          " should be " + issues.front().expected);
  }
}

void apply_set(const std::string& kv, io::ModelConfig* cfg) {
  apply_set(kv, &cfg->joints, &cfg->sources, cfg->arm ? "arm.joints." : "", cfg);
}

void apply_controller(const std::string& controller, std::vector<model::JointParams>* joints, io::ConfigSources* sources,
                      const std::string& prefix) {
  if (controller.empty()) return;
  model::ControllerKind k = model::ControllerKind::P;
  if (!model::parse_controller(controller, &k))
    throw InputError("--controller " + controller, "expected one of p, pd, pid");
  for (model::JointParams& p : *joints) {
    p.controller = k;
    sources->set((prefix.empty() ? std::string("joint") : prefix + p.name) + "." + model::kControllerKey, controller,
                 "cli (--controller)");
  }
}

void apply_controller(const std::string& controller, io::ModelConfig* cfg) {
  apply_controller(controller, &cfg->joints, &cfg->sources, cfg->arm ? "arm.joints." : "");
}

void apply_arm_overrides(const std::vector<std::string>& set, const std::string& controller, io::ArmConfig* arm) {
  apply_controller(controller, &arm->arm.motors, &arm->sources, "arm.joints.");
  for (const auto& kv : set) apply_set(kv, &arm->arm.motors, &arm->sources, "arm.joints.", nullptr);
  for (size_t k = 0, m = 0; k < arm->motorised.size() && k < arm->full.motors.size(); ++k)
    if (arm->motorised[k] && m < arm->arm.motors.size()) arm->full.motors[k] = arm->arm.motors[m++];
}

io::ArmConfig load_arm_with_overrides(const std::string& config, const std::vector<std::string>& set,
                                      const std::string& controller) {
  io::ArmConfig arm = io::load_arm_config(config);
  apply_arm_overrides(set, controller, &arm);
  return arm;
}

io::ModelConfig load_with_overrides(const std::string& config, const std::vector<std::string>& set,
                                    const std::string& controller) {
  io::ModelConfig cfg = io::load_model_config(config);
  apply_controller(controller, &cfg);
  for (const auto& kv : set) apply_set(kv, &cfg);
  return cfg;
}

}  // namespace jointdyn::pipeline
