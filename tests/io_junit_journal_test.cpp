// tests/io_junit_journal_test.cpp: the JUnit writer's escaping and counts, and the results
// journal of `bench --out` (issue 16): rows appended as they come, the sorted file at the end,
// a cut last row dropped on --resume.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <csignal>

#include <fstream>
#include <sstream>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/writers/junit_writer.hpp"
#include "io/writers/results_journal.hpp"
#include "suite_util.hpp"

namespace jointdyn::test {
namespace {

TEST(JunitWriter, EscapesAndCounts) {
  EXPECT_EQ(io::xml_escape("a&b<c>\"d'e\x01"), "a&amp;b&lt;c&gt;&quot;d&apos;e\\x01");
  io::SuiteRow ok = sample_row("ok"), fail = sample_row("fail"), err = sample_row("err<&>");
  fail.truth_check = "fail";
  err.status = "error";
  err.message = "x.csv:3: bad";
  ok.warnings = std::string("one") + io::kWarningSeparator + "two";
  io::BaselineComparison c;
  c.regressions.push_back({"ok", "B", "1", "2", "moved"});
  c.missing_ids = {"gone"};
  c.missing_is_regression = true;
  io::JunitCounts n;
  const std::string x = io::junit_xml({ok, fail, err}, &c, "suite", 1.5, &n);
  EXPECT_EQ(n.tests, 4);
  EXPECT_EQ(n.failures, 3);  // ok (regression), fail (truth), gone (missing)
  EXPECT_EQ(n.errors, 1);
  EXPECT_NE(x.find("<testsuite name=\"suite\" tests=\"4\" failures=\"3\" errors=\"1\" skipped=\"0\" time=\"1.500\">"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("name=\"err&lt;&amp;&gt;\""), std::string::npos) << x;
  EXPECT_NE(x.find("<failure message=\"baseline regression: B: 1 -&gt; 2: moved\" type=\"regression\">"),
            std::string::npos)
      << x;
  EXPECT_NE(x.find("<system-out>warning: one\nwarning: two\n</system-out>"), std::string::npos) << x;
}

TEST(ResultsJournal, AppendsThenEndsSorted) {
  const std::string p = temp_dir() + "/r.csv";
  {
    io::ResultsJournal j(p, {sample_row("m")});
    j.append(sample_row("z"));
    j.append(sample_row("a"));
    // The journal beside p is readable while the run goes, in finishing order; p is not written yet.
    EXPECT_FALSE(std::ifstream(p).good());
    const auto mid = io::read_results_csv(io::journal_path(p));
    ASSERT_EQ(mid.size(), 3u);
    EXPECT_EQ(mid[0].id, "m");
    EXPECT_EQ(mid[1].id, "z");
    j.finish({sample_row("z"), sample_row("a"), sample_row("m")});
  }
  EXPECT_EQ(slurp(p), io::results_csv({sample_row("a"), sample_row("m"), sample_row("z")}));
  EXPECT_FALSE(std::ifstream(io::journal_path(p)).good()) << "removed at the end";
  EXPECT_FALSE(std::ifstream(p + ".lock").good());
  // A row cut short by a kill: dropped on resume; a complete file: read whole.
  std::ofstream(p, std::ios::app) << "q,data/q.csv,20";
  bool dropped = false;
  EXPECT_EQ(io::read_results_journal(p, &dropped).size(), 3u);
  EXPECT_TRUE(dropped);
  std::ofstream(p, std::ios::app) << "\n";
  EXPECT_THROW(io::read_results_journal(p, &dropped), InputError);  // a complete but bad row is an error
}

TEST(ResultsJournal, ReadsResultsWithoutTheNewColumns) {
  // A results file written before status/message/warnings existed still reads (a baseline of last month).
  std::string csv = io::results_csv({sample_row("a")});
  const auto lines = [&] {
    std::vector<std::string> v;
    std::istringstream in(csv);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  }();
  auto drop = [](const std::string& line, int from, int count) {
    std::vector<std::string> cells(1);  // every cell, trailing empty ones too (getline drops the last)
    for (char ch : line) {
      if (ch == ',') cells.emplace_back();
      else cells.back() += ch;
    }
    cells.erase(cells.begin() + from, cells.begin() + from + count);
    std::string o;
    for (const auto& c : cells) o += (o.empty() ? "" : ",") + c;
    return o;
  };
  const std::string old = drop(lines[0], 4, 2) + "\n" + drop(lines[1], 4, 2) + "\n";
  const auto rows = io::parse_results_csv(old, "old.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].status, "converged");
  EXPECT_EQ(rows[0].warnings, "");
}

TEST(ResultsJournal, AFailedAppendLeavesThePreviousResultsWhole) {
  const std::string d = temp_dir();
  const std::string p = d + "/r.csv";
  std::ofstream(p) << "previous\n";
  {
    io::ResultsJournal j(p, {sample_row("a")});
    // A full disk, stood in for by a file size limit just above the journal's size.
    const off_t size = static_cast<off_t>(slurp(io::journal_path(p)).size());
    struct rlimit old {};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
    const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
    struct rlimit tight = old;
    tight.rlim_cur = static_cast<rlim_t>(size + 10);
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &tight), 0);
    j.append(sample_row("b"));  // cut after 10 bytes: the write fails
    ::setrlimit(RLIMIT_FSIZE, &old);
    ::signal(SIGXFSZ, old_handler);
    try {
      j.finish({sample_row("a"), sample_row("b")});
      ADD_FAILURE() << "finish() after a failed append should throw";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p + " is unchanged, the rows done are in " + io::journal_path(p)),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(slurp(p), "previous\n") << "the previous results stay whole";
  bool dropped = false;
  const auto rows = io::read_results_journal(p, &dropped);  // --resume reads the journal
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].id, "a");
  EXPECT_TRUE(dropped) << "the cut row of b";
}

TEST(ResultsJournal, AnIdStartingWithHashReadsBack) {
  const auto rows = io::parse_results_csv(io::results_csv({sample_row("#a")}), "r.csv");
  ASSERT_EQ(rows.size(), 1u);  // quoted, not a comment line
  EXPECT_EQ(rows[0].id, "#a");
}

}  // namespace
}  // namespace jointdyn::test
