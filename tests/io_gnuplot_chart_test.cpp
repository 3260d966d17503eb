// io/render/gnuplot_chart: the gnuplot renderer of the chart data the report's SVG writer draws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/render/gnuplot_chart.hpp"
#include "io/render/plot.hpp"

namespace jointdyn::io {
namespace {

TEST(GnuplotChart, QuotesAndDataBlocks) {
  EXPECT_EQ(gnuplot_quote("joint's map"), "'joint''s map'");
  EXPECT_EQ(gnuplot_quote("a\nb"), "'a b'");
  LineChart c;
  c.title = "the elbow's loop";
  c.x = {"frequency", "rad/s", true};
  c.y = {"magnitude", "dB"};
  c.series.push_back({"|G|", {1, 10, 100}, {20, std::nan(""), -20}, "#000000", 3.0, true});
  c.series.push_back({"", {1, 100}, {0, 0}, "#ff0000", 1.5, false});
  c.rules.push_back({true, 10.0, "wp", "#00ff00"});
  c.points.push_back({10, 0, "optimum", "#0000ff"});
  const PlotJob job = gnuplot_job({c}, "title");
  ASSERT_EQ(job.data.size(), 1u);
  EXPECT_EQ(job.data[0].first, "panel0.dat");
  // Series 0 (its NaN a blank line, breaking the line), series 1, the point: three index blocks.
  EXPECT_EQ(job.data[0].second, "1 20\n\n100 -20\n\n\n1 0\n100 0\n\n\n10 0\n\n\n");
  const std::string& s = job.script;
  EXPECT_NE(s.find("set title 'the elbow''s loop'"), std::string::npos) << s;
  EXPECT_NE(s.find("set logscale x"), std::string::npos);
  EXPECT_NE(s.find("set xlabel 'frequency [rad/s]'"), std::string::npos);
  EXPECT_NE(s.find("'panel0.dat' index 0 using 1:2 with lines lw 2 lc rgb '#000000' dt 2 title '|G|'"), std::string::npos) << s;
  EXPECT_NE(s.find("'panel0.dat' index 1 using 1:2 with lines lw 1 lc rgb '#ff0000' notitle"), std::string::npos) << s;
  EXPECT_NE(s.find("index 2 using 1:2 with points pt 7 ps 1.5 lc rgb '#0000ff' title 'optimum'"), std::string::npos) << s;
  EXPECT_NE(s.find("set arrow from 10, graph 0 to 10, graph 1 nohead"), std::string::npos) << s;
  EXPECT_NE(job.terminal.find("svg size 900,320"), std::string::npos) << job.terminal;
}

TEST(GnuplotChart, HeatMapInLog10WithTheExcludedCellsBlank) {
  HeatMap h;
  h.title = "map";
  h.x = {"B", "N m s/rad", true};
  h.y = {"n", "", true};
  h.value_label = "crossover [rad/s]";
  h.xs = {1e-3, 1e-1};
  h.ys = {1, 100};
  h.values = {1, 2, 3, 4};
  h.mask = {1, 0, 1, 1};
  h.has_marker = true;
  h.marker = {1e-1, 100, "optimum", "#d62728"};
  const PlotJob job = gnuplot_job({h, h}, "two", true);
  ASSERT_EQ(job.data.size(), 2u);
  EXPECT_EQ(job.data[1].first, "panel1.dat");
  EXPECT_EQ(job.data[0].second.substr(0, 28), "-3 0 1\n-1 0 NaN\n\n-3 2 3\n-1 2");
  EXPECT_NE(job.script.find("with image notitle"), std::string::npos);
  EXPECT_NE(job.script.find("title 'optimum'\n-1 2\ne"), std::string::npos) << job.script;
  EXPECT_NE(job.terminal.find("pngcairo size 900,840"), std::string::npos) << job.terminal;
}

// A *.txt destination is a text plot (gnuplot's dumb terminal): drawn by the real gnuplot, plain
// text of at most 100 columns, 26 lines per panel, with the titles and the axis labels in it.
TEST(GnuplotChart, TxtDestinationIsATextPlot) {
  LineChart c;
  c.title = "joint2 speed-torque";
  c.x = {"torque", "N m"};
  c.y = {"speed", "rad/s"};
  c.series.push_back({"task", {0, 1, 2, 3}, {0, 100, 150, 120}, "#000000", 1.5, false});
  PlotJob job = gnuplot_job({c, c}, "text plot");
  EXPECT_EQ(job.panels, 2);
  EXPECT_EQ(terminal_for(job, "a/b.txt"), "dumb size 100,52 noenhanced");
  EXPECT_EQ(terminal_for(job, "a/b.svg"), job.terminal);
  char tmpl[] = "/tmp/jointdyn_txtplot_XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  OutputSet out;
  std::string err;
  ASSERT_TRUE(draw_plot(job, dir + "/plot.txt", &out, &err)) << err;
  out.commit();
  std::ifstream f(dir + "/plot.txt");
  std::string line, all;
  int lines = 0;
  while (std::getline(f, line)) {
    ++lines;
    if (!line.empty() && line[0] == '\f') line.erase(0, 1);  // the form feed that starts a page
    EXPECT_LE(line.size(), 100u) << line;
    for (unsigned char ch : line) EXPECT_TRUE(ch == '\f' || (ch >= 32 && ch < 127)) << int(ch);
    all += line + "\n";
  }
  EXPECT_GE(lines, 52);
  EXPECT_NE(all.find("joint2 speed-torque"), std::string::npos) << all;
  EXPECT_NE(all.find("torque [N m]"), std::string::npos) << all;
  EXPECT_NE(all.find("speed [rad/s]"), std::string::npos) << all;  // the y label, over the panel
  EXPECT_EQ(text_plot_script("set key top left\nset ylabel 'a [b]'\nplot x\n"),
            "set key below\nset label 9 'a [b]' at graph 0, graph 1.13 left\nplot x\n");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace jointdyn::io
