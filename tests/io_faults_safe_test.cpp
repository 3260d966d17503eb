// tests/io_faults_safe_test.cpp: no internal error and no silent wrong answer from a reader or
// writer (issue 26): non-UTF-8 names escaped in JSON and XML, non-finite baseline cells refused,
// one record given twice refused, DH names unique, every *.csv of a suite folder a dataset,
// gnuplot bounded in time, temporaries removed when a signal ends the run.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/config/arm_config.hpp"
#include "io/data/measurement.hpp"
#include "io/writers/output.hpp"
#include "io/render/plot.hpp"
#include "io/data/suite.hpp"
#include "io/data/suite_results.hpp"
#include "io/text/text.hpp"
#include "io/text/xml_text.hpp"
#include "input_error_util.hpp"
#include "plot_util.hpp"
#include "suite_util.hpp"

namespace jointdyn::io {
namespace {

namespace fs = std::filesystem;
using test::ScopedEnv;
using test::temp_dir;
using test::write_temp;

using test::error_of;

TEST(Utf8Escape, InvalidBytesBecomeVisibleEscapesValidTextStays) {
  EXPECT_EQ(escape_invalid_utf8("caf\xe9"), "caf\\xe9");                 // Latin-1 e-acute
  EXPECT_EQ(escape_invalid_utf8("caf\xc3\xa9"), "caf\xc3\xa9");          // UTF-8 e-acute
  EXPECT_EQ(escape_invalid_utf8("\xe2\x82\xac \xf0\x9f\x99\x82"), "\xe2\x82\xac \xf0\x9f\x99\x82");
  EXPECT_EQ(escape_invalid_utf8("\xc0\xaf"), "\\xc0\\xaf");              // overlong '/'
  EXPECT_EQ(escape_invalid_utf8("\xed\xa0\x80"), "\\xed\\xa0\\x80");     // a UTF-16 surrogate
  EXPECT_EQ(escape_invalid_utf8("\xe2\x82"), "\\xe2\\x82");              // cut sequence
  EXPECT_EQ(escape_invalid_utf8("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // above U+10FFFF
}

TEST(Utf8Escape, DumpJsonWritesNamesWithBadBytesInsteadOfFailing) {
  Json j = Json::object();
  j["joint"] = "caf\xe9";
  j["columns"] = Json::array({"ok", std::string("t\xff")});
  j["by_name"]["m\xf6tor"] = 1.5;
  EXPECT_THROW((void)j.dump(2), Json::type_error);  // what every --format json did (type_error.316)
  const std::string text = dump_json(j);
  const Json back = Json::parse(text);
  EXPECT_EQ(back["joint"], "caf\\xe9");
  EXPECT_EQ(back["columns"][1], "t\\xff");
  EXPECT_EQ(back["by_name"]["m\\xf6tor"], 1.5);
  const Json plain = {{"a", "caf\xc3\xa9"}};
  EXPECT_EQ(dump_json(plain), plain.dump(2));  // valid text: the same bytes as before
  EXPECT_EQ(xml_escape("<caf\xe9>"), "&lt;caf\\xe9&gt;");  // JUnit stays well-formed UTF-8
}

TEST(BaselineCells, NanIsRefusedInfiniteOnlyWhereItMeansSomething) {
  const std::string good = results_csv({test::sample_row("a")});
  const auto header_end = good.find('\n');
  const auto header = split(good.substr(0, header_end), ',');
  auto with_cell = [&](const std::string& column, const std::string& value) {
    std::vector<std::string> cells = split(good.substr(header_end + 1, good.size() - header_end - 2), ',');
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == column) cells[i] = value;
    std::string row;
    for (const auto& c : cells) row += (row.empty() ? "" : ",") + c;
    return good.substr(0, header_end + 1) + row + "\n";
  };
  EXPECT_EQ(error_of([&] { parse_results_csv(with_cell("J", "nan"), "base.csv"); }),
            "base.csv:2: column 'J': \"nan\" is not a finite number (a value not computed is an empty cell)");
  EXPECT_NE(error_of([&] { parse_results_csv(with_cell("Kt", "inf"), "base.csv"); }), "");
  EXPECT_NE(error_of([&] { parse_results_csv(with_cell("fit_position_pct", "-inf"), "base.csv"); }), "");
  EXPECT_TRUE(std::isinf(parse_results_csv(with_cell("max_rel_error", "inf"), "base.csv")[0].max_rel_error));
  EXPECT_TRUE(std::isnan(parse_results_csv(with_cell("J", ""), "base.csv")[0].J));  // empty: not computed
}

TEST(Measurements, OneRecordGivenTwiceIsRefusedByAnyName) {
  const std::string d = temp_dir();
  const std::string a = d + "/a.csv";
  std::ofstream(a) << "time_s,voltage_V,position_rad\n0,0,0\n0.01,1,0\n0.02,1,0.001\n";
  fs::create_symlink(a, d + "/link.csv");
  for (const std::string& second : {a, d + "/./a.csv", d + "/link.csv"}) {
    const std::string e = error_of([&] { read_measurements({a, second}, DataMapping{}); });
    EXPECT_EQ(e.rfind(second + ": the same file as '" + a + "', given twice", 0), 0u) << e;
  }
  const std::string b = d + "/b.csv";
  fs::copy_file(a, b);  // equal content, another file: two records
  EXPECT_EQ(read_measurements({a, b}, DataMapping{}).time.size(), 2u);
}

TEST(DhTable, TwoJointsOfOneNameAreRefused) {
  const std::string row = "{joint: j, link: LINK, mass_kg: 1, inertia_kg_m2: [0.01, 0.01, 0.01]}";
  auto config = [&](const std::string& l1, const std::string& l2) {
    std::string a = row, b = row;
    a.replace(a.find("LINK"), 4, l1);
    b.replace(b.find("LINK"), 4, l2);
    return write_temp("dh.yaml", "arm:\n  dh:\n    links:\n      - " + a + "\n      - " + b +
                                     "\n  joints:\n    j: {resistance_ohm: 1, inductance_H: 0.001, "
                                     "torque_constant_Nm_per_A: 0.1, back_emf_V_s_per_rad: 0.1}\n");
  };
  const std::string e = error_of([&] { load_arm_config(config("a", "b")); });
  EXPECT_NE(e.find("DH row 2 has the name 'j' of row 1; each joint and link needs its own name"), std::string::npos) << e;
}

TEST(SuiteFolder, EveryCsvEntryIsADatasetEvenWhenItCannotBeRead) {
  const std::string d = temp_dir();
  std::ofstream(d + "/a.csv") << "time_s,voltage_V,position_rad\n0,0,0\n";
  fs::create_directory(d + "/folder.csv");
  fs::create_symlink(d + "/gone.csv", d + "/dangling.csv");
  const Suite s = load_suite(d);
  ASSERT_EQ(s.datasets.size(), 3u);  // reading the two bad ones fails later: an error row each
  EXPECT_EQ(s.datasets[0].id, "a");
  EXPECT_EQ(s.datasets[1].id, "dangling");
  EXPECT_EQ(s.datasets[2].id, "folder");
}

TEST(PlotBounded, AGnuplotThatNeverExitsIsKilledAtTheLimitAndLeavesNothing) {
  const std::string tmp = temp_dir();
  ScopedEnv t("TMPDIR", tmp);
  const std::string out_dir = temp_dir();
  const std::string pidfile = temp_dir() + "/child.pid";
  // It starts a helper in its own group (as gnuplot starts gnuplot_qt) and both sleep.
  const std::string prog = write_temp("hang-gnuplot", "#!/bin/sh\nsleep 300 &\necho $! > '" + pidfile + "'\nwait\n");
  ::chmod(prog.c_str(), 0755);
  ScopedEnv g("JOINTDYN_GNUPLOT", prog);
  ScopedEnv limit("JOINTDYN_GNUPLOT_TIMEOUT", "0.3");
  OutputSet out;
  std::string error;
  EXPECT_FALSE(draw_plot({"plot x", {{"d.dat", "1 2\n"}}}, out_dir + "/p.svg", &out, &error));
  EXPECT_NE(error.find("did not finish drawing " + out_dir + "/p.svg within 0.3 s, so it was stopped "
                       "(JOINTDYN_GNUPLOT_TIMEOUT=SECONDS sets the limit)"),
            std::string::npos)
      << error;
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(fs::is_empty(tmp)) << "the private plot folder is removed";
  EXPECT_TRUE(fs::is_empty(out_dir));
  // The helper died with the group (gone, or a zombie waiting for a reaper: state Z).
  const std::string helper = "/proc/" + trim(test::slurp(pidfile)) + "/stat";
  auto alive = [&] {
    const std::string st = test::slurp(helper);
    const auto paren = st.rfind(')');
    return paren != std::string::npos && paren + 2 < st.size() && st[paren + 2] != 'Z';
  };
  for (int i = 0; i < 100 && alive(); ++i) ::usleep(10'000);  // SIGKILL is delivered asynchronously
  EXPECT_FALSE(alive()) << "the helper died with the group";
  EXPECT_DOUBLE_EQ(gnuplot_timeout_s(), 0.3);
  ScopedEnv bad("JOINTDYN_GNUPLOT_TIMEOUT", "nan");
  EXPECT_DOUBLE_EQ(gnuplot_timeout_s(), 30.0);
}

TEST(SignalCleanup, SigtermRemovesStagedOutputsAndThePlotFolder) {
  const std::string d = temp_dir();
  const std::string tmp = temp_dir();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the run being interrupted: an output staged, a plot folder with a file in it
    ::setenv("TMPDIR", tmp.c_str(), 1);
    OutputSet out;
    out.stage(d + "/result.yaml", "a: 1\n");
    TempDir dir("jointdyn-plot");
    std::ofstream(dir.track("plot.gp")) << "plot x\n";
    ::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the signal still ends the run";
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(fs::is_empty(d)) << "no result.yaml.tmpXXXXXX left";
  EXPECT_TRUE(fs::is_empty(tmp)) << "no jointdyn-plot-XXXXXX left";
}

TEST(OutputSetLock, AnOutputBeingWrittenByAnotherRunIsBusyAndNothingIsLeft) {
  const std::string d = temp_dir();
  const std::string p = d + "/FIT.yaml";
  const int fd = ::open((p + ".lock").c_str(), O_RDWR | O_CREAT, 0644);  // another run's lock
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  {
    OutputSet out;
    EXPECT_EQ(error_of([&] { out.stage(p, "a: 1\n"); }),
              p + ": is being written by another jointdyn run (it holds " + p +
                  ".lock); wait for it to finish or choose another output file");
    EXPECT_TRUE(out.empty());
  }
  ::close(fd);
  ::unlink((p + ".lock").c_str());
  EXPECT_TRUE(fs::is_empty(d)) << "no temporary left";
  {
    OutputSet out;
    out.stage(p, "a: 1\n");
    EXPECT_TRUE(fs::exists(p + ".lock")) << "held from stage() to commit()";
    write_file_atomic(p + ".other", "x\n");  // a nested write by the same run is not busy
    out.commit();
  }
  EXPECT_EQ(test::slurp(p), "a: 1\n");
  EXPECT_FALSE(fs::exists(p + ".lock"));
}

TEST(UrdfPhysics, AMassFarOutsideAnyArmIsRefusedNotPrintedAsDash) {
  const std::string d = temp_dir();
  std::ofstream(d + "/r.urdf") << "<robot name='r'><link name='base'/><link name='l1'><inertial><mass value='1e308'/>"
                                  "<inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link>"
                                  "<joint name='j1' type='continuous'><parent link='base'/><child link='l1'/>"
                                  "<axis xyz='0 0 1'/></joint></robot>\n";
  const std::string cfg = d + "/arm.yaml";
  std::ofstream(cfg) << "arm:\n  urdf: r.urdf\n  base_link: base\n  tip_link: l1\n  joints:\n    j1: "
                        "{resistance_ohm: 1, inductance_H: 0.001, torque_constant_Nm_per_A: 0.1, "
                        "back_emf_V_s_per_rad: 0.1}\n";
  const std::string e = error_of([&] { load_arm_config(cfg); });
  EXPECT_NE(e.find("mass 1e+308 kg"), std::string::npos) << e;
  EXPECT_NE(e.find("is far outside any arm (limits 1e6 kg, 1e3 m, 1e6 kg m^2)"), std::string::npos) << e;
}

}  // namespace
}  // namespace jointdyn::io
