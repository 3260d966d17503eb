// jointdyn/io/config/design_config.cpp: design: section -> DesignSettings; designed joints -> YAML.
#include "io/config/design_config.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "io/writers/joint_writer.hpp"
#include "io/text/text.hpp"
#include "io/config/yaml_reader.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::io {
namespace {

std::string list_text(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void check_variable_name(const std::string& name, const std::string& where) {
  model::JointParams probe;
  if (design::set_design_param(&probe, name, 1.0)) return;
  const std::string hint = closest_match(name, design::design_param_names());
  throw InputError(where, "'" + name + "' is not a design variable" +
                              (hint.empty() ? std::string() : " (did you mean '" + hint + "'?)") +
                              "; use one of " + list_text(design::design_param_names()));
}

void check_bounds(const std::string& name, double lo, double hi, const std::string& where, const std::string& field) {
  if (!(lo > 0.0) || !std::isfinite(lo) || !(hi >= lo) || !std::isfinite(hi))
    throw InputError(where, "'" + field + "' = [" + format_double(lo) + ", " + format_double(hi) +
                                "] should be [lo, hi] with 0 < lo <= hi < inf (" + name +
                                " is searched in log space)");
}

void check_choices(const std::vector<double>& c, const std::string& where, const std::string& field) {
  for (size_t i = 0; i < c.size(); ++i)
    if (!(c[i] > 0.0) || !std::isfinite(c[i]))
      throw InputError(where, "'" + field + "[" + std::to_string(i) + "]' = " + format_double(c[i]) +
                                  " should be a finite value > 0");
}

// Put a variable in place (replace by name), B first, then n, then the rest in given order.
void upsert(DesignSettings* s, const design::Variable& v, const std::string& where) {
  for (size_t i = 0; i < s->variables.size(); ++i)
    if (s->variables[i].name == v.name) {
      s->variables[i] = v;
      s->variable_where[i] = where;
      return;
    }
  s->variables.push_back(v);
  s->variable_where.push_back(where);
  std::vector<size_t> order(s->variables.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto rank = [&](size_t i) {
    const std::string& n = s->variables[i].name;
    return n == "B" ? 0 : n == "n" ? 1 : 2;
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rank(a) < rank(b); });
  DesignSettings copy = *s;
  for (size_t i = 0; i < order.size(); ++i) {
    s->variables[i] = copy.variables[order[i]];
    s->variable_where[i] = copy.variable_where[order[i]];
  }
}

// The one rule for what is free (header): the first variable the user names replaces the default
// set, later ones join it (a name given again replaces its box).
void name_variable(DesignSettings* s, const design::Variable& v, const std::string& where, ConfigSources* sources) {
  if (!s->variables_named) {
    for (const auto& d : s->variables)
      if (d.name != v.name && sources->find("design.vary." + d.name))
        sources->set("design.vary." + d.name, "fixed (not named)", where + ": the named variables are the free set");
    s->variables.clear();
    s->variable_where.clear();
    s->variables_named = true;
  }
  upsert(s, v, where);
}

int read_bool(MapReader& r, const std::string& key) {
  if (!r.has(key)) {
    r.accept(key);
    return -1;
  }
  const std::string v = r.choice_or(key, "", {"true", "false", "yes", "no", "on", "off"});
  return (v == "true" || v == "yes" || v == "on") ? 1 : 0;
}

}  // namespace

DesignSettings default_design_settings(const ModelConfig& cfg) {
  DesignSettings s;
  s.variables.push_back({"B", 1e-5, 10.0, {}});
  s.variable_where.push_back("default");
  s.objective = std::string("peak:") + analysis::to_string(cfg.analysis.peak.definition);
  s.where = cfg.path;
  return s;
}

DesignSettings load_design_settings(const std::string& path, ModelConfig* cfg) {
  DesignSettings s = default_design_settings(*cfg);
  ConfigSources* src = &cfg->sources;
  const YAML::Node root = load_yaml_file(path);
  const YAML::Node given = root["design"];
  const bool has = given.IsDefined() && !given.IsNull();
  const YAML::Node n = has ? given : YAML::Node(YAML::NodeType::Map);
  MapReader r(n, path, "design", src);
  s.where = has ? r.where() : path;

  if (r.has("vary")) {
    const YAML::Node vn = r.map("vary");
    MapReader vr(vn, path, "design.vary", src);
    for (const auto& kv : vn) {
      const std::string name = kv.first.Scalar();
      check_variable_name(name, where_of(path, kv.first));
      const auto b = vr.numbers(name, 2);
      if (b.size() != 2)
        throw InputError(vr.where(name), "'design.vary." + name + "' should be [lo, hi] (2 numbers), not " +
                                             std::to_string(b.size()) + " numbers; list available values under "
                                             "design.gear_ratios");
      check_bounds(name, b[0], b[1], vr.where(name), "design.vary." + name);
      name_variable(&s, {name, b[0], b[1], {}}, vr.where(name), src);
    }
    vr.finish();
    if (!s.variables_named) throw InputError(r.where("vary"), "'design.vary' is empty: vary at least B or n");
  } else {
    r.accept("vary");
    src->set("design.vary.B", "[1e-05, 10]", "default");
  }
  if (r.has("gear_ratios")) {
    const auto c = r.numbers("gear_ratios", 1);
    check_choices(c, r.where("gear_ratios"), "design.gear_ratios");
    design::Variable v{"n", *std::min_element(c.begin(), c.end()), *std::max_element(c.begin(), c.end()), c};
    name_variable(&s, v, r.where("gear_ratios"), src);
  } else {
    r.accept("gear_ratios");
  }
  s.objective = r.choice_or("objective", s.objective, design::objective_names());
  s.constraints.preset = r.choice_or("preset", s.constraints.preset, design::preset_names());
  if (r.has("constraints")) {
    MapReader c(r.map("constraints"), path, "design.constraints", src);
    auto opt_number = [&](const std::string& key, double* out) {
      if (c.has(key)) *out = c.number_or(key, 0.0);
      else c.accept(key);
    };
    opt_number("min_gm_dB", &s.constraints.min_gm_dB);
    opt_number("min_pm_deg", &s.constraints.min_pm_deg);
    opt_number("min_peak_dB", &s.constraints.min_peak_dB);
    s.constraints.paper_rule = read_bool(c, "paper_rule");
    s.constraints.closed_loop_stable = read_bool(c, "closed_loop_stable");
    if (c.has("crossover_band_rad_s")) {
      const auto b = c.numbers("crossover_band_rad_s", 2);
      if (b.size() != 2 || !(b[0] > 0.0) || !(b[1] > b[0]) || !std::isfinite(b[1]))
        throw InputError(c.where("crossover_band_rad_s"),
                         "'design.constraints.crossover_band_rad_s' should be [lo, hi] with 0 < lo < hi < inf");
      s.constraints.crossover_min_rad_s = b[0];
      s.constraints.crossover_max_rad_s = b[1];
    } else {
      c.accept("crossover_band_rad_s");
    }
    c.finish();
    std::vector<design::ConstraintSpec> tmp;
    std::string err;
    if (!design::build_constraints(s.constraints, &tmp, &err)) throw InputError(c.where(), err);
  } else {
    r.accept("constraints");
  }
  if (r.has("algorithm")) {
    MapReader a(r.map("algorithm"), path, "design.algorithm", src);
    const std::string g = a.choice_or("global", design::to_string(s.options.global), {"isres", "direct", "none"});
    design::parse_global_algorithm(g, &s.options.global);
    const std::string l = a.choice_or("local", design::to_string(s.options.local), {"cobyla", "slsqp", "none"});
    design::parse_local_algorithm(l, &s.options.local);
    auto whole = [&](const std::string& key, double v, double min) {
      if (!(v >= min) || v != std::floor(v) || v > 1e9)
        throw InputError(a.where(key), "'design.algorithm." + key + "' = " + format_double(v) +
                                           " should be a whole number >= " + format_double(min));
      return v;
    };
    s.options.seed = static_cast<unsigned>(whole("seed", a.number_or("seed", s.options.seed), 0));
    s.options.global_max_evals = static_cast<int>(whole("global_max_evals", a.number_or("global_max_evals", 0), 0));
    s.options.local_max_evals = static_cast<int>(whole("local_max_evals", a.number_or("local_max_evals", 0), 0));
    s.options.xtol_log10 = a.number_or("xtol_log10", s.options.xtol_log10);
    if (!(s.options.xtol_log10 > 0.0) || !(s.options.xtol_log10 < 1.0))
      throw InputError(a.where("xtol_log10"), "'design.algorithm.xtol_log10' = " +
                                                  format_double(s.options.xtol_log10) + " should be in (0, 1)");
    a.finish();
    std::string err;
    if (!s.options.IsValid(&err)) throw InputError(a.where(), err);
  } else {
    r.accept("algorithm");
  }
  const double grid = r.number_or("verify_grid", 0.0);
  if (!(grid >= 0.0) || grid != std::floor(grid) || grid == 1.0 || grid > 1e6)
    throw InputError(r.where("verify_grid"), "'design.verify_grid' = " + format_double(grid) +
                                                 " should be 0 (off) or a whole number >= 2");
  s.options.verify_grid = static_cast<int>(grid);
  r.finish();
  return s;
}

void apply_vary(const std::string& text, DesignSettings* s, ConfigSources* sources) {
  const std::string where = "--vary " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos)
    throw InputError(where, "expected NAME=LO:HI (log box) or NAME=V1,V2,... (available values), e.g. --vary "
                            "B=1e-5:10 or --vary n=5,10,20");
  const std::string name = trim(text.substr(0, eq));
  const std::string rhs = trim(text.substr(eq + 1));
  check_variable_name(name, where);
  design::Variable v;
  v.name = name;
  if (rhs.find(':') != std::string::npos) {
    const auto parts = split(rhs, ':');
    if (parts.size() != 2 || !parse_double(parts[0], &v.lo) || !parse_double(parts[1], &v.hi))
      throw InputError(where, "expected " + name + "=LO:HI with two numbers, e.g. B=1e-5:10");
    check_bounds(name, v.lo, v.hi, where, "--vary " + name);
  } else {
    v.choices = parse_coefficients(rhs, where);
    if (v.choices.empty()) throw InputError(where, "no values given for " + name);
    check_choices(v.choices, where, "--vary " + name);
    v.lo = *std::min_element(v.choices.begin(), v.choices.end());
    v.hi = *std::max_element(v.choices.begin(), v.choices.end());
  }
  name_variable(s, v, "cli (--vary)", sources);
  sources->set("design.vary." + name, rhs, "cli (--vary)");
}

void apply_range(const std::string& text, DesignSettings* s, ConfigSources* sources) {
  const std::string where = "--range " + text;
  const auto eq = text.find('=');
  const std::string name = trim(text.substr(0, eq == std::string::npos ? text.size() : eq));
  const auto parts = eq == std::string::npos ? std::vector<std::string>{} : split(trim(text.substr(eq + 1)), ':');
  design::ParamRange r{name, 0.0, 0.0};
  if (parts.size() != 2 || !parse_double(parts[0], &r.lo) || !parse_double(parts[1], &r.hi))
    throw InputError(where, "expected NAME=LO:HI with two numbers, e.g. --range J=0.001:0.004 (the joint parameter "
                            "NAME takes every value in [LO, HI]; every constraint must hold at all of them)");
  check_variable_name(name, where);
  const model::JointField* f = model::find_joint_field_by_name(name);
  const bool positive = f->bound == model::FieldBound::Positive;
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || !(r.hi >= r.lo) || !(positive ? r.lo > 0.0 : r.lo >= 0.0))
    throw InputError(where, "'" + name + "' range [" + format_double(r.lo) + ", " + format_double(r.hi) +
                                "] should satisfy " + (positive ? "0 < LO" : "0 <= LO") + " <= HI < inf");
  for (const auto& v : s->variables)
    if (v.name == name)
      throw InputError(where, "'" + name + "' is a design variable (--vary); it cannot also be uncertain");
  for (auto& e : s->ranges)
    if (e.name == name) {
      e = r;
      sources->set("design.range." + name, trim(text.substr(eq + 1)), "cli (--range)");
      return;
    }
  s->ranges.push_back(r);
  sources->set("design.range." + name, trim(text.substr(eq + 1)), "cli (--range)");
}

void apply_robust(const std::string& text, DesignSettings* s, ConfigSources* sources) {
  const std::string where = "--robust " + text;
  for (const auto& part : split(text, ',')) {
    const std::string w = trim(part);
    double k = 0.0;
    if (w == "workspace") {
      s->robust_workspace = true;
    } else if (w.rfind("fit:", 0) == 0 && parse_double(w.substr(4), &k) && k > 0.0 && std::isfinite(k)) {
      s->robust_fit_sigma = k;
    } else {
      throw InputError(where, "'" + w + "': expected workspace, fit:K (K > 0 standard deviations, e.g. fit:2) or "
                              "both, comma-separated (workspace,fit:2)");
    }
  }
  sources->set("design.robust", text, "cli (--robust)");
}

design::DesignProblem make_design_problem(const DesignSettings& s, const ModelConfig& cfg, size_t joint) {
  design::DesignProblem p;
  p.name = cfg.joints.at(joint).name;
  p.joint = cfg.joints.at(joint);
  p.variables = s.variables;
  if (!design::parse_objective(s.objective, &p.objective))
    throw InputError(s.where, "unknown design objective '" + s.objective + "'; use one of " +
                                  list_text(design::objective_names()));
  design::ConstraintSettings cs = s.constraints;
  if (cs.preset == "classic") {
    if (std::isnan(cs.min_gm_dB)) cs.min_gm_dB = cfg.analysis.min_gm_dB;
    if (std::isnan(cs.min_pm_deg)) cs.min_pm_deg = cfg.analysis.min_pm_deg;
  }
  std::string err;
  if (!design::build_constraints(cs, &p.constraints, &err)) throw InputError(s.where, err);
  p.peak = cfg.analysis.peak;
  p.margins = cfg.analysis.margins;
  p.loop = cfg.analysis;
  if (!p.IsValid(&err)) throw InputError(s.where, err);
  for (const design::ParamRange& r : s.ranges) {  // an uncertain gain the controller lacks changes nothing
    const model::JointField* f = model::find_joint_field_by_name(r.name);
    if (f && !model::field_applies(p.joint, *f))
      throw InputError("--range " + r.name, "'" + r.name + "' is a gain joint " + p.name + "'s controller (" +
                                                model::to_string(p.joint.controller) +
                                                ") does not have; it would change nothing (use --controller pid)");
  }
  return p;
}

std::string designed_arm_config_yaml(const std::string& source_path, const std::string& out_path,
                                     const std::vector<model::JointParams>& joints,
                                     const std::vector<std::string>& fields, const std::vector<std::string>& header,
                                     const DesignedLoop& loop) {
  YAML::Node root = load_yaml_file(source_path);
  YAML::Node arm = root["arm"];
  YAML::Node motors = arm["joints"];
  for (const model::JointParams& j : joints)
    for (const std::string& name : fields) {
      const model::JointField* f = model::find_joint_field(name);
      if (!f) continue;
      YAML::Node entry = motors[j.name];
      entry[f->key] = format_double(model::field_value(j, *f));
      // The total B replaces its components: drop them, so the file says one thing.
      if (f->member == &model::JointParams::total_damping_Nms_per_rad)
        for (const char* c : {"motor_damping_Nms_per_rad", "link_damping_Nms_per_rad"}) entry.remove(c);
    }
  {  // the loop the design holds for (its rate and the task run's feed-forward)
    YAML::Node an = root["analysis"];
    if (loop.sample_rate_hz > 0.0) {
      an["sample_rate_hz"] = format_double(loop.sample_rate_hz);
      if (loop.computation_delay_samples > 0) an["computation_delay_samples"] = loop.computation_delay_samples;
      else if (an["computation_delay_samples"].IsDefined()) an.remove("computation_delay_samples");
    } else if (an.IsDefined() && an.IsMap()) {
      for (const char* k : {"sample_rate_hz", "computation_delay_samples"})
        if (an[k].IsDefined()) an.remove(k);
      if (an.size() == 0) root.remove("analysis");
    }
    if (loop.feedforward != "none") arm["feedforward"] = loop.feedforward;
    else if (arm["feedforward"].IsDefined()) arm.remove("feedforward");
  }
  if (arm["urdf"].IsDefined()) {
    namespace fs = std::filesystem;
    fs::path urdf = arm["urdf"].as<std::string>();
    if (urdf.is_relative()) {
      const fs::path from = fs::absolute(fs::path(source_path).parent_path() / urdf).lexically_normal();
      const fs::path dir = fs::absolute(fs::path(out_path)).parent_path();
      arm["urdf"] = from.lexically_relative(dir).string();
    }
  }
  YAML::Emitter e;
  e << root;
  std::string y;
  for (const auto& h : header) y += "# " + h + "\n";
  return y + e.c_str() + "\n";
}

std::string designed_config_yaml(const ModelConfig& cfg, const std::vector<model::JointParams>& joints,
                                 const std::vector<std::string>& header) {
  std::string y;
  for (const auto& h : header) y += "# " + h + "\n";
  if (!cfg.arm) {
    y += "joint:\n" + joint_yaml(joints.at(0));
  } else {
    const model::Arm& a = *cfg.arm;
    y += "arm:\n  pose: " + std::string(a.pose == model::ArmPose::Nominal ? "nominal" : "worst_case") + "\n";
    y += "  payload_kg: " + format_double(a.payload_kg) + "\n  links:\n";
    for (const model::ArmLink* l : {&a.upper, &a.fore})
      y += "    " + l->name + ": {mass_kg: " + format_double(l->mass_kg) + ", length_m: " +
           format_double(l->length_m) + ", com_m: " + format_double(l->com_m) + ", inertia_com_kg_m2: " +
           format_double(l->inertia_com_kg_m2) + "}\n";
    y += "  joints:\n";
    const char* names[3] = {"base", "shoulder", "elbow"};
    for (size_t k = 0; k < 3; ++k) {
      const model::ArmJoint& aj = a.joints[k];
      JointYamlOptions o;
      o.indent = 6;
      o.arm_joint = true;
      o.link_inertia_given = aj.link_inertia_given;
      y += std::string("    ") + names[k] + ":\n" + joint_yaml(joints.at(k), o);
      y += "      nominal_rad: " + format_double(aj.nominal_rad) + "\n";
      y += "      range_rad: [" + format_double(aj.min_rad) + ", " + format_double(aj.max_rad) + "]\n";
    }
  }
  const AnalysisSettings& an = cfg.analysis;
  y += "analysis:\n";
  y += "  peak_definition: " + std::string(analysis::to_string(an.peak.definition)) + "\n";
  y += "  peak_w_lo_rad_s: " + format_double(an.peak.w_lo_rad_s) + "\n";
  y += "  peak_w_hi_rad_s: " + format_double(an.peak.w_hi_rad_s) + "\n";
  if (std::isfinite(an.margins.band_hi_rad_s) || an.margins.band_lo_rad_s > 0.0)
    y += "  band_rad_s: [" + format_double(an.margins.band_lo_rad_s) + ", " +
         (std::isfinite(an.margins.band_hi_rad_s) ? format_double(an.margins.band_hi_rad_s) : std::string(".inf")) +
         "]\n";
  y += "  min_gm_dB: " + format_double(an.min_gm_dB) + "\n";
  y += "  min_pm_deg: " + format_double(an.min_pm_deg) + "\n";
  y += "  delay_s: " + format_double(an.delay_s) + "\n";
  y += "  output: " + std::string(analysis::to_string(an.output)) + "\n";
  return y;
}

}  // namespace jointdyn::io
