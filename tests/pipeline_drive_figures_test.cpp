// tests/pipeline_drive_figures_test.cpp: the speed-torque figure's data (issue 22 item 6,
// pipeline::drive_task_charts): the current limits as torque lines n Kt i, the supply lines
// V = R i + Ke w_m, the rotor speed limit, the operating points and their rms point, against the
// closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/figures.hpp"

namespace jointdyn::pipeline {
namespace {

DriveTaskData re40(double n) {
  DriveTaskData d;
  d.name = "joint2";
  d.gear_ratio = n;
  d.R_ohm = 1.16;
  d.Kt_Nm_per_A = 0.0603;
  d.Ke_V_s_per_rad = 0.0603;
  d.limits.supply_voltage_V = 48.0;
  d.limits.peak_current_A = 10.0;
  d.limits.continuous_current_A = 3.0;
  d.limits.max_motor_speed_rad_s = 1256.6;
  d.t_s = {0.0, 1.0, 2.0};
  d.current_A = {1.0, 2.0, -3.0};
  d.motor_speed_rad_s = {100.0, 200.0, 300.0};
  return d;
}

TEST(DriveFigures, SpeedTorqueLimitLinesMatchTheClosedForms) {
  const double n = 150.0, nKt = n * 0.0603;
  const auto charts = drive_task_charts(re40(n));
  ASSERT_EQ(charts.size(), 2u);
  const io::LineChart& p = charts[0];
  EXPECT_EQ(p.id, "speed-torque-joint2");
  // Vertical rules at +-n Kt i_cont and +-n Kt i_peak; horizontal at +-w_max.
  std::vector<double> torque, speed;
  for (const auto& r : p.rules) (r.vertical ? torque : speed).push_back(r.value);
  ASSERT_EQ(torque.size(), 4u);
  EXPECT_NEAR(torque[0], nKt * 3.0, 1e-12);
  EXPECT_NEAR(torque[1], -nKt * 3.0, 1e-12);
  EXPECT_NEAR(torque[2], nKt * 10.0, 1e-12);
  EXPECT_NEAR(torque[3], -nKt * 10.0, 1e-12);
  ASSERT_EQ(speed.size(), 2u);
  EXPECT_EQ(speed[0], 1256.6);
  EXPECT_EQ(speed[1], -1256.6);
  // Supply lines: every point satisfies +-48 = R T / (n Kt) + Ke w.
  int supply = 0;
  for (const auto& s : p.series) {
    if (s.label.rfind("supply", 0) != 0) continue;
    const double V = supply++ == 0 ? 48.0 : -48.0;
    ASSERT_EQ(s.x.size(), 2u);
    for (size_t k = 0; k < 2; ++k) EXPECT_NEAR(1.16 * s.x[k] / nKt + 0.0603 * s.y[k], V, 1e-9) << s.label;
    EXPECT_NEAR(s.x[1], 1.2 * nKt * 10.0, 1e-9);  // over 1.2 x the peak torque line
  }
  EXPECT_EQ(supply, 2);
  // The task's operating points (n Kt i, w_m), and the rms point (trapezoid over [0, 2]).
  const io::ChartSeries& task = p.series.back();
  EXPECT_EQ(task.label, "task (simulated)");
  ASSERT_EQ(task.x.size(), 3u);
  EXPECT_NEAR(task.x[2], -3.0 * nKt, 1e-12);
  EXPECT_EQ(task.y[1], 200.0);
  ASSERT_EQ(p.points.size(), 1u);
  EXPECT_NEAR(p.points[0].x, nKt * std::sqrt((0.5 * (1 + 4) + 0.5 * (4 + 9)) / 2.0), 1e-12);
  EXPECT_NEAR(p.points[0].y, std::sqrt((0.5 * (1e4 + 4e4) + 0.5 * (4e4 + 9e4)) / 2.0), 1e-9);
  // The current chart: i(t) and the limits as rules at +-3 A and +-10 A.
  const io::LineChart& c = charts[1];
  EXPECT_EQ(c.id, "task-current-joint2");
  ASSERT_EQ(c.rules.size(), 4u);
  EXPECT_EQ(c.rules[0].value, 3.0);
  EXPECT_EQ(c.rules[3].value, -10.0);
  EXPECT_EQ(c.series[0].y, (std::vector<double>{1.0, 2.0, -3.0}));
}

TEST(DriveFigures, ShownUnitsScaleSpeedsAndARatingNotGivenDrawsNothing) {
  DriveTaskData d = re40(100.0);
  d.limits.peak_current_A = model::DriveLimits::kNotGiven;
  d.limits.max_motor_speed_rad_s = model::DriveLimits::kNotGiven;
  const auto charts = drive_task_charts(d, units::DisplayUnits::parse("rpm"));
  const io::LineChart& p = charts[0];
  EXPECT_EQ(p.rules.size(), 2u);  // the continuous current only
  const double rpm = 60.0 / (2.0 * M_PI);
  EXPECT_NEAR(p.series.back().y[0], 100.0 * rpm, 1e-9);
  const io::ChartSeries& plus = p.series[0];
  EXPECT_NEAR(1.16 * plus.x[0] / (100.0 * 0.0603) + 0.0603 * plus.y[0] / rpm, 48.0, 1e-9);
}

}  // namespace
}  // namespace jointdyn::pipeline
