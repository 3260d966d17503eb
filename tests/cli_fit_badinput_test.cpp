// tests/cli_fit_badinput_test.cpp: the bad-input catalogue of `jointdyn fit`. Each case exits 2
// with a message naming the file and line (or the flag), and writes no output file.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {

struct BadCase {
  std::string name;
  std::string csv;       //!< data file content ("" = use csv_file as is)
  std::string config;    //!< optional config content (data file referenced as DATA)
  std::string extra;     //!< extra CLI args
  std::string expect_where;  //!< e.g. "bad.csv:4" ("" = no file location expected)
  std::string expect_text;   //!< a word the message must contain
};

const std::string kHead = "time_s,voltage_V,position_rad,current_A\n";
const std::string kRows = "0,1,0,0\n0.001,1,0.0001,0.1\n0.002,1,0.0004,0.15\n0.003,1,0.0009,0.18\n";

std::vector<BadCase> cases() {
  return {
      {"missing_voltage", "time_s,position_rad\n0,0\n0.001,0.1\n0.002,0.2\n", "", "", "bad.csv:1", "voltage_V"},
      // The header's own line, past comments (and with comments between it and the data).
      {"missing_voltage_after_comments", "# rig 3, 2026-12-01\n# encoder in rad\ntime_s,position_rad\n# start\n0,0\n0.001,0.1\n0.002,0.2\n",
       "", "", "bad.csv:3", "voltage_V"},
      {"bad_number", kHead + "0,1,0,0\n0.001,1,1.2.3,0.1\n0.002,1,0.0004,0.15\n", "", "", "bad.csv:3", "1.2.3"},
      {"nan", kHead + "0,1,0,0\n0.001,1,nan,0.1\n0.002,1,0.0004,0.15\n", "", "", "bad.csv:3", "finite"},
      {"inf", kHead + "0,1,0,0\n0.001,inf,0,0.1\n0.002,1,0.0004,0.15\n", "", "", "bad.csv:3", "finite"},
      {"time_backwards", kHead + "0,1,0,0\n0.002,1,0.0001,0.1\n0.001,1,0.0004,0.15\n", "", "", "bad.csv:4", "backwards"},
      {"duplicate_time", kHead + "0,1,0,0\n0.001,1,0.0001,0.1\n0.001,1,0.0004,0.15\n", "", "", "bad.csv:4", "duplicate"},
      {"single_row", kHead + "0,1,0,0\n", "", "", "bad.csv:2", "at least 3"},
      {"header_only", kHead, "", "", "bad.csv:1", "at least"},
      {"constant_zero_input", kHead + "0,0,0,0\n0.001,0,0,0\n0.002,0,0,0\n", "", "", "bad.csv:2", "excite"},
      {"empty_file", "", "", "", "bad.csv:1", "empty"},
      {"binary_garbage", std::string("time_s,volt\0\x01\x02\xff", 15) + "\n1,2\n", "", "", "bad.csv:1", "NUL"},
      {"wrong_field_count", kHead + "0,1,0,0\n0.001,1,0.0001\n0.002,1,0.0004,0.15\n", "", "", "bad.csv:3", "fields"},
      {"unknown_column", "time_s,voltage_V,positon_rad\n0,1,0\n0.001,1,0.1\n0.002,1,0.2\n", "", "", "bad.csv:1",
       "did you mean 'position_rad'"},
      {"no_output_column", "time_s,voltage_V\n0,1\n0.001,1\n0.002,1\n", "", "", "bad.csv:1", "no output column"},
      {"data_row_looks_like_header", "0,1,0,0\n0.001,1,0.1,0.1\n", "", "", "bad.csv:1", "header"},
      {"unknown_unit", kHead + kRows, "data:\n  files: [DATA]\n  units: {position: furlongs}\n", "", "cfg.yaml:3",
       "unknown unit 'furlongs'"},
      {"counts_without_cpr", kHead + kRows, "data:\n  files: [DATA]\n  units: {position: counts}\n", "", "cfg.yaml:3",
       "counts_per_rev"},
      {"unknown_config_key", kHead + kRows, "data:\n  files: [DATA]\nidentify:\n  loss_scael: 2\n", "", "cfg.yaml:4",
       "did you mean 'loss_scale'"},
      {"unknown_param_in_fix", kHead + kRows, "data:\n  files: [DATA]\nidentify:\n  fix: {Rx: 2}\n", "", "cfg.yaml:4",
       "unknown parameter 'Rx'"},
      {"mapped_column_missing", kHead + kRows, "data:\n  files: [DATA]\n  columns: {velocity: y}\n", "", "bad.csv:1",
       "'y'"},
      {"negative_fix_value", kHead + kRows, "", "--fix R=-2", "", "> 0"},
      {"unknown_fix_name", kHead + kRows, "", "--fix Q=2", "", "unknown parameter 'Q'"},
      {"unknown_option", kHead + kRows, "", "--frobnicate", "", "frobnicate"},
  };
}

class FitBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(FitBadInput, ExitTwoNamesFileAndLineWritesNothing) {
  const BadCase& c = GetParam();
  const std::string dir = temp_dir();
  const std::string data = dir + "/bad.csv";
  {
    std::ofstream f(data, std::ios::binary);
    f << c.csv;
  }
  std::string args = "fit ";
  if (!c.config.empty()) {
    std::string cfg = c.config;
    const auto p = cfg.find("DATA");
    if (p != std::string::npos) cfg.replace(p, 4, data);
    std::ofstream(dir + "/cfg.yaml") << cfg;
    args += "'" + dir + "/cfg.yaml'";
  } else {
    args += "--data '" + data + "'";
  }
  const std::string out = dir + "/FIT.yaml";
  args += " --out '" + out + "' -q " + c.extra;
  const RunResult r = run_jointdyn(args);
  EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err << r.out;
  if (!c.expect_where.empty()) EXPECT_NE(r.err.find(c.expect_where), std::string::npos) << c.name << ": " << r.err;
  EXPECT_NE(r.err.find(c.expect_text), std::string::npos) << c.name << ": " << r.err;
  struct stat st;
  EXPECT_NE(stat(out.c_str(), &st), 0) << c.name << ": " << out << " was written";
}

INSTANTIATE_TEST_SUITE_P(Catalogue, FitBadInput, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace jointdyn::test
