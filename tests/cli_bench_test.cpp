// tests/cli_bench_test.cpp: `jointdyn bench` end to end: a small synthetic suite, shards merged
// against one run, --jobs 1 vs 2, --baseline gating, progress lines and bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <dirent.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "cli_util.hpp"
#include "io/data/suite_results.hpp"
#include "suite_util.hpp"

namespace jointdyn::test {
namespace {

bool exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

//! Rows of a results CSV with the timing column blanked, for run-to-run comparison.
std::vector<std::vector<std::string>> rows_without_time(const std::string& path) {
  std::vector<std::vector<std::string>> out;
  for (const auto& r : io::read_results_csv(path)) {
    auto cells = io::row_cells(r);
    for (size_t i = 0; i < cells.size(); ++i)
      if (io::is_timing_column(io::suite_columns()[i])) cells[i] = "";
    out.push_back(cells);
  }
  return out;
}

class BenchCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(temp_dir());
    for (const auto& d : small_suite()) write_dataset(*dir_, d);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string* dir_;
};
std::string* BenchCli::dir_ = nullptr;

TEST_F(BenchCli, SmallSuiteJsonHasEveryRowWithinTolerance) {
  const auto r = run_jointdyn("bench " + *dir_ + " --jobs 2 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["jobs"], 2);
  EXPECT_EQ(j["shard"], "1/1");
  ASSERT_EQ(j["datasets"].size(), 5u);
  const auto truth = small_suite();
  for (size_t i = 0; i < 5; ++i) {
    const auto& row = j["datasets"][i];
    SCOPED_TRACE(truth[i].id);
    EXPECT_EQ(row["id"], truth[i].id);
    EXPECT_EQ(row["samples"], 2001);
    EXPECT_EQ(row["status"], "converged");
    EXPECT_EQ(row["truth_check"], "pass");
    EXPECT_EQ(row["identifiable"], "yes");
    EXPECT_LT(row["max_rel_error"].get<double>(), 0.05);
    EXPECT_NEAR(row["J"].get<double>(), truth[i].joint.total_inertia_kg_m2, 0.05 * truth[i].joint.total_inertia_kg_m2);
    EXPECT_GT(row["fit_position_pct"].get<double>(), 99.0);
    EXPECT_TRUE(row["fit_velocity_pct"].is_null());
    EXPECT_EQ(row["failed"], false);
  }
  EXPECT_EQ(j["summary"]["datasets"], 5);
  EXPECT_EQ(j["summary"]["truth_pass"], 5);
  EXPECT_EQ(j["summary"]["failed"], 0);
  EXPECT_EQ(j["ok"], true);
}

TEST_F(BenchCli, ThreeShardsMergedEqualOneRun) {
  const std::string out = temp_dir();
  auto r = run_jointdyn("bench " + *dir_ + " --jobs 2 --quiet --out " + out + "/all.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string parts;
  size_t total = 0;
  for (int i = 1; i <= 3; ++i) {
    const std::string p = out + "/part" + std::to_string(i) + ".csv";
    r = run_jointdyn("bench " + *dir_ + " --shard " + std::to_string(i) + "/3 --jobs 1 --quiet --out " + p);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    total += io::read_results_csv(p).size();
    parts += " " + p;
  }
  EXPECT_EQ(total, 5u);  // 2 + 2 + 1
  r = run_jointdyn("bench --merge" + parts + " --out " + out + "/merged.csv --format csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto one = rows_without_time(out + "/all.csv");
  ASSERT_EQ(one.size(), 5u);
  EXPECT_EQ(rows_without_time(out + "/merged.csv"), one);
  // The same shards in another order merge to the same table.
  r = run_jointdyn("bench --merge " + out + "/part3.csv " + out + "/part1.csv " + out + "/part2.csv --out " + out +
                   "/merged2.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rows_without_time(out + "/merged2.csv"), one);
  // Giving a shard twice is an error that names the dataset, and writes nothing.
  r = run_jointdyn("bench --merge" + parts + " " + out + "/part1.csv --out " + out + "/dup.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is also in"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(out + "/dup.csv"));
}

TEST_F(BenchCli, OneJobAndTwoJobsGiveTheSameRows) {
  const std::string out = temp_dir();
  ASSERT_EQ(run_jointdyn("bench " + *dir_ + " --jobs 1 --quiet --out " + out + "/j1.csv").exit_code, 0);
  ASSERT_EQ(run_jointdyn("bench " + *dir_ + " --jobs 2 --quiet --out " + out + "/j2.csv").exit_code, 0);
  const auto a = rows_without_time(out + "/j1.csv");
  ASSERT_EQ(a.size(), 5u);
  EXPECT_EQ(rows_without_time(out + "/j2.csv"), a);
}

TEST_F(BenchCli, BaselineGatesAccuracyNotTime) {
  const std::string out = temp_dir();
  ASSERT_EQ(run_jointdyn("bench " + *dir_ + " --quiet --out " + out + "/base.csv").exit_code, 0);
  // Against itself: no regression, exit 0.
  auto r = run_jointdyn("bench " + *dir_ + " --quiet --baseline " + out + "/base.csv");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("baseline: ok"), std::string::npos) << r.out;
  // A baseline that claims a better fit for joint_c (and a much faster time for joint_a, which is
  // not gated): exit 1, naming the dataset and the field.
  auto rows = io::read_results_csv(out + "/base.csv");
  rows[0].time_s = 1e-9;
  rows[2].fit_position_pct = 100.0 + 1.0;
  std::ofstream(out + "/better.csv") << io::results_csv(rows);
  r = run_jointdyn("bench " + *dir_ + " --quiet --baseline " + out + "/better.csv --format json");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["baseline"]["regressions"].size(), 1u) << j["baseline"].dump(2);
  EXPECT_EQ(j["baseline"]["regressions"][0]["id"], "joint_c");
  EXPECT_EQ(j["baseline"]["regressions"][0]["field"], "fit_position_pct");
  EXPECT_EQ(j["ok"], false);
  // A shard compared with the whole baseline: the other datasets are not regressions.
  r = run_jointdyn("bench " + *dir_ + " --shard 2/3 --quiet --baseline " + out + "/base.csv");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST_F(BenchCli, ProgressIsOnePlainLinePerDatasetWhenNotATerminal) {
  const auto r = run_jointdyn("bench " + *dir_ + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int k = 1; k <= 5; ++k)
    EXPECT_NE(r.err.find("bench: [" + std::to_string(k) + "/5] "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ETA"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no carriage returns off a terminal";
  EXPECT_NE(r.out.find("TOTAL 5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("5/5 pass"), std::string::npos) << r.out;
}

TEST_F(BenchCli, ListShowsTheShardsDatasets) {
  const auto r = run_jointdyn("bench " + *dir_ + " --shard 1/2 --list --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["datasets"].size(), 3u);  // positions 0, 2, 4 of the sorted ids
  EXPECT_EQ(j["datasets"][0]["id"], "joint_a");
  EXPECT_EQ(j["datasets"][1]["id"], "joint_c");
  EXPECT_EQ(j["datasets"][2]["id"], "joint_e");
  EXPECT_EQ(j["datasets"][0]["truth"], *dir_ + "/joint_a.truth.yaml");
}

TEST(BenchCliDatasets, BundledSuiteHasEveryTruthWithinTolerance) {
  // Every datasets/*.csv is a dataset; each with a <id>.truth.yaml must pass its truth check.
  std::vector<std::string> ids;
  if (DIR* dp = opendir((source_dir() + "/datasets").c_str())) {
    while (const dirent* e = readdir(dp)) {
      const std::string n = e->d_name;
      if (n.size() > 4 && n.compare(n.size() - 4, 4, ".csv") == 0) ids.push_back(n.substr(0, n.size() - 4));
    }
    closedir(dp);
  }
  // datasets/ is part of the repository: an empty one is a broken checkout, not a reason to skip.
  ASSERT_FALSE(ids.empty()) << "no CSV files in " << source_dir() << "/datasets";
  // Gated against the committed accuracy baseline too (refresh it with
  // `jointdyn bench datasets/ --out bench/baselines/datasets.csv` after an intended change).
  const auto r = run_jointdyn("bench datasets/ --jobs 2 --quiet --format json --baseline bench/baselines/datasets.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out.substr(0, 2000);
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["datasets"].size(), ids.size());
  int with_truth = 0;
  for (const auto& row : j["datasets"]) {
    const std::string id = row["id"];
    SCOPED_TRACE(id);
    EXPECT_EQ(row["status"], "converged");
    if (exists(source_dir() + "/datasets/" + id + ".truth.yaml")) {
      ++with_truth;
      EXPECT_EQ(row["truth_check"], "pass") << row.dump();
      EXPECT_LE(row["max_rel_error"].get<double>(), row["tolerance_rel"].get<double>());
    }
    // A record that cannot separate the parameters is scored on the combinations it determines.
    if (row["identifiable"] == "no")
      EXPECT_TRUE((std::set<std::string>{"b0", "a1", "a0", "dc_gain", "tau1", "tau2"}.count(row["max_rel_error_param"])))
          << row.dump();
  }
  EXPECT_GT(with_truth, 0);
  EXPECT_EQ(j["summary"]["truth_pass"], with_truth);
  EXPECT_EQ(j["summary"]["failed"], 0);
  EXPECT_EQ(j["baseline"]["regressed"], false) << j["baseline"].dump(2);
  EXPECT_GT(j["baseline"]["compared"].get<int>(), 0) << j["baseline"].dump(2);  // new datasets are not regressions
}

TEST(BenchCliErrors, FailedTruthCheckExitsOne) {
  const std::string d = temp_dir();
  SyntheticDataset ds;
  ds.id = "tight";
  ds.joint = joint_of(0.001, 0.001);
  ds.tolerance_rel = 1e-12;
  write_dataset(d, ds);
  const auto r = run_jointdyn("bench " + d + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
}

TEST(BenchCliErrors, BadInputExitsTwoNamesFileLineAndWritesNothing) {
  const std::string d = temp_dir();
  std::ofstream(d + "/a.csv") << "time_s,voltage_V,position_rad\n0,1,0\n0.001,1,x\n0.002,1,0\n";
  const std::string out = d + "/out.csv";
  // A bad data file is the dataset's error (a row, exit 1), not the run's (issue 16).
  auto r = run_jointdyn("bench " + d + " --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("ERROR   a: " + d + "/a.csv:3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("position_rad"), std::string::npos) << r.out;
  ASSERT_TRUE(exists(out));
  ASSERT_EQ(io::read_results_csv(out).size(), 1u);
  EXPECT_EQ(io::read_results_csv(out)[0].status, "error");
  std::remove(out.c_str());

  std::ofstream(d + "/MANIFEST.yaml") << "datasets:\n  - data: a.csv\n    config: nope.yaml\n";
  r = run_jointdyn("bench " + d + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d + "/MANIFEST.yaml:3:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nope.yaml"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(out));

  r = run_jointdyn("bench " + d + " --shard 4/3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard 4/3"), std::string::npos) << r.err;

  std::ofstream(d + "/bad_base.csv") << "id,samples\nx,1\n";
  r = run_jointdyn("bench " + d + " --baseline " + d + "/bad_base.csv --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d + "/bad_base.csv:1"), std::string::npos) << r.err;
  EXPECT_FALSE(exists(out));

  r = run_jointdyn("bench");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("needs a suite"), std::string::npos) << r.err;
  r = run_jointdyn("bench " + d + " --merge " + out);
  EXPECT_EQ(r.exit_code, 2);
  r = run_jointdyn("bench /no/such/folder");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/no/such/folder"), std::string::npos) << r.err;
}

TEST(BenchCliErrors, HelpTeachesWithExamples) {
  const auto r = run_jointdyn("bench --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const std::string s : {"--shard 2/3", "--merge", "--baseline", "--jobs", "MANIFEST.yaml", "Examples:", "--resume",
                              "--junit", "journal"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

}  // namespace
}  // namespace jointdyn::test
