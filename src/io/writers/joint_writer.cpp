// jointdyn/io/writers/joint_writer.cpp
#include "io/writers/joint_writer.hpp"

#include <algorithm>
#include <cmath>

#include "io/text/text.hpp"

namespace jointdyn::io {

std::string yaml_quoted(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    o += ch;
  }
  return o + "\"";
}

std::string yaml_number(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return format_double(v);
}

namespace {
// Whether the writer states this field: a given total replaces its components.
bool written(const model::JointParams& p, const model::JointField& f, const JointYamlOptions& o) {
  if (!model::field_applies(p, f)) return false;  // a P joint states no Kd, Ki, Tf
  const bool total_J = !o.arm_joint && !std::isnan(p.total_inertia_kg_m2);
  const bool total_B = !std::isnan(p.total_damping_Nms_per_rad);
  if (f.member == &model::JointParams::total_inertia_kg_m2) return total_J;
  if (f.member == &model::JointParams::motor_inertia_kg_m2) return !total_J;
  if (f.member == &model::JointParams::link_inertia_kg_m2) return !total_J && (!o.arm_joint || o.link_inertia_given);
  if (f.member == &model::JointParams::total_damping_Nms_per_rad) return total_B;
  if (f.member == &model::JointParams::motor_damping_Nms_per_rad ||
      f.member == &model::JointParams::link_damping_Nms_per_rad)
    return !total_B;
  return true;
}
}  // namespace

std::string joint_yaml(const model::JointParams& p, const JointYamlOptions& o) {
  const std::string ind(static_cast<size_t>(std::max(o.indent, 0)), ' ');
  std::string y;
  if (o.write_name) y += ind + model::kJointNameKey + ": " + yaml_quoted(p.name) + "\n";
  for (const model::JointField& f : model::joint_fields()) {
    if (!written(p, f, o)) continue;
    y += ind + f.key + ": " + yaml_number(model::field_value(p, f));
    const std::string c = o.comment ? o.comment(f) : std::string();
    if (!c.empty()) y += "   # " + c;
    y += "\n";
  }
  y += ind + model::kBackEmfConventionKey + ": " + model::to_string(p.back_emf_convention) + "\n";
  if (p.controller != model::ControllerKind::P)  // P, the default, is not written: such files stay as they were
    y += ind + model::kControllerKey + ": " + model::to_string(p.controller) + "\n";
  return y;
}

}  // namespace jointdyn::io
