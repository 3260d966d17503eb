// tests/cli_bench_nightly_test.cpp: `jointdyn bench` for a fleet's nightly run (issue 16): a bad
// file is an error row and never stops the run, stuck and spiky channels are named in warnings,
// --junit writes JUnit XML (checked by tests/checks/junit_schema.py), summary.failed counts every
// failed dataset, and a killed run resumed with --resume equals an uninterrupted one.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "cli_util.hpp"
#include "io/data/suite_results.hpp"
#include "suite_util.hpp"

namespace jointdyn::test {
namespace {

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

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

//! Rewrite column `col` of every data row of a CSV file with f(row index, old cell).
void edit_column(const std::string& path, size_t col, const std::function<std::string(size_t, const std::string&)>& f) {
  auto lines = lines_of(slurp(path));
  std::ofstream out(path, std::ios::binary);
  out << lines[0] << "\n";
  for (size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> cells;
    std::stringstream ss(lines[i]);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    cells[col] = f(i - 1, cells[col]);
    for (size_t c = 0; c < cells.size(); ++c) out << (c ? "," : "") << cells[c];
    out << "\n";
  }
}

SyntheticDataset small(const std::string& id, unsigned seed, bool current = true, bool truth = true) {
  SyntheticDataset d;
  d.id = id;
  d.joint = joint_of(0.001 + 0.0001 * seed, 0.001 + 0.0002 * seed);
  d.duration_s = 0.5;
  d.seed = seed;
  d.current = current;
  d.truth = truth;
  return d;
}

std::map<std::string, nlohmann::json> rows_by_id(const nlohmann::json& j) {
  std::map<std::string, nlohmann::json> m;
  for (const auto& r : j["datasets"]) m[r["id"].get<std::string>()] = r;
  return m;
}

TEST(BenchNightly, BadFilesAreErrorRowsStuckAndSpikyChannelsAreWarnings) {
  const std::string d = temp_dir();
  for (unsigned i = 0; i < 3; ++i) write_dataset(d, small("good_" + std::to_string(i), 20 + i));
  // A NaN cell, a truncated last line, an empty file, a missing column.
  write_dataset(d, small("nan", 30, true, false));
  edit_column(d + "/nan.csv", 2, [](size_t k, const std::string& c) { return k == 100 ? std::string("nan") : c; });
  write_dataset(d, small("truncated", 31, true, false));
  {
    std::string t = slurp(d + "/truncated.csv");
    std::ofstream(d + "/truncated.csv", std::ios::binary) << t.substr(0, t.size() - 4);  // cut inside a number
  }
  std::ofstream(d + "/empty.csv").close();
  std::ofstream(d + "/nocolumn.csv") << "time_s,position_rad\n0,0\n0.001,0.1\n0.002,0.2\n";
  // A stuck encoder beside a working current sensor; a stuck encoder alone; a spiky record.
  write_dataset(d, small("stuck", 32, true, false));
  edit_column(d + "/stuck.csv", 2, [](size_t, const std::string&) { return std::string("0.75"); });
  write_dataset(d, small("stuck_alone", 33, false, false));
  edit_column(d + "/stuck_alone.csv", 2, [](size_t, const std::string&) { return std::string("0.75"); });
  write_dataset(d, small("spiky", 34, true, false));
  edit_column(d + "/spiky.csv", 2, [](size_t k, const std::string& c) {
    return k == 300 || k == 600 ? io::format_double(std::stod(c) + 0.05) : c;
  });

  const std::string out = temp_dir() + "/results.csv";  // not in the suite folder: it would be a dataset
  const auto r = run_jointdyn("bench " + d + " --jobs 2 --quiet --format json --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  auto rows = rows_by_id(j);
  ASSERT_EQ(rows.size(), 10u);
  for (unsigned i = 0; i < 3; ++i) {
    const auto& g = rows["good_" + std::to_string(i)];
    EXPECT_EQ(g["status"], "converged") << g.dump();
    EXPECT_EQ(g["truth_check"], "pass") << g.dump();
    EXPECT_EQ(g["warnings"], "") << g.dump();
    EXPECT_EQ(g["message"], "");
  }
  auto expect_error = [&](const std::string& id, const std::string& what) {
    SCOPED_TRACE(id);
    EXPECT_EQ(rows[id]["status"], "error") << rows[id].dump();
    EXPECT_NE(rows[id]["message"].get<std::string>().find(what), std::string::npos) << rows[id].dump();
    EXPECT_EQ(rows[id]["failed"], true);
  };
  expect_error("nan", d + "/nan.csv:102: column 'position_rad': nan is not a finite number");
  expect_error("truncated", d + "/truncated.csv:1002: the last row has no line break: the file looks truncated");
  expect_error("empty", d + "/empty.csv");
  expect_error("nocolumn", "missing column 'voltage_V'");
  expect_error("stuck_alone", "position is constant (0.75 rad) in all 1001 samples");
  expect_error("stuck_alone", "only output: nothing to fit");
  EXPECT_EQ(rows["stuck"]["status"], "converged") << rows["stuck"].dump();
  EXPECT_NE(rows["stuck"]["warnings"].get<std::string>().find("position is constant (0.75 rad)"), std::string::npos)
      << rows["stuck"].dump();
  EXPECT_TRUE(rows["stuck"]["fit_position_pct"].is_null()) << "the stuck channel is not scored";
  EXPECT_LT(rows["stuck"]["iterations"].get<int>(), 200) << rows["stuck"].dump();
  EXPECT_EQ(rows["spiky"]["status"], "converged");
  EXPECT_NE(rows["spiky"]["warnings"].get<std::string>().find("position: 2 outlier(s) beyond 6 sigma"),
            std::string::npos)
      << rows["spiky"].dump();
  EXPECT_EQ(j["summary"]["errors"], 5);
  EXPECT_EQ(j["summary"]["failed"], 5);
  EXPECT_EQ(j["summary"]["with_warnings"], 2);
  // The results file holds every row, errors included, and reads back.
  const auto back = io::read_results_csv(out);
  ASSERT_EQ(back.size(), 10u);
  EXPECT_EQ(back[0].id, "empty");
  EXPECT_EQ(back[0].status, "error");
  // The table names them too.
  const auto t = run_jointdyn("bench " + d + " --jobs 2 --quiet");
  EXPECT_EQ(t.exit_code, 1);
  EXPECT_NE(t.out.find("ERROR   nan: " + d + "/nan.csv:102"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("warning stuck: " + d + "/stuck.csv: position is constant"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("5 dataset(s) FAILED (5 could not be read or fitted"), std::string::npos) << t.out;
}

TEST(BenchNightly, FitOfATruncatedOrStuckFileSaysSo) {
  const std::string d = temp_dir();
  write_dataset(d, small("cut", 40, true, false));
  std::string t = slurp(d + "/cut.csv");
  std::ofstream(d + "/cut.csv", std::ios::binary) << t.substr(0, t.size() - 4);
  auto r = run_jointdyn("fit --data " + d + "/cut.csv -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d + "/cut.csv:1002: the last row has no line break"), std::string::npos) << r.err;
  // A short last row (a writer killed between fields).
  std::ofstream(d + "/short.csv", std::ios::binary) << t.substr(0, t.rfind(','));
  std::ofstream(d + "/short.csv", std::ios::app) << "\n";
  r = run_jointdyn("fit --data " + d + "/short.csv -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(d + "/short.csv:1002: row has 3 fields; the header has 4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;

  write_dataset(d, small("stuck", 41, true, false));
  edit_column(d + "/stuck.csv", 2, [](size_t, const std::string&) { return std::string("0"); });
  r = run_jointdyn("fit --data " + d + "/stuck.csv -q --format json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("fit: warning: " + d + "/stuck.csv: position is 0 in all 1001 samples"), std::string::npos)
      << r.err;
  write_dataset(d, small("alone", 42, false, false));
  edit_column(d + "/alone.csv", 2, [](size_t, const std::string&) { return std::string("3"); });
  r = run_jointdyn("fit --data " + d + "/alone.csv -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("only output: nothing to fit"), std::string::npos) << r.err;
}

bool have_python() { return std::system("command -v python3 >/dev/null 2>&1") == 0; }

TEST(BenchNightly, JunitAndSummaryCountEveryFailedDataset) {
  const std::string d = temp_dir();
  for (unsigned i = 0; i < 4; ++i) write_dataset(d, small("joint_" + std::to_string(i), 50 + i));
  std::ofstream(d + "/odd&<id>.csv").close();  // an error, with XML's special characters in it
  const std::string o = temp_dir();  // outputs: not in the suite folder, where a CSV is a dataset
  const std::string base = o + "/base.csv";
  auto r = run_jointdyn("bench " + d + " --jobs 2 --quiet --out " + base);
  ASSERT_EQ(r.exit_code, 1) << r.err;  // the empty file
  // A baseline claiming better fits for two datasets: two regressions.
  auto rows = io::read_results_csv(base);
  ASSERT_EQ(rows.size(), 5u);
  rows[0].fit_position_pct = 101.0;
  rows[2].fit_current_pct = 101.0;
  std::ofstream(o + "/better.csv") << io::results_csv(rows);
  const std::string xml = o + "/run.xml";
  r = run_jointdyn("bench " + d + " --jobs 2 --quiet --format json --baseline " + o + "/better.csv --junit " + xml);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["baseline"]["regressions"].size(), 2u) << j["baseline"].dump(2);
  EXPECT_EQ(j["summary"]["regressed"], 2);
  EXPECT_EQ(j["summary"]["errors"], 1);
  EXPECT_EQ(j["summary"]["failed"], 3) << "two regressed datasets and one that could not be read";
  const std::string text = slurp(xml);
  EXPECT_NE(text.find("name=\"odd&amp;&lt;id&gt;\""), std::string::npos) << text;
  EXPECT_NE(text.find("<failure message=\"baseline regression: fit_position_pct"), std::string::npos) << text;
  EXPECT_NE(text.find("<error message=\"" + d + "/odd&amp;&lt;id&gt;.csv"), std::string::npos) << text;
  if (!have_python()) GTEST_SKIP() << "python3 not found: the schema check of the XML is skipped";
  const std::string check = "python3 '" + source_dir() + "/tests/checks/junit_schema.py' '" + xml +
                            "' --tests 5 --failures 2 --errors 1 --names 'joint_0,joint_1,joint_2,joint_3,odd&<id>'";
  EXPECT_EQ(std::system(check.c_str()), 0) << text;
  // A clean run: no failure, no error.
  r = run_jointdyn("bench " + d + " --jobs 2 --quiet --shard 2/2 --junit " + xml);
  const std::string clean = "python3 '" + source_dir() + "/tests/checks/junit_schema.py' '" + xml +
                            "' --failures 0 --errors 0 --tests 2";
  EXPECT_EQ(std::system(clean.c_str()), 0) << slurp(xml);
}

//! Start `jointdyn args` in the background (stdout/stderr to files); returns its pid.
pid_t spawn_jointdyn(const std::string& args, const std::string& log) {
  const std::string cmd = "cd '" + source_dir() + "' && exec '" + std::string(JOINTDYN_BIN) + "' " + args + " >'" +
                          log + "' 2>&1 </dev/null";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

TEST(BenchNightly, KilledRunResumedEqualsAnUninterruptedRun) {
  const std::string d = temp_dir();
  for (unsigned i = 0; i < 8; ++i) {
    SyntheticDataset ds = small("joint_" + std::to_string(i), 60 + i);
    ds.duration_s = 1.0;
    write_dataset(d, ds);
  }
  const std::string o = temp_dir();  // outputs: not in the suite folder, where a CSV is a dataset
  const std::string full = o + "/full.csv", journal = o + "/journal.csv";
  ASSERT_EQ(run_jointdyn("bench " + d + " --jobs 1 --quiet --out " + full).exit_code, 0);

  const pid_t pid = spawn_jointdyn("bench " + d + " --jobs 1 --quiet --out " + journal, o + "/killed.log");
  ASSERT_GT(pid, 0);
  size_t rows_at_kill = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto ls = lines_of(slurp(journal + ".journal"));  // beside --out while the run goes
    if (ls.size() >= 4) {  // the header and 3 rows
      kill(pid, SIGKILL);
      rows_at_kill = ls.size() - 1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed: " << slurp(o + "/killed.log");
  ASSERT_GE(rows_at_kill, 3u);
  // What the killed run left: the header and the rows it finished, in the order they finished,
  // in the journal; --out itself is not written before the run completes.
  EXPECT_FALSE(std::ifstream(journal).good());
  const auto kept = io::read_results_csv(journal + ".journal");
  ASSERT_GE(kept.size(), 3u);
  ASSERT_LT(kept.size(), 8u);

  auto r = run_jointdyn("bench " + d + " --jobs 1 --resume " + journal);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("resuming from " + journal + ": " + std::to_string(kept.size()) + " of 8 dataset(s) already done"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("bench: " + std::to_string(8 - kept.size()) + " dataset(s) over 1 job(s)"), std::string::npos)
      << r.err;
  EXPECT_EQ(rows_without_time(journal), rows_without_time(full));
  EXPECT_EQ(lines_of(slurp(journal)).size(), 9u);
  EXPECT_FALSE(std::ifstream(journal + ".journal").good()) << "the journal is removed at the end";
  EXPECT_FALSE(std::ifstream(journal + ".lock").good());

  // A row cut by the kill (no line break) is dropped and its dataset runs again.
  const std::string cut = o + "/cut.csv";
  {
    const auto ls = lines_of(slurp(full));
    std::ofstream o(cut, std::ios::binary);
    o << ls[0] << "\n" << ls[1] << "\n" << ls[2].substr(0, ls[2].size() / 2);
  }
  r = run_jointdyn("bench " + d + " --jobs 1 --resume " + cut + " --out " + o + "/from_cut.csv");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 of 8 dataset(s) already done (its cut last row dropped"), std::string::npos) << r.err;
  EXPECT_EQ(rows_without_time(o + "/from_cut.csv"), rows_without_time(full));

  // A results file of another suite is refused before anything runs (exit 2, nothing written).
  const std::string other = temp_dir();
  write_dataset(other, small("elsewhere", 70));
  r = run_jointdyn("bench " + other + " --resume " + full + " --out " + o + "/other.csv");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("dataset 'joint_0' is not in this run"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(o + "/other.csv"), "");
}

}  // namespace
}  // namespace jointdyn::test
