// tests/pipeline_plot_figures_test.cpp: the --plot figures built as data (pipeline/figures.hpp)
// and drawn by the one gnuplot renderer (io/render/gnuplot_chart.hpp): the arm's workspace inertia maps
// and the Bode charts in Hz (`jointdyn bode --units Hz --plot`).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <variant>

#include "analysis/margins.hpp"
#include "io/config/arm_config.hpp"
#include "io/render/gnuplot_chart.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"
#include "model/arm_dynamics.hpp"
#include "pipeline/figures.hpp"

namespace jointdyn::pipeline {
namespace {

// The paper's 3-joint arm (base yaw, shoulder, elbow): M_11 changes with the shoulder and the
// elbow (a heat map), M_22 with the elbow (a curve), M_33 with nothing (no panel).
TEST(PlotFigures, WorkspaceMapsAreTheLinkInertiaOnLinearJointAxes) {
  const io::ArmConfig cfg = io::load_arm_config("configs/paper_arm_dh.yaml");
  const Figure f = workspace_inertia_figure(cfg, 5);
  EXPECT_NE(f.title.find("Link inertia over the workspace"), std::string::npos) << f.title;
  ASSERT_EQ(f.panels.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<io::HeatMap>(f.panels[0]));
  ASSERT_TRUE(std::holds_alternative<io::LineChart>(f.panels[1]));
  const auto& h = std::get<io::HeatMap>(f.panels[0]);
  const auto& c = std::get<io::LineChart>(f.panels[1]);
  EXPECT_EQ(h.title, "M_11 (base) [kg m^2]");
  EXPECT_EQ(h.x.label, "q elbow");
  EXPECT_EQ(h.y.label, "q shoulder");
  EXPECT_FALSE(h.x.log || h.y.log);
  ASSERT_EQ(h.xs.size(), 5u);
  ASSERT_EQ(h.ys.size(), 5u);
  ASSERT_EQ(h.values.size(), 25u);
  EXPECT_NEAR(h.ys.front(), -1.5708, 1e-9) << "the shoulder's range";
  // Row r is the shoulder at ys[r], column k the elbow at xs[k], the base at 0: M_11 of the arm there.
  const model::ArmDynamics dyn(cfg.arm);
  Eigen::MatrixXd M;
  for (const auto& [r, k] : {std::pair<size_t, size_t>{0, 0}, {1, 3}, {4, 2}}) {
    dyn.mass_matrix(Eigen::Vector3d(0.0, h.ys[r], h.xs[k]), M);
    EXPECT_NEAR(h.values[r * 5 + k], M(0, 0), 1e-12) << "row " << r << " column " << k;
  }
  EXPECT_GT(h.values[2 * 5 + 2] / h.values[0], 1.5) << "M_11 is largest with the shoulder level";
  EXPECT_EQ(c.title, "M_22 (shoulder) [kg m^2]");
  ASSERT_EQ(c.series.size(), 1u);
  ASSERT_EQ(c.series[0].x.size(), 5u);
  dyn.mass_matrix(Eigen::Vector3d(0.0, 0.0, c.series[0].x[1]), M);
  EXPECT_NEAR(c.series[0].y[1], M(1, 1), 1e-12);

  // Drawn by gnuplot_chart: the map in q itself (no log10), no "infeasible" note, no boundary.
  const io::PlotJob job = io::gnuplot_job(f.panels, f.title);
  ASSERT_EQ(job.data.size(), 2u);
  const std::string& s = job.script;
  EXPECT_NE(s.find("set title 'M_11 (base) [kg m^2]'\n"), std::string::npos) << s;
  EXPECT_NE(s.find("set xlabel 'q elbow [rad]'"), std::string::npos) << s;
  EXPECT_NE(s.find("set ylabel 'q shoulder [rad]'"), std::string::npos) << s;
  EXPECT_NE(s.find("set ylabel 'M_22 [kg m^2]'"), std::string::npos) << s;
  EXPECT_NE(s.find("'panel0.dat' index 0 using 1:2:3 with image notitle\n"), std::string::npos) << s;
  EXPECT_EQ(s.find("log10"), std::string::npos) << s;
  EXPECT_EQ(s.find("\nset logscale"), std::string::npos) << s;
  EXPECT_EQ(s.find("feasible boundary"), std::string::npos) << s;
  EXPECT_NE(s.find("'panel1.dat' index 0 using 1:2 with lines lw 2"), std::string::npos) << s;
  std::istringstream d(job.data[0].second);
  double x = 0, y = 0, v = 0;
  d >> x >> y >> v;
  EXPECT_NEAR(x, h.xs[0], 1e-9);
  EXPECT_NEAR(y, h.ys[0], 1e-9);
  EXPECT_NEAR(v, h.values[0], 1e-9 * h.values[0]);
}

// G(s) = 1/(s (s+1) (s+2)): the phase crosses -180 deg at w = sqrt(2) rad/s with |G| = 1/6, GM =
// 20 log10 6 dB. With --units Hz every frequency (axis, rules, marks, labels) is w / (2 pi).
TEST(PlotFigures, BodeChartsInHertzScaleEveryFrequency) {
  model::TransferFunction g;
  g.num = {1.0};
  g.den = {1.0, 3.0, 2.0, 0.0};
  const analysis::Margins m = analysis::stability_margins(g);
  ASSERT_NEAR(m.wg_rad_s, std::sqrt(2.0), 1e-6);
  const auto bode = analysis::frequency_response(g, {0.1, 1.0, 10.0});
  const double k = 1.0 / (2.0 * M_PI);
  const auto charts = bode_charts("G", g, m, bode, units::DisplayUnits::parse("Hz"));
  ASSERT_EQ(charts.size(), 2u);
  const io::LineChart& mag = charts[0];
  EXPECT_EQ(mag.x.unit, "Hz");
  EXPECT_TRUE(mag.x.log);
  ASSERT_EQ(mag.series.size(), 1u);
  EXPECT_NEAR(mag.series[0].x[1], k, 1e-15);
  EXPECT_NEAR(mag.series[0].y[1], bode[1].magnitude_dB, 1e-12);
  ASSERT_FALSE(mag.segments.empty());
  EXPECT_NEAR(mag.segments[0].x0, k * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(mag.segments[0].y0, -20.0 * std::log10(6.0), 1e-6);
  bool wg_rule = false;
  for (const auto& r : mag.rules)
    if (r.vertical && r.label == "wg = " + io::format_number(k * m.wg_rad_s, 4) + " Hz")
      wg_rule = std::abs(r.value - k * std::sqrt(2.0)) < 1e-6;
  EXPECT_TRUE(wg_rule) << "a rule at wg in Hz, labelled in Hz";
  // The default stays rad/s (the report's charts).
  EXPECT_EQ(bode_charts("G", g, m, bode)[0].x.unit, "rad/s");
  EXPECT_DOUBLE_EQ(bode_charts("G", g, m, bode)[0].segments[0].x0, m.wg_rad_s);

  const io::PlotJob job = io::gnuplot_job({charts[0], charts[1]}, "Bode: G(s)");
  EXPECT_NE(job.script.find("set xlabel 'frequency [Hz]'"), std::string::npos) << job.script;
  EXPECT_NE(job.script.find("set logscale x"), std::string::npos);
  EXPECT_NE(job.script.find("title '|G(jw)|'"), std::string::npos);
  EXPECT_NE(job.script.find("title 'arg G(jw)'"), std::string::npos);
  EXPECT_EQ(job.data[0].second.substr(0, job.data[0].second.find('\n')),
            io::format_double(k * 0.1) + " " + io::format_double(bode[0].magnitude_dB));
}

}  // namespace
}  // namespace jointdyn::pipeline
