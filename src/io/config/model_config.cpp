// jointdyn/io/config/model_config.cpp: YAML -> ModelConfig, keys documented in configs/README.md.
#include "io/config/model_config.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/polynomial.hpp"
#include "io/text/text.hpp"
#include "io/config/joint_section.hpp"
#include "io/config/yaml_reader.hpp"
#include "model/discretize.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::io {
namespace {

// Every key of a joint: section: name, the numeric fields of model::joint_fields(), the convention.
const std::vector<std::string>& joint_keys() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v = {model::kJointNameKey};
    for (const auto& key : model::joint_field_keys()) v.push_back(key);
    v.push_back(model::kBackEmfConventionKey);
    v.push_back(model::kControllerKey);
    return v;
  }();
  return k;
}

// "armature resistance R, ohm": what a missing key's message says the field is.
std::string field_what(const model::JointField& f) {
  return std::string(f.description) + (*f.unit ? std::string(", ") + f.unit : std::string());
}

}  // namespace

model::ControllerKind read_controller(MapReader& r, model::ControllerKind fallback) {
  const std::string w = r.choice_or(model::kControllerKey, model::to_string(fallback), model::controller_names());
  model::ControllerKind k = fallback;
  model::parse_controller(w, &k);
  return k;
}

// Reads the joint keys of one map. In an arm, link inertia comes from the geometry unless given.
model::JointParams read_joint(MapReader& r, const std::string& default_name, bool in_arm, bool* link_inertia_given,
                              std::map<std::string, std::string>* where, model::ControllerKind default_controller) {
  model::JointParams p;
  p.name = r.string_or(model::kJointNameKey, default_name);
  p.controller = read_controller(r, default_controller);
  const bool total_J = r.has("inertia_kg_m2");
  const bool comp_J = r.has("motor_inertia_kg_m2") || r.has("link_inertia_kg_m2");
  if (total_J && comp_J)
    throw InputError(r.where("inertia_kg_m2"),
                     "give either '" + r.prefix() + ".inertia_kg_m2' (link-side total J) or motor_inertia_kg_m2 / "
                     "link_inertia_kg_m2 (components, reflected as J = n Jm + Jl/n), not both");
  if (!total_J && !comp_J && !in_arm)
    throw InputError(r.where(), "missing key '" + r.prefix() +
                                    ".inertia_kg_m2' (link-side inertia J, kg m^2), or give motor_inertia_kg_m2 "
                                    "and link_inertia_kg_m2");
  if (in_arm && total_J)
    throw InputError(r.where("inertia_kg_m2"), "in an arm, give motor_inertia_kg_m2; the link inertia comes "
                                               "from the arm geometry (or link_inertia_kg_m2)");
  if (in_arm && !r.has("motor_inertia_kg_m2"))
    throw InputError(r.where(), "missing key '" + r.prefix() + ".motor_inertia_kg_m2' (rotor inertia Jm, kg m^2)");
  const bool total_B = r.has("damping_Nms_per_rad");
  const bool comp_B = r.has("motor_damping_Nms_per_rad") || r.has("link_damping_Nms_per_rad");
  if (total_B && comp_B)
    throw InputError(r.where("damping_Nms_per_rad"),
                     "give either '" + r.prefix() + ".damping_Nms_per_rad' (link-side total B) or "
                     "motor_damping_Nms_per_rad / link_damping_Nms_per_rad, not both");
  // Every numeric field, in table order: a total only when given, a required one or its default.
  const model::JointParams defaults;
  for (const model::JointField& f : model::joint_fields()) {
    if (f.total) {
      if (r.has(f.key)) model::set_field(&p, f, r.number(f.key, field_what(f)));
    } else if (f.required) {
      model::set_field(&p, f, r.number(f.key, field_what(f)));
    } else {
      model::set_field(&p, f, r.number_or(f.key, model::field_value(defaults, f)));
    }
  }
  if (link_inertia_given) *link_inertia_given = r.has("link_inertia_kg_m2");
  const std::string conv = r.choice_or(model::kBackEmfConventionKey, model::to_string(defaults.back_emf_convention),
                                       model::back_emf_convention_names());
  model::parse_back_emf_convention(conv, &p.back_emf_convention);
  for (const model::JointField& f : model::joint_fields())
    if (!model::field_applies(p, f) && r.has(f.key))
      throw InputError(r.where(f.key), "'" + r.prefix() + "." + f.key + "' is a term of a " +
                                           (f.member == &model::JointParams::integral_gain_V_per_rad_s ? "PID"
                                                                                                        : "PD or PID") +
                                           " controller, and this joint's controller is " +
                                           model::to_string(p.controller) + " (set '" + r.prefix() + "." +
                                           model::kControllerKey + ": pid', or --controller pid)");
  for (const auto& k : joint_keys()) (*where)[r.prefix() + "." + k] = r.where(k);
  return p;
}

namespace {
model::ArmLink read_link(MapReader& r, const std::string& name) {
  model::ArmLink l;
  l.name = name;
  l.mass_kg = r.number("mass_kg", "link mass, kg");
  l.length_m = r.number("length_m", "link length joint to joint, m");
  l.com_m = r.number_or("com_m", 0.5 * l.length_m);
  l.inertia_com_kg_m2 = r.number_or("inertia_com_kg_m2", l.mass_kg * l.length_m * l.length_m / 12.0);
  r.finish();
  auto check = [&](const char* key, double v, bool allow_zero) {
    if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
      throw InputError(r.where(key), "'" + r.prefix() + "." + key + "' = " + format_double(v) + " should be " +
                                         (allow_zero ? ">= 0" : "> 0"));
  };
  check("mass_kg", l.mass_kg, true);
  check("length_m", l.length_m, false);
  check("com_m", l.com_m, true);
  check("inertia_com_kg_m2", l.inertia_com_kg_m2, true);
  return l;
}

}  // namespace

AnalysisSettings read_analysis(const YAML::Node& root, const std::string& file, ConfigSources* src) {
  AnalysisSettings a;
  const YAML::Node given = root["analysis"];
  const YAML::Node n = (!given.IsDefined() || given.IsNull()) ? YAML::Node(YAML::NodeType::Map) : given;
  MapReader r(n, file, "analysis", src);
  const std::string def = r.choice_or("peak_definition", "paper", {"paper", "kv", "band"});
  analysis::parse_peak_definition(def, &a.peak.definition);
  a.peak.w_lo_rad_s = r.number_or("peak_w_lo_rad_s", a.peak.w_lo_rad_s);
  a.peak.w_hi_rad_s = r.number_or("peak_w_hi_rad_s", a.peak.w_hi_rad_s);
  std::string err;
  if (!a.peak.IsValid(&err)) throw InputError(r.where("peak_w_lo_rad_s"), err);
  if (r.has("band_rad_s")) {
    const auto b = r.numbers("band_rad_s", 2);
    if (b.size() != 2 || !(b[0] >= 0.0) || !(b[1] > b[0]))
      throw InputError(r.where("band_rad_s"), "'analysis.band_rad_s' should be [lo, hi] with 0 <= lo < hi");
    a.margins.band_lo_rad_s = b[0];
    a.margins.band_hi_rad_s = b[1];
  } else {
    r.accept("band_rad_s");
    src->set("analysis.band_rad_s", "[0, inf]", "default");
  }
  a.min_gm_dB = r.number_or("min_gm_dB", a.min_gm_dB);
  a.min_pm_deg = r.number_or("min_pm_deg", a.min_pm_deg);
  a.delay_s = r.number_or("delay_s", 0.0);
  if (!(a.delay_s >= 0.0) || !std::isfinite(a.delay_s))
    throw InputError(r.where("delay_s"), "'analysis.delay_s' = " + format_double(a.delay_s) + " should be >= 0");
  a.sample_rate_hz = r.number_or("sample_rate_hz", 0.0);
  if (!(a.sample_rate_hz >= 0.0) || !std::isfinite(a.sample_rate_hz))
    throw InputError(r.where("sample_rate_hz"), "'analysis.sample_rate_hz' = " + format_double(a.sample_rate_hz) +
                                                    " should be >= 0 (0 = continuous loop), e.g. 1000");
  const double cd = r.number_or("computation_delay_samples", 0.0);
  if (cd != 0.0 && cd != 1.0)
    throw InputError(r.where("computation_delay_samples"),
                     "'analysis.computation_delay_samples' = " + format_double(cd) + " should be 0 or 1");
  if (cd == 1.0 && a.sample_rate_hz == 0.0)
    throw InputError(r.where("computation_delay_samples"),
                     "'analysis.computation_delay_samples' needs 'analysis.sample_rate_hz' (a digital loop)");
  a.computation_delay_samples = static_cast<int>(cd);
  analysis::check_sampling(a, r.where("delay_s"));
  const std::string out = r.choice_or("output", analysis::to_string(a.output), analysis::plant_output_names());
  analysis::parse_plant_output(out, &a.output);
  r.finish();
  return a;
}

const std::vector<std::string>& known_sections() {
  // Sections read by other parts of jointdyn are accepted here and parsed where they are used.
  static const std::vector<std::string> k = {"joint", "arm",  "analysis", "sweep", "fit",
                                             "data",  "identify", "design", "experiment", "bench", "meta"};
  return k;
}

size_t ModelConfig::joint_index(const std::string& name) const {
  std::string names;
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return i;
    names += (names.empty() ? "" : ", ") + joints[i].name;
  }
  throw InputError(path, "no joint named '" + name + "'; joints here: " + names);
}

std::string ModelConfig::where_field(size_t joint, const std::string& field) const {
  const std::string prefix = arm ? "arm.joints." + std::string(joint == 0 ? "base" : joint == 1 ? "shoulder" : "elbow")
                                 : std::string("joint");
  auto it = where.find(prefix + "." + field);
  return it == where.end() ? path : it->second;
}

void validate_joint(const ModelConfig& cfg, size_t j) {
  const auto issues = model::validate(cfg.joints[j]);
  if (issues.empty()) return;
  const auto& f = issues.front();
  throw InputError(cfg.where_field(j, f.field),
                   "'" + f.field + "' = " + format_double(f.value) + " should be " + f.expected +
                       (cfg.joints.size() > 1 ? " (joint '" + cfg.joints[j].name + "')" : ""));
}

ModelConfig load_model_config(const std::string& path) {
  ModelConfig cfg;
  cfg.path = path;
  const YAML::Node root = load_yaml_file(path);
  MapReader top(root, path, "", &cfg.sources);
  for (const auto& s : known_sections()) top.accept(s);
  top.finish();
  const bool has_joint = top.has("joint"), has_arm = top.has("arm");
  if (!has_joint && !has_arm)
    throw InputError(top.where(), "config has neither a 'joint:' nor an 'arm:' section (see configs/README.md)");
  if (has_joint && has_arm) throw InputError(top.where("arm"), "give either 'joint:' or 'arm:', not both");

  if (has_joint) {
    MapReader r(top.map("joint"), path, "joint", &cfg.sources);
    cfg.joints.push_back(read_joint(r, "joint", false, nullptr, &cfg.where));
    cfg.drives.push_back(read_drive(r, cfg.joints.back(), &cfg.warnings));
    r.finish();
  } else {
    MapReader ar(top.map("arm"), path, "arm", &cfg.sources);
    if (ar.has("dh") || ar.has("urdf"))
      throw InputError(ar.where(ar.has("dh") ? "dh" : "urdf"),
                       "this arm is a rigid-body description (arm.dh / arm.urdf), read by `jointdyn arm`; this "
                       "command reads joints or the rod arm of configs/paper_arm.yaml (arm.links)");
    model::Arm arm;
    const std::string pose = ar.choice_or("pose", "nominal", {"nominal", "worst_case"});
    arm.pose = pose == "nominal" ? model::ArmPose::Nominal : model::ArmPose::WorstCase;
    const model::ControllerKind arm_controller = read_controller(ar, model::ControllerKind::P);
    arm.payload_kg = ar.number_or("payload_kg", 0.0);
    if (!(arm.payload_kg >= 0.0) || !std::isfinite(arm.payload_kg))
      throw InputError(ar.where("payload_kg"), "'arm.payload_kg' should be >= 0");
    MapReader lr(ar.map("links"), path, "arm.links", &cfg.sources);
    {
      MapReader u(lr.map("upper"), path, "arm.links.upper", &cfg.sources);
      arm.upper = read_link(u, "upper");
      MapReader f(lr.map("fore"), path, "arm.links.fore", &cfg.sources);
      arm.fore = read_link(f, "fore");
    }
    lr.finish();
    MapReader jr(ar.map("joints"), path, "arm.joints", &cfg.sources);
    const char* names[3] = {"base", "shoulder", "elbow"};
    for (int k = 0; k < 3; ++k) {
      if (!jr.has(names[k]))
        throw InputError(jr.where(), std::string("missing key 'arm.joints.") + names[k] +
                                         "' (an arm has joints base, shoulder and elbow)");
      MapReader r(jr.map(names[k]), path, std::string("arm.joints.") + names[k], &cfg.sources);
      model::ArmJoint& aj = arm.joints[static_cast<size_t>(k)];
      aj.motor = read_joint(r, names[k], true, &aj.link_inertia_given, &cfg.where, arm_controller);
      cfg.drives.push_back(read_drive(r, aj.motor, &cfg.warnings));
      aj.nominal_rad = r.number_or("nominal_rad", 0.0);
      if (r.has("range_rad")) {
        const auto rg = r.numbers("range_rad", 2);
        if (rg.size() != 2 || !(rg[0] <= rg[1]) || !(aj.nominal_rad >= rg[0] && aj.nominal_rad <= rg[1]))
          throw InputError(r.where("range_rad"), "'" + r.prefix() +
                                                     ".range_rad' should be [lo, hi] with lo <= nominal_rad <= hi");
        aj.min_rad = rg[0];
        aj.max_rad = rg[1];
      } else {
        r.accept("range_rad");
      }
      r.finish();
    }
    jr.finish();
    ar.finish();
    const auto joints = model::arm_joints(arm);
    cfg.joints.assign(joints.begin(), joints.end());
    cfg.arm = arm;
  }

  cfg.analysis = read_analysis(root, path, &cfg.sources);
  if (top.has("sweep")) {
    MapReader s(top.map("sweep"), path, "sweep", &cfg.sources);
    SweepSettings sw;
    sw.where = s.where();
    sw.param = s.string_or("param", "B");
    sw.values = s.numbers("values", 1);
    s.finish();
    if (!model::find_joint_field(sw.param)) {
      const std::string hint = closest_joint_param(sw.param);
      throw InputError(s.where("param"), "'sweep.param' = \"" + sw.param + "\" is not a joint parameter" +
                                             (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
    }
    cfg.sweep = sw;
  }
  for (size_t j = 0; j < cfg.joints.size(); ++j) validate_joint(cfg, j);
  return cfg;
}

analysis::LoopSpec loop_spec(const ModelConfig& cfg, size_t joint) { return {cfg.joints.at(joint), cfg.analysis}; }

const std::vector<std::string>& joint_param_names() { return model::joint_field_names(); }

bool set_joint_param(model::JointParams* p, const std::string& name, double v) {
  const model::JointField* f = model::find_joint_field(name);
  if (!f) return false;
  model::set_field(p, *f, v);
  return true;
}

std::string closest_joint_param(const std::string& word) {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v = model::joint_field_names();
    for (const auto& key : model::joint_field_keys()) v.push_back(key);
    return v;
  }();
  return closest_match(word, k);
}

}  // namespace jointdyn::io
