// tests/io_fuzz_regressions_test.cpp: one test per input the fuzz targets (fuzz/) found to
// escape the readers as something other than InputError. Each test feeds the minimised input
// through the same entry point and asserts the InputError names the file, line and field.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/data/csv_table.hpp"
#include "io/config/fit_result_info.hpp"
#include "io/config/model_config.hpp"
#include "io/data/suite_results.hpp"
#include "io/text/text.hpp"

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

// fuzz_fit_result: a parameter entry that is a scalar made where_of() call Mark() on the node
// of a lookup into it, which throws YAML::InvalidNode (an internal error, exit 1).
TEST(IoFuzzRegressions, FitParameterThatIsNotAMapIsNamed) {
  const std::string p = write_file("fit_scalar.yaml", "fit:\n  parameters:\n    J: 5\n");
  try {
    jointdyn::io::load_fit_result_info(p);
    ADD_FAILURE() << "accepted";
  } catch (const jointdyn::InputError& e) {
    EXPECT_EQ(std::string(e.what()), p + ":3:5: 'fit.parameters.J' should be a map {value: .., std: .., identifiable: ..}");
  }
  const std::string neg = write_file("fit_neg.yaml", "fit:\n  parameters:\n    J: {value: 1, std: -2}\n");
  try {
    jointdyn::io::load_fit_result_info(neg);
    ADD_FAILURE() << "accepted";
  } catch (const jointdyn::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'fit.parameters.J.std' = -2 is negative; a standard deviation is >= 0"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace

// fuzz_yaml_config, crash-58d1cb8b (an arm config with no 'links:' map): MapReader::map() on a
// missing key let YAML::InvalidNode ("first invalid key: links") escape and abort the program.
TEST(IoFuzzRegressions, ArmWithoutLinksIsAMissingKeyAtTheArmLine) {
  const std::string msg = config_error("arm_no_links.yaml", "# arm\narm:\n  pose: nominal\n");
  EXPECT_NE(msg.find("arm_no_links.yaml:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing key 'arm.links'"), std::string::npos) << msg;
}

namespace jointdyn::io {
namespace {
// Found by fuzz_results (10-minute run): a results file whose samples cell is 2.00133e+28 was cast
// to long (undefined behaviour); a count outside an int's range is now an error at its line.
TEST(IoFuzzRegressions, AHugeCountInAResultsFileIsAnErrorAtItsLine) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/results_huge_count.csv";
  std::string header, row;
  for (const auto& name : suite_columns()) header += (header.empty() ? "" : ",") + name;
  {
    std::ofstream f(path);
    f << header << "\nd1,a.csv,2.00133e+28,ok" << std::string(suite_columns().size() - 4, ',') << "\n";
  }
  try {
    (void)read_results_csv(path);
    FAIL() << "a samples cell of 2e28 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":2: column 'samples'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("at most 2147483647"), std::string::npos) << e.what();
  }
}
}  // namespace
}  // namespace jointdyn::io
