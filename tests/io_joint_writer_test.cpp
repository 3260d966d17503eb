// The one joint YAML writer: what it writes, load_model_config reads back to the same JointParams
// (both back-EMF conventions, totals and components); every table field is read by its key and
// set by set_joint_param (what --set and sweep use) and set_design_param.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "design/design_problem.hpp"
#include "io/writers/joint_writer.hpp"
#include "io/config/model_config.hpp"
#include "io/text/text.hpp"
#include "model/joint_fields.hpp"

using namespace jointdyn;
using test::write_temp;

namespace {
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void expect_same_joint(const model::JointParams& a, const model::JointParams& b, const std::string& what) {
  EXPECT_EQ(a.name, b.name) << what;
  EXPECT_EQ(a.back_emf_convention, b.back_emf_convention) << what;
  EXPECT_EQ(a.controller, b.controller) << what;
  for (const auto& f : model::joint_fields())
    EXPECT_TRUE(same(model::field_value(a, f), model::field_value(b, f)))
        << what << ": " << f.key << " wrote " << model::field_value(a, f) << ", read " << model::field_value(b, f);
}

model::JointParams round_trip(const model::JointParams& p, std::string* text = nullptr) {
  const std::string y = "joint:\n" + io::joint_yaml(p);
  if (text) *text = y;
  return io::load_model_config(write_temp("joint.yaml", y)).joints.at(0);
}

model::JointParams geared() {
  model::JointParams p;
  p.name = "geared \"A\"";
  p.motor_inertia_kg_m2 = 2.5e-5;
  p.link_inertia_kg_m2 = 0.0123456789;
  p.motor_damping_Nms_per_rad = 1e-5;
  p.link_damping_Nms_per_rad = 3e-3;
  p.resistance_ohm = 1.1;
  p.inductance_H = 7e-4;
  p.torque_constant_Nm_per_A = 0.043;
  p.back_emf_V_s_per_rad = 0.0431;
  p.gear_ratio = 50.0;
  return p;
}
}  // namespace

TEST(ConfigJointWriter, RoundTripGivesTheSameJoint) {
  std::vector<std::pair<std::string, model::JointParams>> cases;
  cases.push_back({"paper joint I (totals)", model::paper_joint1(0.001)});
  cases.push_back({"components, physical", geared()});
  model::JointParams eq21 = geared();
  eq21.back_emf_convention = model::BackEmfConvention::PaperEq21;
  cases.push_back({"components, paper_eq21", eq21});
  // A total inertia override with damping from the components, and 1/3 (17 digits).
  model::JointParams over = geared();
  over.motor_inertia_kg_m2 = over.link_inertia_kg_m2 = 0.0;
  over.total_inertia_kg_m2 = 1.0 / 3.0;
  over.back_emf_convention = model::BackEmfConvention::PaperEq21;
  cases.push_back({"total inertia override", over});
  model::JointParams tot = model::link_side_totals(eq21);
  cases.push_back({"link-side totals of the paper_eq21 joint", tot});
  model::JointParams pid = geared();
  pid.controller = model::ControllerKind::PID;
  pid.derivative_gain_V_s_per_rad = 0.05;
  pid.integral_gain_V_per_rad_s = 1.0 / 3.0;
  pid.derivative_filter_s = 1e-3;
  cases.push_back({"PID controller", pid});
  model::JointParams pd = pid;
  pd.controller = model::ControllerKind::PD;
  pd.integral_gain_V_per_rad_s = 0.0;
  cases.push_back({"PD controller", pd});
  for (const auto& [what, p] : cases) {
    std::string text;
    const model::JointParams q = round_trip(p, &text);
    expect_same_joint(p, q, what + "\n" + text);
    EXPECT_NE(text.find("back_emf_convention: "), std::string::npos) << text;
    const auto a = model::lump(p), b = model::lump(q);
    EXPECT_EQ(a.Kb, b.Kb) << what;
    EXPECT_EQ(a.J, b.J) << what;
    // A P joint's YAML has no controller lines (FIT.yaml and DESIGN.yaml as they were).
    EXPECT_EQ(text.find("controller") == std::string::npos, p.controller == model::ControllerKind::P) << text;
    EXPECT_EQ(text.find("integral_gain") == std::string::npos, p.controller != model::ControllerKind::PID) << text;
  }
}

TEST(ConfigJointWriter, AGainTheControllerDoesNotHaveIsRefusedAtItsLine) {
  const std::string y = "joint:\n  inertia_kg_m2: 0.01\n  resistance_ohm: 2\n  inductance_H: 0.01\n"
                        "  torque_constant_Nm_per_A: 0.1\n  back_emf_V_s_per_rad: 0.1\n  controller: pd\n"
                        "  integral_gain_V_per_rad_s: 4\n";
  try {
    io::load_model_config(write_temp("gain.yaml", y));
    FAIL() << "Ki with a PD controller was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gain.yaml:8:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("PID"), std::string::npos) << e.what();
  }
}

TEST(ConfigJointWriter, GivenTotalReplacesItsComponentsAndCommentsAreAppended) {
  model::JointParams p = geared();
  p.total_damping_Nms_per_rad = 0.5;  // the reader refuses a total next to its components
  io::JointYamlOptions o;
  o.indent = 4;
  o.comment = [](const model::JointField& f) { return std::string(f.name) == "R" ? "fixed" : ""; };
  const std::string y = io::joint_yaml(p, o);
  EXPECT_NE(y.find("\n    damping_Nms_per_rad: 0.5\n"), std::string::npos) << y;
  EXPECT_EQ(y.find("motor_damping"), std::string::npos) << y;
  EXPECT_NE(y.find("motor_inertia_kg_m2: 2.5e-05\n"), std::string::npos) << y;
  EXPECT_NE(y.find("    resistance_ohm: 1.1   # fixed\n"), std::string::npos) << y;
  EXPECT_EQ(y.rfind("    name: ", 0), 0u) << y;
  // An arm joint: no total J, and the link inertia only when it was given.
  o = {};
  o.arm_joint = true;
  const std::string arm = io::joint_yaml(p, o);
  EXPECT_EQ(arm.find("link_inertia_kg_m2"), std::string::npos) << arm;
  o.link_inertia_given = true;
  EXPECT_NE(io::joint_yaml(p, o).find("link_inertia_kg_m2"), std::string::npos);
}

// Every field of the table: the reader takes its key, set_joint_param (--set, sweep) takes its
// short name and its key, set_design_param takes its short name.
TEST(ConfigJointWriter, EveryTableFieldIsReadAndSet) {
  for (const auto& f : model::joint_fields()) {
    SCOPED_TRACE(f.key);
    // A minimal joint plus this field at 0.625 (a total J only when no inertia field is tested).
    std::map<std::string, double> keys = {{"resistance_ohm", 2.0}, {"inductance_H", 0.01},
                                          {"torque_constant_Nm_per_A", 0.1}, {"back_emf_V_s_per_rad", 0.1}};
    if (std::string(f.key).find("inertia") == std::string::npos) keys["inertia_kg_m2"] = 0.01;
    keys[f.key] = 0.625;
    std::string y = "joint:\n  controller: pid\n";  // so the controller's gains are read too
    for (const auto& [k, v] : keys) y += "  " + k + ": " + io::format_double(v) + "\n";
    const auto c = io::load_model_config(write_temp("field.yaml", y));
    EXPECT_EQ(model::field_value(c.joints[0], f), 0.625) << y;
    EXPECT_NE(c.where_field(0, f.key).find("field.yaml:"), std::string::npos);
    for (const std::string name : {std::string(f.name), std::string(f.key)}) {
      model::JointParams p;
      ASSERT_TRUE(io::set_joint_param(&p, name, 0.375)) << name;
      EXPECT_EQ(model::field_value(p, f), 0.375);
    }
    model::JointParams p;
    ASSERT_TRUE(design::set_design_param(&p, f.name, 0.25));
    EXPECT_EQ(model::field_value(p, f), 0.25);
    EXPECT_EQ(design::get_design_param(p, f.name), model::effective_value(p, f));
  }
  EXPECT_EQ(io::joint_param_names(), model::joint_field_names());
  EXPECT_EQ(design::design_param_names(), model::joint_field_names());
}

TEST(ConfigJointWriter, MisspeltParameterGetsAHintFromNamesAndKeys) {
  EXPECT_EQ(io::closest_joint_param("Bx"), "B");
  EXPECT_EQ(io::closest_joint_param("resistanse_ohm"), "resistance_ohm");
  EXPECT_EQ(io::closest_joint_param("gear_ration"), "gear_ratio");
}
