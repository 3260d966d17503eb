// tests/analysis_loop_spec_test.cpp: the loop as one value (analysis/loop_spec.hpp). The P loop is
// Kp G bit for bit (the loop jointdyn always analysed); the margins of a PD and a PID loop on the
// paper's joint I equal those found independently from C(s) G(s) multiplied out by hand and
// evaluated with std::complex (crossings by bisection, no polynomial roots); the digital PID is
// C(z) Gzoh(z) with C the backward-Euler controller, checked the same way on the unit circle.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>

#include "analysis/loop_spec.hpp"
#include "analysis/margins.hpp"
#include "model/discretize.hpp"
#include "model/joint.hpp"

namespace jointdyn::analysis {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// The paper's joint I (Table 2, B = 0.001): G(s) = 0.1 / (4e-6 s^3 + 0.002504 s^2 + 0.0125 s),
// from (J s + B)(L s + R) + Kt Ke = (0.001 s + 0.001)(0.004 s + 2.5) + 0.01.
cd plant_joint1(cd s) { return 0.1 / (s * (4e-6 * s * s + 0.002504 * s + 0.0125)); }

// Bisection on a sign change of f over [lo, hi] in log w.
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  double flo = f(lo);
  for (int k = 0; k < 200; ++k) {
    const double mid = std::sqrt(lo * hi);
    const double fm = f(mid);
    if ((fm < 0.0) == (flo < 0.0)) lo = mid, flo = fm;
    else hi = mid;
  }
  return std::sqrt(lo * hi);
}

// The first sign change of f on a log grid over [w0, w1] (200 points per decade), bisected, at
// which accept(w) holds; NaN if none.
double first_crossing(const std::function<double(double)>& f, double w0, double w1,
                      const std::function<bool(double)>& accept = [](double) { return true; }) {
  const int n = static_cast<int>(200 * std::log10(w1 / w0));
  double prev_w = w0, prev = f(w0);
  for (int k = 1; k <= n; ++k) {
    const double w = w0 * std::pow(w1 / w0, static_cast<double>(k) / n);
    const double v = f(w);
    if ((v < 0.0) != (prev < 0.0)) {
      const double c = bisect(f, prev_w, w);
      if (accept(c)) return c;
    }
    prev_w = w, prev = v;
  }
  return std::nan("");
}

struct HandMargins {
  double wp, pm_deg, wg, gm_dB;
};

// Margins of a loop L(jw) given as a function: the gain crossover |L| = 1 and the phase
// crossover Im L = 0 with Re L < 0, each the first one on the grid (these loops have one).
HandMargins hand_margins(const std::function<cd(double)>& L, double w0, double w1) {
  HandMargins h{};
  h.wp = first_crossing([&](double w) { return std::abs(L(w)) - 1.0; }, w0, w1);
  h.pm_deg = 180.0 + std::arg(L(h.wp)) * 180.0 / kPi;
  if (h.pm_deg > 180.0) h.pm_deg -= 360.0;
  h.wg = first_crossing([&](double w) { return L(w).imag(); }, w0, w1,
                        [&](double w) { return L(w).real() < 0.0; });  // the negative real axis
  h.gm_dB = -20.0 * std::log10(std::abs(L(h.wg)));
  return h;
}

model::JointParams joint_with(model::ControllerKind k, double Kp, double Kd, double Ki, double Tf) {
  model::JointParams p = model::paper_joint1(0.001);
  p.controller = k;
  p.loop_gain_V_per_rad = Kp;
  p.derivative_gain_V_s_per_rad = Kd;
  p.integral_gain_V_per_rad_s = Ki;
  p.derivative_filter_s = Tf;
  return p;
}

TEST(LoopSpec, PIsKpTimesThePlantBitForBit) {
  model::JointParams p = model::paper_joint1(0.001);
  p.loop_gain_V_per_rad = 7.5;
  for (PlantOutput out : {PlantOutput::Position, PlantOutput::Velocity, PlantOutput::Current, PlantOutput::Actuator}) {
    LoopSettings s;
    s.output = out;
    s.delay_s = 0.002;
    const model::TransferFunction want = model::with_gain(plant_tf(p, out), 7.5);
    const model::TransferFunction got = open_loop({p, s});
    EXPECT_EQ(got.num, want.num) << to_string(out);
    EXPECT_EQ(got.den, want.den) << to_string(out);
    EXPECT_EQ(got.delay_s, 0.002);
  }
  // A PD or PID whose extra gains are 0 is the P loop, bit for bit, continuous and sampled.
  LoopSettings dig;
  dig.sample_rate_hz = 1000.0;
  dig.computation_delay_samples = 1;
  for (model::ControllerKind k : {model::ControllerKind::PD, model::ControllerKind::PID}) {
    model::JointParams q = p;
    q.controller = k;
    q.derivative_filter_s = 0.01;
    for (const LoopSettings& s : {LoopSettings{}, dig}) {
      const model::TransferFunction a = open_loop({p, s}), b = open_loop({q, s});
      EXPECT_EQ(a.num, b.num);
      EXPECT_EQ(a.den, b.den);
      EXPECT_EQ(a.dt_s, b.dt_s);
    }
  }
}

TEST(LoopSpec, ControllerTransferFunctionsAreTheStatedOnes) {
  const model::JointParams p = joint_with(model::ControllerKind::PID, 20.0, 0.2, 10.0, 0.002);
  const model::TransferFunction c = controller_tf(p);
  for (double w : {0.1, 3.0, 70.0, 2e3}) {
    const cd s(0.0, w);
    const cd want = 20.0 + 10.0 / s + 0.2 * s / (0.002 * s + 1.0);
    const cd got = evaluate(c.num, s) / evaluate(c.den, s);
    EXPECT_NEAR(std::abs(got - want), 0.0, 1e-12 * std::abs(want)) << "w = " << w;
  }
  const double dt = 1e-3;
  const model::TransferFunction cz = controller_tf(p, dt);
  EXPECT_EQ(cz.dt_s, dt);
  for (double w : {0.1, 3.0, 70.0, 2e3}) {
    const cd z = std::exp(cd(0.0, w * dt));
    const cd want = 20.0 + 10.0 * dt * z / (z - 1.0) + 0.2 * (z - 1.0) / ((0.002 + dt) * z - 0.002);
    const cd got = evaluate(cz.num, z) / evaluate(cz.den, z);
    EXPECT_NEAR(std::abs(got - want), 0.0, 1e-10 * std::abs(want)) << "w = " << w;
  }
}

TEST(LoopSpec, PdAndPidMarginsOfJointIMatchTheHandMultipliedLoop) {
  struct Case {
    model::ControllerKind kind;
    double Kp, Kd, Ki, Tf;
  };
  for (const Case& k : {Case{model::ControllerKind::PD, 20.0, 0.2, 0.0, 0.002},
                        Case{model::ControllerKind::PID, 20.0, 0.2, 10.0, 0.002},
                        Case{model::ControllerKind::PID, 5.0, 0.05, 2.0, 0.0005}}) {
    const model::JointParams p = joint_with(k.kind, k.Kp, k.Kd, k.Ki, k.Tf);
    // C(s) G(s) multiplied out. PID: numerator 0.1 [(Kd + Kp Tf) s^2 + (Kp + Ki Tf) s + Ki],
    // denominator s (Tf s + 1) s (4e-6 s^2 + 0.002504 s + 0.0125). PD: numerator
    // 0.1 [(Kd + Kp Tf) s + Kp], denominator (Tf s + 1) s (4e-6 s^2 + 0.002504 s + 0.0125).
    const bool pid = k.kind == model::ControllerKind::PID;
    const auto L = [&](double w) {
      const cd s(0.0, w);
      const cd num = pid ? 0.1 * ((k.Kd + k.Kp * k.Tf) * s * s + (k.Kp + k.Ki * k.Tf) * s + k.Ki)
                         : 0.1 * ((k.Kd + k.Kp * k.Tf) * s + k.Kp);
      const cd den = (pid ? s : cd(1.0)) * (k.Tf * s + 1.0) * s * (4e-6 * s * s + 0.002504 * s + 0.0125);
      return num / den;
    };
    // The hand form is C(jw) G(jw): the same function (a check of the check).
    EXPECT_NEAR(std::abs(L(50.0) - (k.Kp + k.Ki / cd(0, 50.0) + k.Kd * cd(0, 50.0) / (k.Tf * cd(0, 50.0) + 1.0)) *
                                       plant_joint1(cd(0, 50.0))),
                0.0, 1e-12 * std::abs(L(50.0)));
    const HandMargins h = hand_margins(L, 1e-2, 1e6);
    const Margins m = stability_margins(open_loop({p, {}}));
    SCOPED_TRACE(std::string(model::ControllerKind::PD == k.kind ? "PD" : "PID") + " Kp " + std::to_string(k.Kp));
    EXPECT_NEAR(m.wp_rad_s, h.wp, 1e-9 * h.wp);
    EXPECT_NEAR(m.pm_deg, h.pm_deg, 1e-7);
    ASSERT_TRUE(std::isfinite(h.wg));  // the filter's pole brings the phase to -270 (PD: -180 from above)
    EXPECT_NEAR(m.wg_rad_s, h.wg, 1e-9 * h.wg);
    EXPECT_NEAR(m.gm_dB, h.gm_dB, 1e-7);
  }
}

TEST(LoopSpec, DigitalPidIsTheBackwardEulerControllerTimesTheZohPlant) {
  const model::JointParams p = joint_with(model::ControllerKind::PID, 20.0, 0.2, 10.0, 0.002);
  LoopSettings s;
  s.sample_rate_hz = 1000.0;
  s.computation_delay_samples = 1;
  const double dt = 1e-3;
  const model::TransferFunction gz = model::sample_zoh(plant_tf(p, PlantOutput::Position), dt);
  const auto L = [&](double w) {
    const cd z = std::exp(cd(0.0, w * dt));
    const cd c = 20.0 + 10.0 * dt * z / (z - 1.0) + 0.2 * (z - 1.0) / ((0.002 + dt) * z - 0.002);
    return c * evaluate(gz.num, z) / evaluate(gz.den, z) / z;  // z^-1: the computation delay
  };
  const HandMargins h = hand_margins(L, 1e-2, 0.999 * kPi / dt);
  const model::TransferFunction l = open_loop({p, s});
  EXPECT_EQ(l.dt_s, dt);
  const Margins m = stability_margins(l);
  EXPECT_NEAR(m.wp_rad_s, h.wp, 1e-8 * h.wp);
  EXPECT_NEAR(m.pm_deg, h.pm_deg, 1e-6);
  ASSERT_TRUE(std::isfinite(h.wg));
  EXPECT_NEAR(m.wg_rad_s, h.wg, 1e-8 * h.wg);
  EXPECT_NEAR(m.gm_dB, h.gm_dB, 1e-6);
  // The sampled loop loses phase against the continuous one (hold and computation delay).
  EXPECT_LT(m.pm_deg, stability_margins(open_loop({p, {}})).pm_deg);
}

TEST(LoopSpec, OutputWordsRoundTrip) {
  for (const std::string& w : plant_output_names()) {
    PlantOutput o;
    ASSERT_TRUE(parse_plant_output(w, &o));
    EXPECT_EQ(w, to_string(o));
  }
  PlantOutput o;
  EXPECT_FALSE(parse_plant_output("torque", &o));
}

}  // namespace
}  // namespace jointdyn::analysis
