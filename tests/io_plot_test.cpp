// tests/io_plot_test.cpp: the one gnuplot runner (issue 10 item 5). It works in a private
// temporary folder (mkdtemp under $TMPDIR, mode 0700, never a fixed name) that is gone afterwards,
// and reports a missing or failing gnuplot as an error with nothing staged.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>

#include "cli_util.hpp"
#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "io/render/plot.hpp"
#include "plot_util.hpp"

namespace jointdyn::io {
namespace {

namespace fs = std::filesystem;
using test::FakeGnuplot;
using test::ScopedEnv;
using test::slurp;
using test::temp_dir;

bool empty_dir(const std::string& d) { return fs::is_empty(d); }

PlotJob line_job() { return {"plot 'line.dat' using 1:2 with lines title 'line'", {{"line.dat", "0 0\n1 1\n2 4\n"}}}; }

TEST(IoPlot, TempDirIsPrivateUnderTmpdirAndRemovedWithItsFiles) {
  const std::string base = temp_dir();
  ScopedEnv tmp("TMPDIR", base);
  std::string path;
  {
    TempDir a("jointdyn-test"), b("jointdyn-test");
    path = a.path();
    EXPECT_NE(a.path(), b.path()) << "never a fixed name";
    EXPECT_EQ(fs::path(a.path()).parent_path(), fs::path(base));
    EXPECT_EQ(fs::path(a.path()).filename().string().rfind("jointdyn-test-", 0), 0u) << a.path();
    struct stat st {};
    ASSERT_EQ(::lstat(a.path().c_str(), &st), 0);
    EXPECT_TRUE(S_ISDIR(st.st_mode));
    EXPECT_EQ(st.st_mode & 0777, 0700u);
    std::ofstream(a.file("x.dat")) << "1 2\n";
    fs::create_symlink(base, a.file("link"));  // removal must not follow it
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(empty_dir(base));
}

TEST(IoPlot, TempDirFallsBackToTmpWithoutTmpdir) {
  ScopedEnv tmp("TMPDIR", "");
  TempDir d;
  EXPECT_EQ(d.path().rfind("/tmp/jointdyn-", 0), 0u) << d.path();
}

TEST(IoPlot, TempDirInAMissingFolderIsAnInputError) {
  ScopedEnv tmp("TMPDIR", temp_dir() + "/missing");
  EXPECT_THROW(TempDir d, InputError);
}

TEST(IoPlot, GnuplotRunsInAPrivateFolderThatIsGoneAfterwards) {
  const std::string base = temp_dir();
  ScopedEnv tmp("TMPDIR", base);
  const FakeGnuplot fake = test::make_fake_gnuplot();
  ScopedEnv gp("JOINTDYN_GNUPLOT", fake.program);
  const std::string d = temp_dir();
  OutputSet out;
  std::string err;
  ASSERT_TRUE(draw_plot(line_job(), d + "/p.svg", &out, &err)) << err;
  const std::string cwd = fake.recorded("cwd");
  EXPECT_EQ(fs::path(cwd).parent_path(), fs::path(base)) << cwd;
  EXPECT_EQ(fs::path(cwd).filename().string().rfind("jointdyn-plot-", 0), 0u) << cwd;
  EXPECT_EQ(fake.recorded("mode"), "700");
  EXPECT_NE(fake.recorded("files").find("line.dat"), std::string::npos) << fake.recorded("files");
  const std::string script = fake.recorded("script");
  EXPECT_EQ(script.rfind(std::string("set terminal ") + kSvgTerminal + "\nset output 'picture.svg'\n", 0), 0u) << script;
  EXPECT_NE(script.find("plot 'line.dat'"), std::string::npos);
  EXPECT_FALSE(fs::exists(cwd)) << "the private folder was left behind";
  EXPECT_TRUE(empty_dir(base));
  EXPECT_FALSE(fs::exists(d + "/p.svg")) << "staged, not yet committed";
  out.commit();
  EXPECT_NE(slurp(d + "/p.svg").find(">fake</svg>"), std::string::npos);
}

TEST(IoPlot, AFailingGnuplotIsAnErrorWithNothingStagedAndNoTempLeft) {
  const std::string base = temp_dir();
  ScopedEnv tmp("TMPDIR", base);
  ScopedEnv gp("JOINTDYN_GNUPLOT", "false");
  const std::string d = temp_dir();
  OutputSet out;
  std::string err;
  EXPECT_FALSE(draw_plot(line_job(), d + "/p.svg", &out, &err));
  EXPECT_NE(err.find("false failed drawing " + d + "/p.svg (exit 1)"), std::string::npos) << err;
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(empty_dir(base));
  EXPECT_TRUE(empty_dir(d));
}

TEST(IoPlot, AMissingGnuplotSaysHowToInstallIt) {
  ScopedEnv path("PATH", temp_dir());  // an empty folder: no gnuplot on PATH
  ScopedEnv gp("JOINTDYN_GNUPLOT", "");
  OutputSet out;
  std::string err;
  EXPECT_FALSE(draw_plot(line_job(), temp_dir() + "/p.svg", &out, &err));
  EXPECT_NE(err.find("gnuplot is not installed"), std::string::npos) << err;
  EXPECT_NE(err.find("apt-get install gnuplot-nox"), std::string::npos) << err;
  EXPECT_TRUE(out.empty());
}

TEST(IoPlot, AMissingOverrideIsNamed) {
  ScopedEnv gp("JOINTDYN_GNUPLOT", "/no/such/gnuplot");
  EXPECT_EQ(gnuplot_program(), "/no/such/gnuplot");
  OutputSet out;
  std::string err;
  EXPECT_FALSE(draw_plot(line_job(), temp_dir() + "/p.svg", &out, &err));
  EXPECT_NE(err.find("JOINTDYN_GNUPLOT=/no/such/gnuplot is not a program"), std::string::npos) << err;
}

TEST(IoPlot, AGnuplotThatDrawsNothingIsAnError) {
  ScopedEnv gp("JOINTDYN_GNUPLOT", "true");
  OutputSet out;
  std::string err;
  EXPECT_FALSE(draw_plot(line_job(), temp_dir() + "/p.svg", &out, &err));
  EXPECT_NE(err.find("drew nothing"), std::string::npos) << err;
  EXPECT_TRUE(out.empty());
}

TEST(IoPlot, AnUnwritableDestinationIsAnInputError) {
  const FakeGnuplot fake = test::make_fake_gnuplot();
  ScopedEnv gp("JOINTDYN_GNUPLOT", fake.program);
  OutputSet out;
  std::string err;
  EXPECT_THROW(draw_plot(line_job(), temp_dir() + "/missing/p.svg", &out, &err), InputError);
}

TEST(IoPlot, RealGnuplotDrawsAnSvgAndQuotesItsMessagesOnAScriptError) {
  if (!test::gnuplot_installed()) GTEST_SKIP() << "gnuplot is not installed";
  ScopedEnv gp("JOINTDYN_GNUPLOT", "");
  const std::string base = temp_dir();
  ScopedEnv tmp("TMPDIR", base);
  const std::string d = temp_dir();
  OutputSet out;
  std::string err;
  ASSERT_TRUE(draw_plot(line_job(), d + "/p.svg", &out, &err)) << err;
  out.commit();
  const std::string svg = slurp(d + "/p.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("line"), std::string::npos);

  OutputSet bad;
  EXPECT_FALSE(draw_plot({"plot 'no_such_file.dat' using 1:2", {}}, d + "/q.svg", &bad, &err));
  EXPECT_NE(err.find("gnuplot failed drawing " + d + "/q.svg"), std::string::npos) << err;
  EXPECT_NE(err.find("no_such_file.dat"), std::string::npos) << "gnuplot's own message is quoted: " << err;
  EXPECT_TRUE(bad.empty());
  EXPECT_TRUE(empty_dir(base));
}

}  // namespace
}  // namespace jointdyn::io
