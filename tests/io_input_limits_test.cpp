// tests/io_input_limits_test.cpp: every reader takes a regular file of bounded size (issue 26):
// a folder, a device, a FIFO, a link loop or a dangling link is an InputError saying what it is;
// the limits (README "Limits") refuse by name and are raised by their environment variables.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "io/data/csv_table.hpp"
#include "io/data/input_file.hpp"
#include "io/data/suite_results.hpp"
#include "io/config/urdf_reader.hpp"
#include "io/config/yaml_reader.hpp"
#include "input_error_util.hpp"
#include "plot_util.hpp"

namespace jointdyn::io {
namespace {

namespace fs = std::filesystem;
using test::ScopedEnv;
using test::temp_dir;
using test::write_temp;

using test::error_of;

TEST(InputFile, EachKindOfNonRegularFileIsNamed) {
  const std::string d = temp_dir();
  const std::string fifo = d + "/pipe.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  fs::create_symlink(d + "/loop_b", d + "/loop_a");
  fs::create_symlink(d + "/loop_a", d + "/loop_b");
  fs::create_symlink(d + "/gone.csv", d + "/dangling.csv");
  const std::pair<std::string, std::string> cases[] = {
      {d, "data file is a directory, not a file"},
      {"/dev/zero", "data file is a device, not a regular file"},
      {fifo, "data file is a FIFO (named pipe), not a regular file"},  // and no wait for a writer
      {d + "/loop_a", "data file is a symbolic-link loop"},
      {d + "/dangling.csv", "data file is a dangling symbolic link"},
      {d + "/missing.csv", "data file does not exist"},
  };
  for (const auto& [path, expected] : cases) {
    EXPECT_EQ(error_of([&] { read_csv(path); }), path + ": " + expected);
    EXPECT_EQ("data file " + regular_file_problem(path), expected) << path;
  }
  EXPECT_EQ(regular_file_problem(write_temp("ok.csv", "t\n")), "");
}

TEST(InputFile, EveryReaderGoesThroughIt) {
  const std::string d = temp_dir();
  EXPECT_EQ(error_of([&] { load_yaml_file(d); }), d + ": config file is a directory, not a file");
  EXPECT_EQ(error_of([&] { load_yaml_file("/dev/zero"); }), "/dev/zero: config file is a device, not a regular file");
  EXPECT_EQ(error_of([&] { read_results_csv(d); }), d + ": results file is a directory, not a file");
  EXPECT_EQ(error_of([&] { read_urdf_chain("/dev/zero", "a", "b"); }), "/dev/zero: URDF is a device, not a regular file");
  // A URDF named by an arm config: a symbolic-link loop is a message, not a filesystem_error.
  fs::create_symlink(d + "/b.urdf", d + "/a.urdf");
  fs::create_symlink(d + "/a.urdf", d + "/b.urdf");
  const std::string cfg = d + "/arm.yaml";
  std::ofstream(cfg) << "arm:\n  urdf: a.urdf\n  base_link: base\n  tip_link: tip\n";
  const std::string e = error_of([&] { load_arm_config(cfg); });
  EXPECT_NE(e.find("'arm.urdf' = \"a.urdf\": is a symbolic-link loop"), std::string::npos) << e;
}

TEST(InputFile, SizeLimitRefusesByNameAndTheVariableRaisesIt) {
  const std::string p = write_temp("big.csv", "time_s,voltage_V\n0,1\n1,2\n");  // 25 bytes
  {
    ScopedEnv limit("JOINTDYN_MAX_CSV_BYTES", "20");
    EXPECT_EQ(error_of([&] { read_csv(p); }),
              p + ": data file is 25 bytes, over the limit of 20 (raise it with JOINTDYN_MAX_CSV_BYTES=BYTES)");
  }
  {
    ScopedEnv limit("JOINTDYN_MAX_CSV_BYTES", "1k");
    EXPECT_EQ(read_csv(p).rows(), 2u);
  }
  EXPECT_EQ(limit_from_env("JOINTDYN_TEST_UNSET_LIMIT", 7), 7u);
  ScopedEnv v("JOINTDYN_TEST_LIMIT", "3M");
  EXPECT_EQ(limit_from_env("JOINTDYN_TEST_LIMIT", 7), 3u << 20);
  for (const char* bad : {"abc", "-5", "0", "12x", ""}) {
    ScopedEnv b("JOINTDYN_TEST_LIMIT", bad);
    EXPECT_EQ(limit_from_env("JOINTDYN_TEST_LIMIT", 7), 7u) << bad;
  }
  EXPECT_EQ(max_config_bytes(), size_t{4} << 20);
}

std::string wide_header(size_t columns, const std::string& last) {
  std::string h;
  for (size_t i = 0; i + 1 < columns; ++i) h += "c" + std::to_string(i) + ",";
  return h + last + "\n";
}

TEST(CsvHeader, ColumnLimitAndDuplicatesFarApart) {
  // 10 001 columns: over the default limit, refused before the header is split.
  const std::string e = error_of([&] { parse_csv(wide_header(10'001, "x"), "wide.csv"); });
  EXPECT_EQ(e, "wide.csv:1: header has 10001 columns, over the limit of 10000 (raise it with JOINTDYN_MAX_CSV_COLUMNS=N)");
  // 100 000 columns (raised): read, and a name repeated 99 999 columns later is still caught
  // (a set of the names, linear in the columns, where a scan of the names so far was quadratic).
  ScopedEnv limit("JOINTDYN_MAX_CSV_COLUMNS", "200000");
  std::string text = wide_header(100'000, "last");
  std::string row;
  for (size_t i = 0; i < 100'000; ++i) row += i ? ",1" : "1";
  const CsvTable t = parse_csv(text + row + "\n", "wide.csv");
  ASSERT_EQ(t.header.size(), 100'000u);
  EXPECT_EQ(t.header.back(), "last");
  EXPECT_EQ(t.rows(), 1u);
  EXPECT_EQ(error_of([&] { parse_csv(wide_header(100'000, "c0"), "dup.csv"); }),
            "dup.csv:1: column 'c0' appears twice in the header");
}

TEST(YamlDepth, DeepNestingGetsTheDepthLimitMessage) {
  for (int depth : {70, 1000}) {  // 70: caught by jointdyn's walk; 1000: by yaml-cpp's own guard
    std::string text = "a: ";
    for (int i = 0; i < depth; ++i) text += "[";
    for (int i = 0; i < depth; ++i) text += "]";
    const std::string p = write_temp("deep.yaml", text + "\n");
    const std::string e = error_of([&] { load_yaml_file(p); });
    EXPECT_NE(e.find("maps and lists nested more than 64 levels deep, the limit"), std::string::npos) << depth << ": " << e;
  }
  const std::string ok = write_temp("ok.yaml", "a: [[[1]]]\n");
  EXPECT_TRUE(load_yaml_file(ok)["a"].IsSequence());
}

TEST(UrdfLimits, LinkCountIsBoundedBeforeUrdfdomRecurses) {
  std::string urdf = "<robot name='r'>\n<link name='l0'/>\n";
  for (int i = 1; i <= 20; ++i)
    urdf += "<link name='l" + std::to_string(i) + "'/>\n<joint name='j" + std::to_string(i) +
            "' type='fixed'><parent link='l" + std::to_string(i - 1) + "'/><child link='l" + std::to_string(i) +
            "'/></joint>\n";
  const std::string p = write_temp("chain.urdf", urdf + "</robot>\n");
  {
    ScopedEnv limit("JOINTDYN_MAX_URDF_LINKS", "10");
    EXPECT_EQ(error_of([&] { read_urdf_chain(p, "l0", "l20"); }),
              p + ": URDF has 21 links, over the limit of 10 (raise it with JOINTDYN_MAX_URDF_LINKS=N)");
  }
  EXPECT_EQ(read_urdf_chain(p, "l0", "l20").size(), 20u);  // within the default: all fixed segments
}

}  // namespace
}  // namespace jointdyn::io
