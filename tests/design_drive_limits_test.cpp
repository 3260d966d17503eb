// tests/design_drive_limits_test.cpp: the gear-ratio interval of a joint's drive
// (design/drive_limits.hpp) against the constraints solved by hand: one joint of constant inertia
// and constant gravity torque on a minimum-jerk move (rms current at the lower end, motor speed at
// the upper), a constant-speed task whose voltage binds at both ends, and a task no ratio can do.
#include <gtest/gtest.h>

#include <cmath>

#include "design/drive_limits.hpp"

namespace jointdyn::design {
namespace {

DriveMotor re40() {  // the maxon RE 40 class motor
  DriveMotor m;
  m.R_ohm = 1.16;
  m.L_H = 0.33e-3;
  m.Kt_Nm_per_A = m.Ke_V_s_per_rad = 0.0603;
  m.Jm_kg_m2 = 1.42e-5;
  return m;
}

// A link of inertia Jl under a constant gravity torque g, on q = D (10 s^3 - 15 s^4 + 6 s^5).
JointTask quintic_task(double Jl, double g, double D, double T, int samples) {
  JointTask t;
  for (int k = 0; k < samples; ++k) {
    const double time = T * k / (samples - 1), s = time / T;
    const double qd = D / T * 30.0 * s * s * (1 - 2 * s + s * s), qdd = D / (T * T) * 60.0 * s * (1 - 3 * s + 2 * s * s);
    t.t_s.push_back(time);
    t.qd_rad_s.push_back(qd);
    t.qdd_rad_s2.push_back(qdd);
    t.tau_Nm.push_back(Jl * qdd + g);
  }
  t.holding_torque_Nm = g;
  return t;
}

// Smaller root of a x^2 + b x + c = 0 and the larger.
std::pair<double, double> roots(double a, double b, double c) {
  const double d = std::sqrt(b * b - 4 * a * c);
  return {(-b - d) / (2 * a), (-b + d) / (2 * a)};
}

TEST(GearInterval, ConstantInertiaAndGravityMatchTheHandSolution) {
  const double Jl = 1.0, g = 20.0, D = 1.0, T = 1.0;
  const DriveMotor m = re40();
  model::DriveLimits lim;
  lim.peak_current_A = 10.0;
  lim.continuous_current_A = 3.0;
  lim.max_motor_speed_rad_s = 1256.6;  // no supply: voltage unchecked
  const JointTask task = quintic_task(Jl, g, D, T, 20001);
  const GearInterval gi = gear_interval(m, lim, task);
  ASSERT_TRUE(gi.feasible) << gi.message;
  // By hand, with i Kt = (Jl / n + n Jm) q'' + g / n:
  //  rms: mean q'' = 0 and Q = mean q''^2 = 120/7 D^2/T^4, so Kt^2 Ic^2 >= (Jl/n + n Jm)^2 Q + g^2/n^2,
  //       a quadratic in x = n^2: Jm^2 Q x^2 + (2 Jm Jl Q - Kt^2 Ic^2) x + Jl^2 Q + g^2 <= 0;
  //  peak: (Jl/n + n Jm) A + g/n <= Kt Ip with A = 10/sqrt(3) D/T^2, i.e. Jm A n^2 - Kt Ip n + Jl A + g <= 0;
  //  speed: n 1.875 D/T <= w_max; holding: g / (n Kt) <= Ic.
  const double Q = 120.0 / 7.0 * D * D / std::pow(T, 4), A = 10.0 / std::sqrt(3.0) * D / (T * T);
  const double Kt = m.Kt_Nm_per_A, Jm = m.Jm_kg_m2;
  const auto rms = roots(Jm * Jm * Q, 2 * Jm * Jl * Q - Kt * Kt * 9.0, Jl * Jl * Q + g * g);
  const auto peak = roots(Jm * A, -Kt * 10.0, Jl * A + g);
  const double speed = 1256.6 / (1.875 * D / T), hold = g / (Kt * 3.0);
  const double n_min = std::max({std::sqrt(rms.first), peak.first, hold});
  const double n_max = std::min({std::sqrt(rms.second), peak.second, speed});
  EXPECT_NEAR(n_min, std::sqrt(rms.first), 0.0);  // the rms binds below (113.5 > 110.6 holding, 42.7 peak)
  EXPECT_NEAR(n_max, speed, 0.0);                  // and the speed above (670 < 3052 rms, 7312 peak)
  EXPECT_NEAR(gi.n_min / n_min - 1.0, 0.0, 1e-6);
  EXPECT_NEAR(gi.n_max / n_max - 1.0, 0.0, 1e-6);
  EXPECT_EQ(gi.binding_min, "rms_current");
  EXPECT_EQ(gi.binding_max, "motor_speed");
  EXPECT_EQ(gi.runs, 1);
  // Each limit alone, against its own roots.
  for (const LimitRange& r : gi.alone) {
    if (r.limit == "peak_current") {
      EXPECT_NEAR(r.lo / peak.first - 1.0, 0.0, 1e-6);
      EXPECT_NEAR(r.hi / peak.second - 1.0, 0.0, 1e-6);
    } else if (r.limit == "holding_current") {
      EXPECT_NEAR(r.lo / hold - 1.0, 0.0, 1e-9);
      EXPECT_EQ(r.hi, 1e5);  // open up to the search range
    }
  }
  // The demand at n_min: the rms current is the rating.
  EXPECT_NEAR(task_demand(m, task, gi.n_min).rms_current_A, 3.0, 1e-6);
}

// Constant speed w against constant gravity g, voltage only: R g / (n Kt) + n Ke w <= 0.9 Vs.
TEST(GearInterval, VoltageBindsAtBothEndsOfAConstantSpeedTask) {
  const DriveMotor m = re40();
  JointTask t;
  const double w = 2.0, g = 20.0;
  for (int k = 0; k <= 100; ++k) {
    t.t_s.push_back(0.01 * k);
    t.qd_rad_s.push_back(w);
    t.qdd_rad_s2.push_back(0.0);
    t.tau_Nm.push_back(g);
  }
  model::DriveLimits lim;
  lim.supply_voltage_V = 48.0;
  const GearInterval gi = gear_interval(m, lim, t);
  ASSERT_TRUE(gi.feasible) << gi.message;
  const auto r = roots(m.Ke_V_s_per_rad * w, -0.9 * 48.0, m.R_ohm * g / m.Kt_Nm_per_A);
  EXPECT_NEAR(gi.n_min / r.first - 1.0, 0.0, 1e-9);
  EXPECT_NEAR(gi.n_max / r.second - 1.0, 0.0, 1e-9);
  EXPECT_EQ(gi.binding_min, "voltage");
  EXPECT_EQ(gi.binding_max, "voltage");
  // The headroom moves both ends: with none, the full 48 V.
  GearSearchOptions o;
  o.voltage_headroom = 0.0;
  const auto r0 = roots(m.Ke_V_s_per_rad * w, -48.0, m.R_ohm * g / m.Kt_Nm_per_A);
  EXPECT_NEAR(gear_interval(m, lim, t, o).n_max / r0.second - 1.0, 0.0, 1e-9);
}

// 1 rad in 0.1 s on a link of 2 kg m^2 with the RE 40 and 48 V / 10 A: the acceleration needs a
// high ratio, the speed and the voltage a low one; no ratio does both, and the report says which.
TEST(GearInterval, TaskNoRatioCanDoNamesTheConflictingLimits) {
  const DriveMotor m = re40();
  model::DriveLimits lim;
  lim.supply_voltage_V = 48.0;
  lim.peak_current_A = 10.0;
  lim.continuous_current_A = 3.0;
  lim.max_motor_speed_rad_s = 1256.6;
  const JointTask task = quintic_task(2.0, 0.0, 1.0, 0.1, 2001);
  const GearInterval gi = gear_interval(m, lim, task);
  EXPECT_FALSE(gi.feasible);
  EXPECT_TRUE(std::isnan(gi.n_min));
  ASSERT_FALSE(gi.at_closest.empty());
  bool peak_violated = false;
  for (const LimitCheck& c : gi.at_closest) peak_violated = peak_violated || (c.limit == "peak_current" && c.excess > 0.0);
  EXPECT_TRUE(peak_violated) << gi.message;
  EXPECT_NE(gi.message.find("no gear ratio meets every limit"), std::string::npos);
  EXPECT_NE(gi.message.find("peak_current"), std::string::npos) << gi.message;
  // The closest n is no better anywhere on a fine scan.
  double best = 1e300;
  for (double n = 1.0; n < 2000.0; n *= 1.003) {
    const TaskDemand d = task_demand(m, task, n);
    best = std::min(best, std::max({d.peak_current_A / 10.0, d.rms_current_A / 3.0, d.peak_voltage_V / 43.2,
                                    d.peak_motor_speed_rad_s / 1256.6, d.holding_current_A / 3.0}) - 1.0);
  }
  double at_closest = -1e300;
  for (const LimitCheck& c : gi.at_closest) at_closest = std::max(at_closest, c.excess);
  EXPECT_LE(at_closest, best + 1e-6);
}

TEST(GearInterval, NoLimitsGivenIsUnchecked) {
  const GearInterval gi = gear_interval(re40(), model::DriveLimits{}, quintic_task(1.0, 5.0, 1.0, 1.0, 101));
  EXPECT_TRUE(gi.feasible);
  EXPECT_FALSE(gi.checked);
  EXPECT_EQ(gi.binding_min, "search range");
}

}  // namespace
}  // namespace jointdyn::design
