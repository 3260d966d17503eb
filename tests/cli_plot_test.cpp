// tests/cli_plot_test.cpp: every command's outputs are committed together or not at all, and
// --plot goes through the one gnuplot runner (issue 10 item 5). With gnuplot failing
// (JOINTDYN_GNUPLOT=false) or missing (PATH without it), `--out F --plot F.svg` exits 1 and writes
// neither; an unwritable path exits 2 and writes nothing; a good run writes every file. gnuplot
// works in a private folder under $TMPDIR that is gone afterwards.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_util.hpp"
#include "plot_util.hpp"

namespace jointdyn::test {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFit = "fit --data datasets/paper_joint1_step.csv --quiet";

bool exists(const std::string& p) { return fs::exists(p); }
bool empty_dir(const std::string& d) { return fs::is_empty(d); }

//! Runs with gnuplot replaced by `program` (JOINTDYN_GNUPLOT) and TMPDIR = tmpdir (if given).
RunResult run_with_gnuplot(const std::string& program, const std::string& args, const std::string& tmpdir = "") {
  ScopedEnv gp("JOINTDYN_GNUPLOT", program);
  std::optional<ScopedEnv> tmp;
  if (!tmpdir.empty()) tmp.emplace("TMPDIR", tmpdir);
  return run_jointdyn(args);
}

// ---- a failed plot: exit 1, no output file at all --------------------------------------------

TEST(CliPlot, FitWithAFailingGnuplotExits1AndWritesNoFile) {
  const std::string d = temp_dir(), t = temp_dir();
  const auto r = run_with_gnuplot("false", std::string(kFit) + " --out " + d + "/F.yaml --report " + d +
                                               "/R.txt --plot " + d + "/F.svg",
                                  t);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("failed drawing " + d + "/F.svg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no output file written"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("fit"), std::string::npos) << "the report is still printed on stdout";
  EXPECT_FALSE(exists(d + "/F.yaml"));
  EXPECT_FALSE(exists(d + "/F.svg"));
  EXPECT_FALSE(exists(d + "/R.txt"));
  EXPECT_TRUE(empty_dir(d)) << "a temporary file was left behind";
  EXPECT_TRUE(empty_dir(t)) << "gnuplot's private folder was left behind";
}

TEST(CliPlot, FitWithoutGnuplotOnPathExits1AndWritesNoFile) {
  const std::string d = temp_dir();
  ScopedEnv path("PATH", temp_dir());  // an empty folder
  const auto r = run_with_gnuplot("", std::string(kFit) + " --out " + d + "/F.yaml --plot " + d + "/F.svg");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("gnuplot is not installed"), std::string::npos) << r.err;
  EXPECT_TRUE(empty_dir(d));
}

TEST(CliPlot, BodeWithAFailingGnuplotExits1AndWritesNoFile) {
  const std::string d = temp_dir(), t = temp_dir();
  const auto r = run_with_gnuplot(
      "false", "bode configs/paper_joint1.yaml --out " + d + "/bode.csv --plot " + d + "/bode.svg", t);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
  EXPECT_TRUE(empty_dir(d)) << "bode.csv, bode.svg or bode.svg.data.csv left behind";
  EXPECT_TRUE(empty_dir(t));
}

TEST(CliPlot, DesignWithAFailingGnuplotExits1AndWritesNoFile) {
  const std::string d = temp_dir(), t = temp_dir();
  const auto r = run_with_gnuplot(
      "false", "design configs/paper_joint1.yaml --out " + d + "/D.yaml --plot " + d + "/map.svg", t);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no output file written"), std::string::npos) << r.err;
  EXPECT_TRUE(empty_dir(d));
  EXPECT_TRUE(empty_dir(t));
}

TEST(CliPlot, ValidateWithAFailingGnuplotExits1AndWritesNoFile) {
  const std::string d = temp_dir();
  const auto r = run_with_gnuplot("false", "validate configs/paper_joint1.yaml --data datasets/paper_joint1_step.csv "
                                           "--out " + d + "/V.txt --plot " + d + "/V.svg");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no output file written"), std::string::npos) << r.err;
  EXPECT_TRUE(empty_dir(d));
}

// A current-driven joint (IDIM-LS path): i = (J q'' + B q') / Kt for q = 0.8 sin(2 pi 0.5 t).
TEST(CliPlot, MechanicalFitWithAFailingGnuplotExits1AndWritesNoFile) {
  const std::string in = temp_dir(), d = temp_dir();
  std::ofstream(in + "/exp.yaml") << "experiment:\n  name: synthetic\n  input: current\n  drive_gain: 0.5\n"
                                     "  columns:\n    time: time_s\n    position: angle_rad\n    input: current_A\n"
                                     "  friction:\n    coulomb: false\n    offset: false\n";
  std::ostringstream csv;
  csv.precision(12);
  csv << "time_s,angle_rad,current_A\n";
  const double w = 2 * 3.14159265358979 * 0.5;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * 1e-3;
    csv << t << "," << 0.8 * std::sin(w * t) << ","
        << (0.02 * -0.8 * w * w * std::sin(w * t) + 0.15 * 0.8 * w * std::cos(w * t)) / 0.5 << "\n";
  }
  std::ofstream(in + "/rec.csv") << csv.str();
  const std::string args = "fit " + in + "/exp.yaml --data " + in + "/rec.csv --out " + d + "/F.yaml --plot " + d + "/F.svg";
  const FakeGnuplot fake = make_fake_gnuplot();
  const auto good = run_with_gnuplot(fake.program, args);
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_TRUE(exists(d + "/F.yaml"));
  EXPECT_TRUE(exists(d + "/F.svg"));
  fs::remove(d + "/F.yaml");
  fs::remove(d + "/F.svg");
  const auto r = run_with_gnuplot("false", args);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no output file written"), std::string::npos) << r.err;
  EXPECT_TRUE(empty_dir(d));
}

// ---- bad input: exit 2, no output file at all ------------------------------------------------

TEST(CliPlot, AnUnwritableReportExits2AndLeavesNoFitYaml) {
  const std::string d = temp_dir();
  const auto r = run_jointdyn(std::string(kFit) + " --out " + d + "/F.yaml --report " + d + "/missing/R.txt");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(d + "/missing/R.txt"), std::string::npos) << r.err;
  EXPECT_TRUE(empty_dir(d)) << "FIT.yaml was left behind";
}

TEST(CliPlot, AnUnwritablePlotPathExits2AndLeavesNoFitYaml) {
  const FakeGnuplot fake = make_fake_gnuplot();
  const std::string d = temp_dir();
  const auto r = run_with_gnuplot(fake.program, std::string(kFit) + " --out " + d + "/F.yaml --plot " + d +
                                                    "/missing/F.svg");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(empty_dir(d));
}

TEST(CliPlot, SimulateWritesTheCsvAndTheTruthTogetherOrNeither) {
  const std::string d = temp_dir();
  const std::string sim = "simulate configs/paper_joint1.yaml --input step --duration 0.05 --out " + d + "/s.csv";
  const auto bad = run_jointdyn(sim + " --truth " + d + "/missing/s.truth.yaml");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_TRUE(empty_dir(d)) << "the CSV was written without its truth file";
  const auto good = run_jointdyn(sim);
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_TRUE(exists(d + "/s.csv"));
  EXPECT_TRUE(exists(d + "/s.truth.yaml"));
}

// ---- a good run writes every file; gnuplot's folder is private and gone ----------------------

TEST(CliPlot, FitWritesEveryFileAndGnuplotRanInAPrivateFolderUnderTmpdir) {
  const FakeGnuplot fake = make_fake_gnuplot();
  const std::string d = temp_dir(), t = temp_dir();
  const auto r = run_with_gnuplot(fake.program, std::string(kFit) + " --out " + d + "/F.yaml --report " + d +
                                                    "/R.txt --plot " + d + "/F.svg",
                                  t);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(exists(d + "/F.yaml"));
  EXPECT_TRUE(exists(d + "/R.txt"));
  EXPECT_NE(slurp(d + "/F.svg").find(">fake</svg>"), std::string::npos);
  const std::string cwd = fake.recorded("cwd");
  EXPECT_EQ(fs::path(cwd).parent_path(), fs::path(t)) << "not under $TMPDIR: " << cwd;
  EXPECT_EQ(fs::path(cwd).filename().string().rfind("jointdyn-plot-", 0), 0u) << cwd;
  EXPECT_EQ(fake.recorded("mode"), "700");
  EXPECT_NE(fake.recorded("files").find(".dat"), std::string::npos) << "the data files sit beside the script";
  EXPECT_EQ(fake.recorded("script").find("/tmp/"), std::string::npos) << "the script names a fixed path";
  EXPECT_FALSE(exists(cwd));
  EXPECT_TRUE(empty_dir(t));
  size_t n = 0;
  for (auto it = fs::directory_iterator(d); it != fs::directory_iterator(); ++it) ++n;
  EXPECT_EQ(n, 3u) << "only F.yaml, R.txt and F.svg";
}

TEST(CliPlot, BodeAndDesignWriteEveryFileWithRealGnuplot) {
  if (!gnuplot_installed()) GTEST_SKIP() << "gnuplot is not installed";
  const std::string d = temp_dir(), t = temp_dir();
  ScopedEnv tmp("TMPDIR", t);
  const auto b = run_jointdyn("bode configs/paper_joint1.yaml --out " + d + "/bode.csv --plot " + d + "/bode.svg");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(slurp(d + "/bode.csv").find("w_rad_s"), std::string::npos);
  EXPECT_NE(slurp(d + "/bode.svg").find("<svg"), std::string::npos);
  EXPECT_NE(b.out.find("wrote " + d + "/bode.svg"), std::string::npos) << b.out;
  const auto g = run_jointdyn("design configs/paper_joint1.yaml --out " + d + "/D.yaml --plot " + d + "/map.svg");
  ASSERT_EQ(g.exit_code, 0) << g.err;
  EXPECT_TRUE(exists(d + "/D.yaml"));
  EXPECT_NE(slurp(d + "/map.svg").find("optimum"), std::string::npos);
  size_t n = 0;
  for (auto it = fs::directory_iterator(d); it != fs::directory_iterator(); ++it) ++n;
  EXPECT_EQ(n, 4u) << "bode.csv, bode.svg, D.yaml, map.svg and nothing else";
  EXPECT_TRUE(empty_dir(t));
}

TEST(CliPlot, HelpSaysWhatAFailedPlotDoes) {
  for (const char* cmd : {"fit", "bode", "design", "validate"}) {
    const auto r = run_jointdyn(std::string(cmd) + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("JOINTDYN_GNUPLOT"), std::string::npos) << cmd;
    EXPECT_NE(r.out.find("exit 1"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace jointdyn::test
