// The joint field table: names and keys unique, every numeric field of JointParams listed once,
// accessors read and write the right member, validate() checks each field by its bound.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "model/joint_fields.hpp"

using namespace jointdyn::model;

namespace {
// A valid joint given by its components (no totals), every field distinct.
JointParams distinct_components() {
  JointParams p;
  p.motor_inertia_kg_m2 = 2e-4;
  p.link_inertia_kg_m2 = 0.05;
  p.motor_damping_Nms_per_rad = 1e-4;
  p.link_damping_Nms_per_rad = 0.02;
  p.resistance_ohm = 1.2;
  p.inductance_H = 5e-4;
  p.torque_constant_Nm_per_A = 0.05;
  p.back_emf_V_s_per_rad = 0.06;
  p.gear_ratio = 20.0;
  return p;
}
}  // namespace

TEST(ModelJointFields, NamesKeysAndMembersAreUnique) {
  std::set<std::string> names, keys;
  std::vector<double JointParams::*> members;  // member pointers have no order: compare with ==
  for (const auto& f : joint_fields()) {
    SCOPED_TRACE(f.name);
    EXPECT_TRUE(names.insert(f.name).second);
    EXPECT_TRUE(keys.insert(f.key).second);
    for (auto m : members) EXPECT_FALSE(m == f.member);
    members.push_back(f.member);
    EXPECT_NE(std::string(f.description), "");
    // The YAML key carries its unit in its name (STYLE.md), except the gear ratio.
    EXPECT_EQ(std::string(f.unit).empty(), std::string(f.key) == "gear_ratio");
    EXPECT_EQ(find_joint_field(f.name), &f);
    EXPECT_EQ(find_joint_field(f.key), &f);
    EXPECT_EQ(find_joint_field_by_name(f.name), &f);
    EXPECT_EQ(find_joint_field_by_name(f.key), nullptr);  // design variables take short names only
  }
  // JointParams has 15 numeric fields (the plant's, Kp, and the controller's Kd, Ki, Tf): all in the table.
  EXPECT_EQ(joint_fields().size(), 15u);
  EXPECT_EQ(joint_field_names().size(), 15u);
  EXPECT_EQ(joint_field_keys().size(), 15u);
  EXPECT_EQ(joint_field_names_text(), "J, Jm, Jl, B, Bm, Bl, R, L, Kt, Ke, n, Kp, Kd, Ki, Tf");
  EXPECT_EQ(find_joint_field("Q"), nullptr);
  EXPECT_EQ(find_joint_field("resistance"), nullptr);
}

TEST(ModelJointFields, AccessorsReadAndWriteTheirOwnMember) {
  for (const auto& f : joint_fields()) {
    SCOPED_TRACE(f.name);
    JointParams p = distinct_components();
    const JointParams before = p;
    set_field(&p, f, 7.25);
    EXPECT_EQ(field_value(p, f), 7.25);
    for (const auto& g : joint_fields())
      if (&g != &f) {
        const double a = field_value(p, g), b = field_value(before, g);
        EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << "setting " << f.name << " changed " << g.name;
      }
  }
}

TEST(ModelJointFields, EffectiveValueOfATotalIsTheReflectedOne) {
  const JointParams p = distinct_components();
  const Lumped<double> m = lump(p);
  EXPECT_TRUE(std::isnan(field_value(p, *find_joint_field("J"))));
  EXPECT_DOUBLE_EQ(effective_value(p, *find_joint_field("J")), m.J);
  EXPECT_DOUBLE_EQ(effective_value(p, *find_joint_field("B")), m.B);
  EXPECT_EQ(effective_value(p, *find_joint_field("Jm")), p.motor_inertia_kg_m2);
  EXPECT_EQ(effective_value(p, *find_joint_field("n")), 20.0);
}

TEST(ModelJointFields, ValidateNamesEachFieldOutsideItsBound) {
  ASSERT_TRUE(validate(distinct_components()).empty());
  for (const auto& f : joint_fields()) {
    SCOPED_TRACE(f.name);
    const double bad = f.bound == FieldBound::Positive ? 0.0 : -1.0;
    JointParams p = distinct_components();
    set_field(&p, f, bad);
    const auto issues = validate(p);
    ASSERT_FALSE(issues.empty());
    EXPECT_EQ(issues.front().field, f.key);
    EXPECT_EQ(issues.front().expected, std::string("a finite value ") + to_string(f.bound));
    set_field(&p, f, std::numeric_limits<double>::infinity());
    ASSERT_FALSE(validate(p).empty());
    EXPECT_EQ(validate(p).front().field, f.key);
  }
  // A total left NaN is "not given", not an error.
  JointParams p = distinct_components();
  p.total_inertia_kg_m2 = p.total_damping_Nms_per_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(validate(p).empty());
}

TEST(ModelJointFields, LinkSideTotalsKeepTheModel) {
  for (auto conv : {BackEmfConvention::Physical, BackEmfConvention::PaperEq21}) {
    JointParams p = distinct_components();
    p.back_emf_convention = conv;
    const JointParams t = link_side_totals(p);
    const Lumped<double> a = lump(p), b = lump(t);
    EXPECT_DOUBLE_EQ(a.J, b.J);
    EXPECT_DOUBLE_EQ(a.B, b.B);
    EXPECT_DOUBLE_EQ(a.Kb, b.Kb);
    EXPECT_EQ(t.total_inertia_kg_m2, a.J);
    EXPECT_EQ(t.motor_inertia_kg_m2, 0.0);
    EXPECT_TRUE(validate(t).empty());
  }
}

TEST(ModelJointFields, BackEmfConventionWords) {
  for (const auto& w : back_emf_convention_names()) {
    BackEmfConvention c;
    ASSERT_TRUE(parse_back_emf_convention(w, &c)) << w;
    EXPECT_EQ(to_string(c), w);
  }
  BackEmfConvention c;
  EXPECT_FALSE(parse_back_emf_convention("eq21", &c));
}

TEST(ModelJointFields, ControllerGainsApplyOnlyToTheControllersThatHaveThem) {
  JointParams p;
  const JointField &kd = *find_joint_field("Kd"), &ki = *find_joint_field("Ki"), &tf = *find_joint_field("Tf");
  EXPECT_EQ(kd.key, std::string("derivative_gain_V_s_per_rad"));
  EXPECT_EQ(ki.key, std::string("integral_gain_V_per_rad_s"));
  EXPECT_EQ(tf.key, std::string("derivative_filter_s"));
  EXPECT_FALSE(field_applies(p, kd) || field_applies(p, ki) || field_applies(p, tf));  // P, the default
  EXPECT_TRUE(field_applies(p, *find_joint_field("Kp")));
  p.controller = ControllerKind::PD;
  EXPECT_TRUE(field_applies(p, kd) && field_applies(p, tf));
  EXPECT_FALSE(field_applies(p, ki));
  p.controller = ControllerKind::PID;
  EXPECT_TRUE(field_applies(p, kd) && field_applies(p, ki) && field_applies(p, tf));
  for (const auto& w : controller_names()) {
    ControllerKind c;
    ASSERT_TRUE(parse_controller(w, &c)) << w;
    EXPECT_EQ(to_string(c), w);
  }
  ControllerKind c;
  EXPECT_FALSE(parse_controller("PI", &c));
  EXPECT_EQ(controller_names(), (std::vector<std::string>{"p", "pd", "pid"}));
}

// A field's CSV column name is its short name and the unit its YAML key ends in (one vocabulary):
// sweep's swept column B_Nms_per_rad beside w_rad_s and pm_deg; the dimensionless n has none.
TEST(JointFields, ColumnNameIsTheShortNameAndTheKeysUnit) {
  for (const JointField& f : joint_fields()) {
    const std::string tag = f.unit_tag, key = f.key;
    EXPECT_EQ(tag.empty(), std::string(f.unit).empty()) << f.name << ": a unit has a tag and only a unit has one";
    if (tag.empty()) continue;
    ASSERT_GT(key.size(), tag.size() + 1) << f.name;
    EXPECT_EQ(key.substr(key.size() - tag.size() - 1), "_" + tag) << f.name << ": the key ends in its unit";
  }
  EXPECT_EQ(column_name(*find_joint_field("B")), "B_Nms_per_rad");
  EXPECT_EQ(column_name(*find_joint_field("inertia_kg_m2")), "J_kg_m2");
  EXPECT_EQ(column_name(*find_joint_field("Kp")), "Kp_V_per_rad");
  EXPECT_EQ(column_name(*find_joint_field("n")), "n");
}
