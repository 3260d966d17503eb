// tests/io_yaml_reader_test.cpp: a key repeated in any map of a YAML file is an error naming
// both lines (issue 10 item 6), for every kind of file read through load_yaml_file.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>

#include "core/error.hpp"
#include "io/config/model_config.hpp"
#include "io/config/yaml_reader.hpp"
#include "cli_util.hpp"

namespace jointdyn::io {
namespace {

using jointdyn::test::write_temp;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kJointWithDuplicate =
    "joint:\n"                           // line 1
    "  name: dup\n"                      // 2
    "  inertia_kg_m2: 0.001\n"           // 3
    "  damping_Nms_per_rad: 0.001\n"     // 4
    "  resistance_ohm: 2.5\n"            // 5
    "  inductance_H: 0.004\n"            // 6
    "  torque_constant_Nm_per_A: 0.1\n"  // 7
    "  back_emf_V_s_per_rad: 0.1\n"      // 8
    "  resistance_ohm: 3.5\n";           // 9

TEST(YamlDuplicateKeys, LoadNamesBothLinesWithTheColumnOfTheSecond) {
  const std::string p = write_temp("dup.yaml", kJointWithDuplicate);
  EXPECT_EQ(error_of([&] { load_yaml_file(p); }), p + ":9:3: duplicate key 'resistance_ohm' (first at line 5)");
}

TEST(YamlDuplicateKeys, TheJointConfigLoaderRefusesIt) {
  const std::string p = write_temp("dup.yaml", kJointWithDuplicate);
  EXPECT_NE(error_of([&] { load_model_config(p); }).find(":9:3: duplicate key 'resistance_ohm' (first at line 5)"),
            std::string::npos);
}

TEST(YamlDuplicateKeys, TopLevelSectionsCount) {
  const std::string p = write_temp("dup.yaml", "analysis:\n  peak_definition: paper\nanalysis:\n  peak_definition: paper\n");
  EXPECT_EQ(error_of([&] { load_yaml_file(p); }), p + ":3:1: duplicate key 'analysis' (first at line 1)");
}

TEST(YamlDuplicateKeys, MapsInsideListsAndFlowMapsAreChecked) {
  const std::string list = write_temp("suite.yaml", "datasets:\n  - id: a\n    data: a.csv\n    id: b\n");
  EXPECT_EQ(error_of([&] { load_yaml_file(list); }), list + ":4:5: duplicate key 'id' (first at line 2)");
  const std::string flow = write_temp("flow.yaml", "design:\n  vary: {B: [0.1, 1], B: [1, 2]}\n");
  EXPECT_NE(error_of([&] { load_yaml_file(flow); }).find("duplicate key 'B' (first at line 2)"), std::string::npos);
}

TEST(YamlDuplicateKeys, QuotedAndPlainSpellingsAreTheSameKey) {
  const std::string p = write_temp("dup.yaml", "joint:\n  name: a\n  \"name\": b\n");
  EXPECT_EQ(error_of([&] { load_yaml_file(p); }), p + ":3:3: duplicate key 'name' (first at line 2)");
}

TEST(YamlDuplicateKeys, TheSameKeyInSiblingMapsIsFine) {
  const std::string p = write_temp("ok.yaml", "a:\n  x: 1\nb:\n  x: 2\nc:\n  - x: 1\n  - x: 2\n");
  EXPECT_EQ(error_of([&] { load_yaml_file(p); }), "(no error)");
}

TEST(YamlDuplicateKeys, AliasesAndSelfReferencesTerminate) {
  // `&a [*a]` is a cycle in yaml-cpp's node graph; a billion-laughs fan-out is walked once.
  const std::string cyc = write_temp("cycle.yaml", "x: &a [1, *a]\ny: &b {k: *b}\n");
  EXPECT_EQ(error_of([&] { load_yaml_file(cyc); }), "(no error)");
  std::string laughs = "l0: &l0 {a: 1}\n";
  for (int i = 1; i < 40; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    laughs += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + prev + ", " + prev + "]\n";
  }
  const std::string big = write_temp("laughs.yaml", laughs);
  EXPECT_EQ(error_of([&] { load_yaml_file(big); }), "(no error)");
  const std::string dup = write_temp("alias_dup.yaml", "base: &b {k: 1, k: 2}\nuse: *b\n");
  EXPECT_EQ(error_of([&] { load_yaml_file(dup); }), dup + ":1:17: duplicate key 'k' (first at line 1)");
}

TEST(YamlDuplicateKeys, MapReaderChecksAMapNotReadFromAFile) {
  const YAML::Node n = YAML::Load("a: 1\nb: 2\na: 3\n");
  EXPECT_EQ(error_of([&] { MapReader r(n, "inline.yaml", "", nullptr); }),
            "inline.yaml:3:1: duplicate key 'a' (first at line 1)");
}

}  // namespace
}  // namespace jointdyn::io
