// tests/io_output_test.cpp: OutputSet, the output transaction (issue 10 item 5): a run's files are
// committed together or not at all, and nothing but them is left in the destination folder.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/writers/output.hpp"

namespace jointdyn::io {
namespace {

namespace fs = std::filesystem;
using test::slurp;
using test::temp_dir;

//! Names of the entries of a folder, sorted.
std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> n;
  for (const auto& e : fs::directory_iterator(dir)) n.push_back(e.path().filename().string());
  std::sort(n.begin(), n.end());
  return n;
}

TEST(IoOutput, CommitWritesEveryStagedFileAndNothingElse) {
  const std::string d = temp_dir();
  OutputSet out;
  out.stage(d + "/a.yaml", "a: 1\n");
  out.stage(d + "/b.txt", "report\n");
  EXPECT_FALSE(fs::exists(d + "/a.yaml")) << "staged files reach their place only at commit()";
  EXPECT_EQ(out.paths(), (std::vector<std::string>{d + "/a.yaml", d + "/b.txt"}));
  out.commit();
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(slurp(d + "/a.yaml"), "a: 1\n");
  EXPECT_EQ(slurp(d + "/b.txt"), "report\n");
  EXPECT_EQ(entries(d), (std::vector<std::string>{"a.yaml", "b.txt"})) << "a temporary file was left behind";
}

TEST(IoOutput, WithoutCommitNothingIsWrittenAndTheTemporariesAreGone) {
  const std::string d = temp_dir();
  {
    OutputSet out;
    out.stage(d + "/a.yaml", "a: 1\n");
    out.stage(d + "/b.svg", "<svg/>");
    // The temporaries live beside their destinations, each with its lock (io/writers/output_lock.hpp).
    EXPECT_EQ(entries(d).size(), 4u);
    EXPECT_TRUE(fs::exists(d + "/a.yaml.lock"));
    EXPECT_TRUE(fs::exists(d + "/b.svg.lock"));
  }
  EXPECT_TRUE(entries(d).empty());
}

TEST(IoOutput, AnExistingFileIsKeptWhenTheRunFails) {
  const std::string d = temp_dir();
  std::ofstream(d + "/FIT.yaml") << "old\n";
  {
    OutputSet out;
    out.stage(d + "/FIT.yaml", "new\n");
    out.discard();
  }
  EXPECT_EQ(slurp(d + "/FIT.yaml"), "old\n");
  EXPECT_EQ(entries(d), (std::vector<std::string>{"FIT.yaml"}));
}

TEST(IoOutput, AnUnwritableDestinationThrowsNamingItAndLeavesNoOtherFile) {
  const std::string d = temp_dir();
  try {
    OutputSet out;
    out.stage(d + "/FIT.yaml", "a: 1\n");
    out.stage(d + "/no/such/folder/report.txt", "report\n");
    out.commit();
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), d + "/no/such/folder/report.txt");
    EXPECT_NE(std::string(e.what()).find("cannot write output file"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(entries(d).empty()) << "FIT.yaml (or its temporary) was left behind";
}

TEST(IoOutput, ThePathGivenTwiceIsAnError) {
  const std::string d = temp_dir();
  OutputSet out;
  out.stage(d + "/x.txt", "1");
  EXPECT_THROW(out.stage(d + "/x.txt", "2"), InputError);
}

TEST(IoOutput, StageFileCopiesAnExistingFile) {
  const std::string d = temp_dir();
  std::ofstream(d + "/src.svg", std::ios::binary) << "<svg></svg>";
  OutputSet out;
  out.stage_file(d + "/dest.svg", d + "/src.svg");
  out.stage_file(d + "/empty.txt", "/dev/null");
  out.commit();
  EXPECT_EQ(slurp(d + "/dest.svg"), slurp(d + "/src.svg"));
  EXPECT_EQ(slurp(d + "/empty.txt"), "");
  EXPECT_THROW(out.stage_file(d + "/x.svg", d + "/missing.svg"), InputError);
}

TEST(IoOutput, CommittedFilesHaveTheUsualModeNotMkstemps0600) {
  const std::string d = temp_dir();
  const mode_t old = ::umask(022);
  write_file_atomic(d + "/r.csv", "x\n");
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat((d + "/r.csv").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  EXPECT_EQ(slurp(d + "/r.csv"), "x\n");
}

TEST(IoOutput, WriteFileAtomicReplacesTheOldContentWhole) {
  const std::string d = temp_dir();
  write_file_atomic(d + "/r.csv", "first\n");
  write_file_atomic(d + "/r.csv", "second\n");
  EXPECT_EQ(slurp(d + "/r.csv"), "second\n");
  EXPECT_EQ(entries(d), (std::vector<std::string>{"r.csv"}));
  EXPECT_THROW(write_file_atomic(d + "/missing/r.csv", "x"), InputError);
}

}  // namespace
}  // namespace jointdyn::io
