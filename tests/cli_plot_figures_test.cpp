// tests/cli_plot_figures_test.cpp: `bode --plot`, `arm --simulate --plot` and `arm --workspace
// --plot` draw the figures of pipeline/figures.hpp through the one gnuplot renderer
// (io/render/gnuplot_chart): the script a fake gnuplot receives has their panels, titles, axes and series.
#include <gtest/gtest.h>

#include <string>

#include "cli_util.hpp"
#include "plot_util.hpp"

namespace jointdyn::test {
namespace {

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

std::string plot_script(const std::string& args) {
  const FakeGnuplot fake = make_fake_gnuplot();
  ScopedEnv gp("JOINTDYN_GNUPLOT", fake.program);
  const auto r = run_jointdyn(args + " --plot " + temp_dir() + "/p.svg");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return fake.recorded("script");
}

// One loop: its magnitude and phase panels on a log frequency axis, GM and PM marked (the
// report's Bode figure); --units Hz shows the frequencies in Hz.
TEST(CliPlotFigures, BodePlotIsTheReportsBodeFigure) {
  const std::string s = plot_script("bode configs/paper_joint1.yaml --set Kp=4 --format json");
  EXPECT_NE(s.find("set multiplot layout 2,1 title 'Bode: configs/paper_joint1.yaml'"), std::string::npos) << s;
  EXPECT_EQ(count(s, "\nplot "), 2u) << s;
  EXPECT_EQ(count(s, "set logscale x"), 2u);
  EXPECT_NE(s.find("set title 'Bode magnitude of joint "), std::string::npos) << s;
  EXPECT_NE(s.find("set title 'Bode phase of joint "), std::string::npos) << s;
  EXPECT_NE(s.find("set xlabel 'frequency [rad/s]'"), std::string::npos);
  EXPECT_NE(s.find("set ylabel 'magnitude [dB]'"), std::string::npos);
  EXPECT_NE(s.find("set ylabel 'phase [deg]'"), std::string::npos);
  EXPECT_NE(s.find("title '|G(jw)|'"), std::string::npos);
  EXPECT_NE(s.find("'PM = "), std::string::npos) << "the phase margin is marked: " << s;
  const std::string hz = plot_script("bode configs/paper_joint1.yaml --set Kp=4 --units Hz --format json");
  EXPECT_NE(hz.find("set xlabel 'frequency [Hz]'"), std::string::npos) << hz;
  EXPECT_NE(hz.find(" Hz' at "), std::string::npos) << "the crossover labels in Hz: " << hz;
}

TEST(CliPlotFigures, ArmStepPlotHasAPanelPerJointWithThreeSeries) {
  const std::string s = plot_script("arm configs/paper_arm_dh.yaml --simulate --step shoulder=0.3 --duration 0.1");
  EXPECT_NE(s.find("set multiplot layout 3,1 title 'jointdyn arm --simulate: coupled vs independent joints'"),
            std::string::npos) << s;
  for (const char* j : {"base", "shoulder", "elbow"})
    EXPECT_NE(s.find(std::string("set title '") + j + "'\n"), std::string::npos) << j;
  EXPECT_EQ(count(s, "title 'coupled'"), 3u) << s;
  EXPECT_EQ(count(s, "title 'independent'"), 3u);
  EXPECT_EQ(count(s, "title 'reference'"), 3u);
  EXPECT_EQ(count(s, "set ylabel 'position [rad]'"), 3u);
  EXPECT_EQ(count(s, "set xlabel 'time [s]'"), 3u);
}

TEST(CliPlotFigures, ArmWorkspacePlotMapsEachChangingLinkInertia) {
  const std::string s = plot_script("arm configs/paper_arm_dh.yaml --workspace --grid 9 --format json");
  EXPECT_NE(s.find("set multiplot layout 2,1 title 'Link inertia over the workspace: "), std::string::npos) << s;
  EXPECT_NE(s.find("set title 'M_11 (base) [kg m^2]'"), std::string::npos) << s;
  EXPECT_NE(s.find("with image notitle"), std::string::npos);
  EXPECT_NE(s.find("set title 'M_22 (shoulder) [kg m^2]'"), std::string::npos);
  EXPECT_EQ(s.find("M_33"), std::string::npos) << "the elbow's M_33 does not change: no panel";
  EXPECT_NE(s.find("set xlabel 'q elbow [rad]'"), std::string::npos);
  EXPECT_NE(s.find("set ylabel 'q shoulder [rad]'"), std::string::npos);
}

}  // namespace
}  // namespace jointdyn::test
