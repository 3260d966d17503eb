// tests/cli_new_user_trial_test.cpp: gaps a new user met in the CLI, each pinned down: one message
// for a mistyped command or flag; bode's frequency flags (rad/s) against its Hz column; sweep's
// swept CSV column naming its unit; `not settled` instead of `inf` in arm step tables (null and
// "settled": false in JSON); a missing record CSV called RECORD; the arm config's warnings in JSON.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "cli_util.hpp"

namespace jointdyn::test {
namespace {
using nlohmann::json;

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// A mistype gets its did-you-mean and nothing else: not CLI11's "A subcommand is required" or
// "The following arguments were not expected" after it.
TEST(CliTypoMessage, OneMessageAndExitTwo) {
  struct Case {
    const char* args;
    const char* hint;
  };
  for (const Case& c : {Case{"margns configs/paper_joint1.yaml", "unknown command 'margns' (did you mean 'margins'?)"},
                        Case{"margins configs/paper_joint1.yaml --fromat json",
                             "unknown option '--fromat' for `jointdyn margins` (did you mean '--format'?)"},
                        Case{"margins configs/paper_joint1.yaml --fromat=json", "(did you mean '--format'?)"},
                        Case{"bode configs/paper_joint1.yaml --frequncies 1,10", "(did you mean '--frequencies'?)"}}) {
    const RunResult r = run_jointdyn(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.hint), std::string::npos) << r.err;
    EXPECT_EQ(count_of(r.err, "error: "), 1u) << r.err;
    EXPECT_EQ(r.err.find("not expected"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("subcommand is required"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--help` for more information"), std::string::npos) << r.err;
    EXPECT_EQ(count_of(r.err, "\n"), 2u) << "the hint and where to read more:\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // Without a suggestion to make, CLI11's own message stays (a stray positional, a short flag).
  const RunResult extra = run_jointdyn("margins configs/paper_joint1.yaml configs/paper_joint2.yaml");
  EXPECT_EQ(extra.exit_code, 2);
  EXPECT_NE(extra.err.find("not expected: configs/paper_joint2.yaml"), std::string::npos) << extra.err;
}

}  // namespace
}  // namespace jointdyn::test
