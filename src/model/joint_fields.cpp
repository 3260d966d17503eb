// jointdyn/model/joint_fields.cpp: the joint field table (units as in joint.hpp's `//!` lines).
#include "model/joint_fields.hpp"

namespace jointdyn::model {

const std::vector<JointField>& joint_fields() {
  using B = FieldBound;
  static const std::vector<JointField> k = {
      {"J", "inertia_kg_m2", "kg m^2", "kg_m2", "link-side inertia J", &JointParams::total_inertia_kg_m2,
       B::Positive, false, true},
      {"Jm", "motor_inertia_kg_m2", "kg m^2", "kg_m2", "rotor inertia Jm", &JointParams::motor_inertia_kg_m2,
       B::NonNegative, false, false},
      {"Jl", "link_inertia_kg_m2", "kg m^2", "kg_m2", "link inertia Jl", &JointParams::link_inertia_kg_m2,
       B::NonNegative, false, false},
      {"B", "damping_Nms_per_rad", "N m s/rad", "Nms_per_rad", "link-side damping B",
       &JointParams::total_damping_Nms_per_rad, B::NonNegative, false, true},
      {"Bm", "motor_damping_Nms_per_rad", "N m s/rad", "Nms_per_rad", "motor viscous friction Bm",
       &JointParams::motor_damping_Nms_per_rad, B::NonNegative, false, false},
      {"Bl", "link_damping_Nms_per_rad", "N m s/rad", "Nms_per_rad", "link-side viscous friction Bl",
       &JointParams::link_damping_Nms_per_rad, B::NonNegative, false, false},
      {"R", "resistance_ohm", "ohm", "ohm", "armature resistance R", &JointParams::resistance_ohm, B::Positive, true,
       false},
      {"L", "inductance_H", "H", "H", "armature inductance L", &JointParams::inductance_H, B::Positive, true, false},
      {"Kt", "torque_constant_Nm_per_A", "N m/A", "Nm_per_A", "torque constant Kt",
       &JointParams::torque_constant_Nm_per_A, B::Positive, true, false},
      {"Ke", "back_emf_V_s_per_rad", "V s/rad", "V_s_per_rad", "back-EMF constant Ke",
       &JointParams::back_emf_V_s_per_rad, B::Positive, true, false},
      {"n", "gear_ratio", "", "", "gear ratio n", &JointParams::gear_ratio, B::Positive, false, false},
      {"Kp", "loop_gain_V_per_rad", "V/rad", "V_per_rad", "proportional loop gain Kp",
       &JointParams::loop_gain_V_per_rad, B::Positive, false, false},
      {"Kd", "derivative_gain_V_s_per_rad", "V s/rad", "V_s_per_rad", "derivative gain Kd (PD, PID)",
       &JointParams::derivative_gain_V_s_per_rad, B::NonNegative, false, false},
      {"Ki", "integral_gain_V_per_rad_s", "V/(rad s)", "V_per_rad_s", "integral gain Ki (PID)",
       &JointParams::integral_gain_V_per_rad_s, B::NonNegative, false, false},
      {"Tf", "derivative_filter_s", "s", "s", "derivative filter time constant Tf (PD, PID)",
       &JointParams::derivative_filter_s, B::NonNegative, false, false},
  };
  return k;
}

const JointField* find_joint_field(const std::string& s) {
  for (const auto& f : joint_fields())
    if (s == f.name || s == f.key) return &f;
  return nullptr;
}

std::string column_name(const JointField& f) {
  return *f.unit_tag ? std::string(f.name) + "_" + f.unit_tag : std::string(f.name);
}

const JointField* find_joint_field_by_name(const std::string& s) {
  for (const auto& f : joint_fields())
    if (s == f.name) return &f;
  return nullptr;
}

const std::vector<std::string>& joint_field_names() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& f : joint_fields()) v.push_back(f.name);
    return v;
  }();
  return k;
}

const std::vector<std::string>& joint_field_keys() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& f : joint_fields()) v.push_back(f.key);
    return v;
  }();
  return k;
}

const std::string& joint_field_names_text() {
  static const std::string k = [] {
    std::string s;
    for (const auto& n : joint_field_names()) s += (s.empty() ? "" : ", ") + n;
    return s;
  }();
  return k;
}

const char* to_string(FieldBound b) { return b == FieldBound::Positive ? "> 0" : ">= 0"; }

double effective_value(const JointParams& p, const JointField& f) {
  if (f.member == &JointParams::total_inertia_kg_m2) return lump(p).J;
  if (f.member == &JointParams::total_damping_Nms_per_rad) return lump(p).B;
  return p.*f.member;
}

const char* to_string(BackEmfConvention c) {
  return c == BackEmfConvention::Physical ? "physical" : "paper_eq21";
}

bool parse_back_emf_convention(const std::string& w, BackEmfConvention* out) {
  if (w == "physical") *out = BackEmfConvention::Physical;
  else if (w == "paper_eq21") *out = BackEmfConvention::PaperEq21;
  else return false;
  return true;
}

bool field_applies(const JointParams& p, const JointField& f) {
  if (f.member == &JointParams::derivative_gain_V_s_per_rad || f.member == &JointParams::derivative_filter_s)
    return p.controller != ControllerKind::P;
  if (f.member == &JointParams::integral_gain_V_per_rad_s) return p.controller == ControllerKind::PID;
  return true;
}

namespace {
struct ControllerName {
  ControllerKind kind;
  const char* word;
};
constexpr ControllerName kControllerNames[] = {
    {ControllerKind::P, "p"}, {ControllerKind::PD, "pd"}, {ControllerKind::PID, "pid"}};
}  // namespace

const char* to_string(ControllerKind c) {
  for (const auto& n : kControllerNames)
    if (n.kind == c) return n.word;
  return "?";
}

bool parse_controller(const std::string& w, ControllerKind* out) {
  for (const auto& n : kControllerNames)
    if (w == n.word) {
      *out = n.kind;
      return true;
    }
  return false;
}

const std::vector<std::string>& controller_names() {
  static const std::vector<std::string> k = [] {
    std::vector<std::string> v;
    for (const auto& n : kControllerNames) v.push_back(n.word);
    return v;
  }();
  return k;
}

const std::vector<std::string>& back_emf_convention_names() {
  static const std::vector<std::string> k = {"physical", "paper_eq21"};
  return k;
}

}  // namespace jointdyn::model
