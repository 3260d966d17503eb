// tests/io_suite_test.cpp: the files of a benchmark suite (issue 6): discovery of a folder or a
// manifest and the results CSV. Running and scoring are tests/pipeline_suite_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/data/suite.hpp"
#include "io/data/suite_results.hpp"
#include "suite_util.hpp"

namespace jointdyn::io {
namespace {

using test::sample_row;
using test::temp_dir;

void write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

//! The InputError's message, or "" when f does not throw one.
template <typename F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SuiteDiscovery, FolderPairsEachCsvWithItsTruthAndConfig) {
  const std::string d = temp_dir();
  write(d + "/b_step.csv", "time_s,voltage_V,position_rad\n0,1,0\n");
  write(d + "/a_prbs.csv", "time_s,voltage_V,position_rad\n0,1,0\n");
  write(d + "/a_prbs.truth.yaml", "joint: {}\n");
  write(d + "/bench.yaml", "identify: {starts: 2}\n");
  write(d + "/b_step.yaml", "identify: {starts: 3}\n");
  write(d + "/notes.txt", "not a dataset\n");
  const Suite s = load_suite(d);
  ASSERT_EQ(s.datasets.size(), 2u);
  EXPECT_EQ(s.datasets[0].id, "a_prbs");
  EXPECT_EQ(s.datasets[0].truth, d + "/a_prbs.truth.yaml");
  EXPECT_EQ(s.datasets[0].config, d + "/bench.yaml");  // the folder's common config
  EXPECT_EQ(s.datasets[1].id, "b_step");
  EXPECT_EQ(s.datasets[1].truth, "");
  EXPECT_EQ(s.datasets[1].config, d + "/b_step.yaml");  // its own config wins
}

TEST(SuiteDiscovery, ManifestResolvesPathsNextToItAndAppliesDefaults) {
  const std::string d = temp_dir();
  write(d + "/x.csv", "time_s,voltage_V,position_rad\n0,1,0\n");
  write(d + "/y.csv", "time_s,voltage_V,position_rad\n0,1,0\n");
  write(d + "/x.truth.yaml", "joint: {}\n");
  write(d + "/common.yaml", "identify: {}\n");
  write(d + "/MANIFEST.yaml",
        "defaults: {config: common.yaml, tolerance_rel: 0.02}\n"
        "datasets:\n"
        "  - {id: second, data: y.csv}\n"
        "  - data: [x.csv, y.csv]\n"
        "    truth: x.truth.yaml\n"
        "    tolerance_rel: 0.1\n");
  for (const std::string& path : {d, d + "/MANIFEST.yaml"}) {
    const Suite s = load_suite(path);
    ASSERT_EQ(s.datasets.size(), 2u) << path;
    EXPECT_EQ(s.datasets[0].id, "second");  // sorted by id
    EXPECT_EQ(s.datasets[0].config, d + "/common.yaml");
    EXPECT_DOUBLE_EQ(s.datasets[0].tolerance_rel, 0.02);
    EXPECT_EQ(s.datasets[1].id, "x");  // default id: the first data file's name
    EXPECT_EQ(s.datasets[1].data, (std::vector<std::string>{d + "/x.csv", d + "/y.csv"}));
    EXPECT_EQ(s.datasets[1].truth, d + "/x.truth.yaml");
    EXPECT_DOUBLE_EQ(s.datasets[1].tolerance_rel, 0.1);
  }
}

TEST(SuiteDiscovery, ManifestErrorsNameFileLineAndField) {
  const std::string d = temp_dir();
  write(d + "/x.csv", "time_s,voltage_V,position_rad\n0,1,0\n");
  const std::string m = d + "/MANIFEST.yaml";
  write(m, "datasets:\n  - data: x.csv\n    truht: x.truth.yaml\n");
  std::string e = input_error([&] { load_suite(m); });
  EXPECT_NE(e.find(m + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'truth'"), std::string::npos) << e;

  write(m, "datasets:\n  - data: x.csv\n  - data: missing.csv\n");
  e = input_error([&] { load_suite(m); });
  EXPECT_NE(e.find(m + ":3:"), std::string::npos) << e;
  EXPECT_NE(e.find("datasets[1].data"), std::string::npos) << e;
  EXPECT_NE(e.find("missing.csv"), std::string::npos) << e;

  write(m, "datasets:\n  - {data: x.csv, tolerance_rel: -1}\n");
  e = input_error([&] { load_suite(m); });
  EXPECT_NE(e.find(m + ":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("tolerance_rel"), std::string::npos) << e;

  write(m, "datasets:\n  - {data: x.csv}\n  - {data: x.csv}\n");
  e = input_error([&] { load_suite(m); });
  EXPECT_NE(e.find("dataset id 'x'"), std::string::npos) << e;

  write(m, "dataset:\n  - {data: x.csv}\n");
  e = input_error([&] { load_suite(m); });
  EXPECT_NE(e.find(m + ":1"), std::string::npos) << e;

  e = input_error([&] { load_suite(temp_dir()); });
  EXPECT_NE(e.find("no datasets"), std::string::npos) << e;
}

TEST(SuiteDiscovery, ManifestEntryMayTakeItsDataFromTheConfig) {
  const std::string d = temp_dir();
  test::SyntheticDataset ds;
  ds.id = "rec";
  ds.joint = test::joint_of(0.001, 0.001);
  ds.duration_s = 0.05;
  test::write_dataset(d, ds);
  write(d + "/rec_fit.yaml", "data:\n  files: [rec.csv]\n");
  write(d + "/MANIFEST.yaml", "datasets:\n  - {id: from_config, config: rec_fit.yaml}\n  - {id: none}\n");
  const std::string e = input_error([&] { load_suite(d); });
  EXPECT_NE(e.find(d + "/MANIFEST.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("datasets[1].data"), std::string::npos) << e;
  write(d + "/MANIFEST.yaml", "datasets:\n  - {id: from_config, config: rec_fit.yaml}\n");
  const Suite s = load_suite(d);
  ASSERT_EQ(s.datasets.size(), 1u);
  EXPECT_EQ(s.datasets[0].data, std::vector<std::string>{d + "/rec.csv"});
}

TEST(SuiteResults, CsvRoundTripsEveryCellExactly) {
  std::vector<SuiteRow> rows{sample_row("b"), sample_row("a, with comma \"quoted\"")};
  rows[0].design_status = "converged";
  rows[0].design_objective = 401.5;
  rows[0].design_objective_name = "peak:paper";
  rows[0].design_x = "B=0.00123 n=10";
  rows[0].undetermined = "R L";
  const std::string csv = results_csv(rows);
  const auto back = parse_results_csv(csv, "r.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, "a, with comma \"quoted\"");  // sorted by id
  EXPECT_EQ(row_cells(back[1]), row_cells(rows[0]));
  EXPECT_EQ(back[1].B, 1.0000000000000002e-3);  // round-trip formatting keeps every bit
  EXPECT_TRUE(std::isnan(back[1].fit_velocity_pct));
  EXPECT_EQ(results_csv(back), csv);
}

TEST(SuiteResults, BadResultsFilesNameFileLineAndColumn) {
  const std::string good = results_csv({sample_row("a")});
  std::string e = input_error([&] { parse_results_csv("id,samples\n", "r.csv"); });
  EXPECT_NE(e.find("r.csv:1"), std::string::npos) << e;
  EXPECT_NE(e.find("missing column"), std::string::npos) << e;
  e = input_error([&] { parse_results_csv("idd\n", "r.csv"); });
  EXPECT_NE(e.find("did you mean 'id'"), std::string::npos) << e;
  std::string bad = good;
  bad.replace(bad.find(",2001,"), 6, ",20x1,");
  e = input_error([&] { parse_results_csv(bad, "r.csv"); });
  EXPECT_NE(e.find("r.csv:2: column 'samples'"), std::string::npos) << e;
  e = input_error([&] { parse_results_csv(good + "a,b\n", "r.csv"); });
  EXPECT_NE(e.find("r.csv:3"), std::string::npos) << e;
  e = input_error([&] { parse_results_csv("", "r.csv"); });
  EXPECT_NE(e.find("empty"), std::string::npos) << e;
}

}  // namespace
}  // namespace jointdyn::io
