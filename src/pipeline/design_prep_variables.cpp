// jointdyn/pipeline/design_prep_variables.cpp: the free and fixed variables of a design.
#include "pipeline/design_prep_variables.hpp"

#include <cmath>

#include "io/text/text.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::pipeline {
namespace {

std::string g(double v) { return io::format_number(v, 6); }

std::string with_unit(const std::string& unit) { return unit.empty() ? "" : " " + unit; }

// Where joint j's field (YAML key) came from: its entry in the sources ("joint.KEY" for a joint
// config or a fit, "arm.joints.NAME.KEY" for an arm), else "the config".
std::string origin_of(const io::ModelConfig& cfg, size_t j, const std::string& key) {
  const std::string name = cfg.joints.at(j).name;
  for (const std::string& k : {"arm.joints." + name + "." + key, "joint." + key})
    if (const io::ConfigEntry* e = cfg.sources.find(k)) return e->origin;
  return cfg.path.empty() ? "the fitted joint" : cfg.path;
}

bool is_free(const io::DesignSettings& ds, const std::string& name) {
  for (const auto& v : ds.variables)
    if (v.name == name) return true;
  return false;
}

// The usual design variables of joint j that ds leaves fixed, with their values and origins.
void add_fixed(const io::ModelConfig& cfg, const io::DesignSettings& ds, size_t j, std::vector<FixedVariable>* out) {
  const model::JointParams& p = cfg.joints.at(j);
  for (const char* name : {"B", "n", "Kp", "Kd", "Ki"}) {
    const model::JointField* f = model::find_joint_field_by_name(name);
    if (!f || is_free(ds, name) || !model::field_applies(p, *f)) continue;
    FixedVariable x{p.name, name, f->unit, model::effective_value(p, *f), origin_of(cfg, j, f->key)};
    if (f->member == &model::JointParams::total_damping_Nms_per_rad && std::isnan(p.total_damping_Nms_per_rad)) {
      // Not given as a total: reflected from the motor and link parts, B = n Bm + Bl/n.
      x.from = "n Bm + Bl/n with Bm = " + g(p.motor_damping_Nms_per_rad) + " (" +
               origin_of(cfg, j, "motor_damping_Nms_per_rad") + "), Bl = " + g(p.link_damping_Nms_per_rad) + " (" +
               origin_of(cfg, j, "link_damping_Nms_per_rad") + ")" +
               (is_free(ds, "n") ? "; at the config's n, and it moves with n" : "");
    }
    out->push_back(std::move(x));
  }
}

std::string fixed_item(const FixedVariable& f) {
  return f.name + " = " + g(f.value) + with_unit(f.unit) + " (" + f.from + ")";
}

}  // namespace

DesignFreeSet design_free_set(const DesignInputs& in) {
  DesignFreeSet s;
  const io::DesignSettings& ds = in.ds;
  for (size_t i = 0; i < ds.variables.size(); ++i) {
    const design::Variable& v = ds.variables[i];
    const model::JointField* f = model::find_joint_field_by_name(v.name);
    s.free.push_back({v.name, f ? f->unit : "", v.lo, v.hi, v.choices,
                      i < ds.variable_where.size() ? ds.variable_where[i] : std::string("default")});
  }
  s.name_joints = in.cfg.joints.size() > 1;
  for (size_t j = 0; j < in.cfg.joints.size(); ++j)
    if (in.joint.empty() || in.cfg.joints[j].name == in.joint) add_fixed(in.cfg, ds, j, &s.fixed);
  return s;
}

std::string DesignFreeSet::text() const {
  std::string t;
  for (const FreeVariable& v : free) {
    std::string box;
    if (v.values.empty()) {
      box = "in [" + g(v.lo) + ", " + g(v.hi) + "]" + with_unit(v.unit);
    } else {
      for (double c : v.values) box += (box.empty() ? "" : ", ") + g(c);
      box = "from {" + box + "}" + with_unit(v.unit);
    }
    t += (t.empty() ? "" : ", ") + v.name + " " + box + " (" + v.from + ")";
  }
  t = "  free        " + t + "\n";
  const bool several = name_joints;
  std::string line, joint;
  for (const FixedVariable& f : fixed) {
    if (several && f.joint != joint && !line.empty()) {
      t += "  fixed       " + line + "\n";
      line.clear();
    }
    if (line.empty() && several) line = f.joint + ": ";
    else if (!line.empty()) line += ", ";
    line += fixed_item(f);
    joint = f.joint;
  }
  t += "  fixed       " + (line.empty() ? std::string("nothing of B, n, Kp, Kd, Ki") : line) + "\n";
  return t;
}

io::Json DesignFreeSet::free_json() const {
  io::Json a = io::Json::array();
  for (const FreeVariable& v : free) {
    io::Json e{{"name", v.name}, {"unit", v.unit}, {"lo", v.lo}, {"hi", v.hi}, {"from", v.from}};
    if (!v.values.empty()) e["values"] = v.values;
    a.push_back(std::move(e));
  }
  return a;
}

io::Json DesignFreeSet::fixed_json() const {
  io::Json a = io::Json::array();
  for (const FixedVariable& f : fixed)
    a.push_back({{"joint", f.joint}, {"name", f.name}, {"unit", f.unit}, {"value", io::json_number(f.value)},
                 {"from", f.from}});
  return a;
}

}  // namespace jointdyn::pipeline
