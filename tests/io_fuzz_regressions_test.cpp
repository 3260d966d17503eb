// tests/io_fuzz_regressions_test.cpp: one test per input the fuzz targets (fuzz/) found to
// escape the readers as something other than InputError. Each test feeds the minimised input
// through the same entry point and asserts the InputError names the file, line and field.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/csv_table.hpp"
#include "io/model_config.hpp"
#include "io/text.hpp"

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// What the reader says about `text` as a config file; fails the test unless it is an InputError.
std::string config_error(const std::string& name, const std::string& text) {
  const std::string p = write_file(name, text);
  try {
    jointdyn::io::load_model_config(p);
  } catch (const jointdyn::InputError& e) {
    std::remove(p.c_str());
    return e.what();
  } catch (const std::exception& e) {
    std::remove(p.c_str());
    ADD_FAILURE() << "escaped as " << typeid(e).name() << ": " << e.what();
    return "";
  }
  std::remove(p.c_str());
  ADD_FAILURE() << "accepted";
  return "";
}

}  // namespace

// fuzz_yaml_config, crash-58d1cb8b (an arm config with no 'links:' map): MapReader::map() on a
// missing key let YAML::InvalidNode ("first invalid key: links") escape and abort the program.
TEST(IoFuzzRegressions, ArmWithoutLinksIsAMissingKeyAtTheArmLine) {
  const std::string msg = config_error("arm_no_links.yaml", "# arm\narm:\n  pose: nominal\n");
  EXPECT_NE(msg.find("arm_no_links.yaml:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing key 'arm.links'"), std::string::npos) << msg;
}
