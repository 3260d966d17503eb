// Config loading: every bad input names file, line and key; good input keeps its locations.
#include <gtest/gtest.h>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/data/csv_table.hpp"
#include "io/config/model_config.hpp"
#include "io/text/text.hpp"
#include "model/joint.hpp"

using namespace jointdyn;
using test::write_temp;

namespace {
const char* kGood =
    "joint:\n"
    "  name: I\n"
    "  inertia_kg_m2: 0.001\n"
    "  damping_Nms_per_rad: 0.001\n"
    "  resistance_ohm: 2.5\n"
    "  inductance_H: 0.004\n"
    "  torque_constant_Nm_per_A: 0.1\n"
    "  back_emf_V_s_per_rad: 0.1\n";

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const auto p = s.find(a);
  EXPECT_NE(p, std::string::npos) << a;
  return s.replace(p, a.size(), b);
}

// Loads text as a config and returns the InputError message ("" if it loaded).
std::string load_error(const std::string& text, std::string* path_out = nullptr) {
  const std::string path = write_temp("cfg.yaml", text);
  if (path_out) *path_out = path;
  try {
    io::load_model_config(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ModelConfig, GoodConfigLoadsWithLocations) {
  const std::string path = write_temp("good.yaml", kGood);
  const auto c = io::load_model_config(path);
  ASSERT_EQ(c.joints.size(), 1u);
  EXPECT_EQ(c.joints[0].name, "I");
  EXPECT_EQ(c.joints[0].resistance_ohm, 2.5);
  EXPECT_EQ(c.where_field(0, "resistance_ohm"), path + ":5:19");
  const auto* e = c.sources.find("joint.gear_ratio");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->origin, "default");
}

// model::paper_joint1() (tests and benchmarks build their records from it) is the joint of
// configs/paper_joint1.yaml.
TEST(ModelConfig, PaperJointOneConfigMatchesTheModelsPreset) {
  const auto c = io::load_model_config(std::string(JOINTDYN_SOURCE_DIR) + "/configs/paper_joint1.yaml");
  ASSERT_EQ(c.joints.size(), 1u);
  const model::Lumped<double> a = model::lump(c.joints[0]), b = model::lump(model::paper_joint1());
  EXPECT_EQ(c.joints[0].name, model::paper_joint1().name);
  EXPECT_EQ(a.J, b.J);
  EXPECT_EQ(a.B, b.B);
  EXPECT_EQ(a.R, b.R);
  EXPECT_EQ(a.L, b.L);
  EXPECT_EQ(a.Kt, b.Kt);
  EXPECT_EQ(a.Kb, b.Kb);
}

TEST(ModelConfig, MissingKeyReportedAtItsMap) {
  std::string path;
  const auto msg = load_error(replace(kGood, "  resistance_ohm: 2.5\n", ""), &path);
  EXPECT_NE(msg.find(path + ":2:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing key 'joint.resistance_ohm'"), std::string::npos) << msg;
}

TEST(ModelConfig, MisspelledKeyGetsLineAndHint) {
  std::string path;
  const auto msg = load_error(replace(kGood, "resistance_ohm", "resistnace_ohm"), &path);
  EXPECT_NE(msg.find(path + ":5:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'joint.resistnace_ohm'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'resistance_ohm'"), std::string::npos) << msg;
}

TEST(ModelConfig, NonPositiveValueNamesFieldAndExpectation) {
  std::string path;
  const auto msg = load_error(replace(kGood, "resistance_ohm: 2.5", "resistance_ohm: -0.5"), &path);
  EXPECT_NE(msg.find(path + ":5:19"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'resistance_ohm' = -0.5 should be a finite value > 0"), std::string::npos) << msg;
}

TEST(ModelConfig, UnparsableNumber) {
  std::string path;
  const auto msg = load_error(replace(kGood, "inductance_H: 0.004", "inductance_H: 0.00.4"), &path);
  EXPECT_NE(msg.find(path + ":6:17"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot parse \"0.00.4\""), std::string::npos) << msg;
}

TEST(ModelConfig, NanIsRejected) {
  const auto msg = load_error(replace(kGood, "inductance_H: 0.004", "inductance_H: .nan"));
  EXPECT_NE(msg.find("inductance_H"), std::string::npos) << msg;
  EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
}

TEST(ModelConfig, EmptyFile) {
  std::string path;
  const auto msg = load_error("", &path);
  EXPECT_NE(msg.find(path + ":1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
}

TEST(ModelConfig, YamlSyntaxErrorHasLine) {
  std::string path;
  const auto msg = load_error("joint:\n  name: [unclosed\n  resistance_ohm: 1\n", &path);
  EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
}

TEST(ModelConfig, UnknownSectionGetsHint) {
  std::string path;
  const auto msg = load_error(std::string(kGood) + "analysys:\n  min_gm_dB: 6\n", &path);
  EXPECT_NE(msg.find(path + ":9:1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'analysis'"), std::string::npos) << msg;
}

TEST(ModelConfig, TotalAndComponentsTogetherIsAmbiguous) {
  const auto msg = load_error(std::string(kGood) + "  motor_inertia_kg_m2: 0.002\n");
  EXPECT_NE(msg.find("not both"), std::string::npos) << msg;
}

TEST(ModelConfig, BadEnumListsChoices) {
  const auto msg = load_error(std::string(kGood) + "  back_emf_convention: paper\n");
  EXPECT_NE(msg.find("physical, paper_eq21"), std::string::npos) << msg;
  EXPECT_NE(msg.find(":9:24"), std::string::npos) << msg;
}

TEST(ModelConfig, ArmNeedsAllThreeJoints) {
  const auto msg = load_error(
      "arm:\n  links:\n    upper: {mass_kg: 1, length_m: 1}\n    fore: {mass_kg: 0.1, length_m: 1}\n"
      "  joints:\n    base: {motor_inertia_kg_m2: 1e-3, resistance_ohm: 1, inductance_H: 1e-3,"
      " torque_constant_Nm_per_A: 0.1, back_emf_V_s_per_rad: 0.1}\n");
  EXPECT_NE(msg.find("missing key 'arm.joints.shoulder'"), std::string::npos) << msg;
}

TEST(ModelConfig, PaperArmLinkInertiaFromGeometry) {
  const auto c = io::load_model_config(std::string(JOINTDYN_SOURCE_DIR) + "/configs/paper_arm.yaml");
  ASSERT_EQ(c.joints.size(), 3u);
  // Worst case for the shoulder: elbow straight; m1 L1^2/3 + m2 L2^2/12 + m2 (L1 + L2/2)^2.
  EXPECT_NEAR(c.joints[1].link_inertia_kg_m2, 1.0 / 3 + 0.06 * 0.81 / 12 + 0.06 * 1.45 * 1.45, 1e-9);
  EXPECT_NEAR(c.joints[2].link_inertia_kg_m2, 0.06 * 0.81 / 3, 1e-12);
  EXPECT_EQ(c.joints[1].motor_inertia_kg_m2, 0.001);
}

TEST(Text, StrictNumbers) {
  double v;
  EXPECT_TRUE(io::parse_double(" 1e-5 ", &v));
  EXPECT_EQ(v, 1e-5);
  EXPECT_TRUE(io::parse_double("-.5", &v));
  EXPECT_EQ(v, -0.5);
  for (const char* bad : {"1.2.3", "", "abc", "0x10", "1e", "--1", "1,5", "12abc", "."})
    EXPECT_FALSE(io::parse_double(bad, &v)) << bad;
  EXPECT_EQ(io::parse_coefficients("4e-6 0.002504, 0.0125 0", "--den").size(), 4u);
  try {
    io::parse_coefficients("1 2 x", "--den");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--den: coefficient 3 \"x\""), std::string::npos) << e.what();
  }
}

TEST(CsvTable, ErrorsNameFileLineAndColumn) {
  auto err = [](const std::string& text) {
    try {
      io::parse_csv(text, "d.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("time_s,voltage_V\n0,1\n0.1,1.2.3\n").find("d.csv:3: column 'voltage_V': cannot parse \"1.2.3\""),
            std::string::npos);
  EXPECT_NE(err("time_s,voltage_V\n0,1\n0.1\n").find("d.csv:3: row has 1 fields; the header has 2"), std::string::npos);
  EXPECT_NE(err("").find("empty"), std::string::npos);
  EXPECT_NE(err("time_s,voltage_V\n0,nan\n").find("d.csv:2: column 'voltage_V': nan is not a finite number"),
            std::string::npos);
  EXPECT_NE(err("0,1\n1,2\n").find("looks like data"), std::string::npos);
  EXPECT_NE(err(std::string("a,b\n1,\0\n", 8)).find("NUL"), std::string::npos);
  const auto t = io::parse_csv("# comment\ntime_s;voltage_V\r\n0;1\r\n\r\n0.5;2\r\n", "d.csv");
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.where(1), "d.csv:5");
  EXPECT_EQ(t.columns[1][1], 2.0);
}
