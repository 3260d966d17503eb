// Peak-gain definitions and closed-loop figures against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/closed_loop.hpp"
#include "analysis/frequency_response.hpp"
#include "analysis/peak_gain.hpp"

using namespace jointdyn::analysis;
using jointdyn::model::TransferFunction;

TEST(PeakGain, PaperDefinitionIsKvPlus400dBForTypeOne) {
  // Kt / (a3 s^3 + a2 s^2 + a1 s): |G(j 1e-20)| = (Kt/a1) 1e20.
  const double Kt = 0.1, a1 = 0.0125, a2 = 0.002504, a3 = 4e-6;
  const TransferFunction g{{Kt}, {a3, a2, a1, 0.0}, 0.0};
  const auto p = peak_gain(g);
  EXPECT_EQ(p.definition, "paper");
  EXPECT_NEAR(p.value_dB, 20 * std::log10(Kt / a1) + 400.0, 1e-9);
  PeakOptions kv;
  kv.definition = PeakDefinition::Kv;
  EXPECT_NEAR(peak_gain(g, kv).value_dB, 20 * std::log10(Kt / a1), 1e-12);
  EXPECT_NEAR(velocity_constant(g), Kt / a1, 1e-15);
}

TEST(PeakGain, BandFindsResonancePeak) {
  // 1 / (s^2 + 2 z s + 1): peak 1/(2 z sqrt(1 - z^2)) at w = sqrt(1 - 2 z^2).
  for (double z : {0.05, 0.2, 0.5}) {
    const TransferFunction g{{1.0}, {1.0, 2 * z, 1.0}, 0.0};
    PeakOptions o;
    o.definition = PeakDefinition::Band;
    o.w_lo_rad_s = 1e-3;
    o.w_hi_rad_s = 1e3;
    const auto p = peak_gain(g, o);
    EXPECT_NEAR(p.value_dB, 20 * std::log10(1.0 / (2 * z * std::sqrt(1 - z * z))), 1e-9) << z;
    EXPECT_NEAR(p.w_rad_s, std::sqrt(1 - 2 * z * z), 1e-7) << z;
  }
}

TEST(PeakGain, BandOfTypeOneIsAtLowerEdge) {
  const TransferFunction g{{1.0}, {1.0, 1.0, 0.0}, 0.0};
  PeakOptions o;
  o.definition = PeakDefinition::Band;
  o.w_lo_rad_s = 0.01;
  o.w_hi_rad_s = 100;
  const auto p = peak_gain(g, o);
  EXPECT_DOUBLE_EQ(p.w_rad_s, 0.01);
  EXPECT_NEAR(p.value_dB, 20 * std::log10(std::abs(evaluate_at(g, 0.01))), 1e-12);
}

TEST(ClosedLoop, SecondOrderResonanceAndBandwidth) {
  // G = 1/(s (s + 2 z)) -> T = 1/(s^2 + 2 z s + 1).
  for (double z : {0.1, 0.3, 0.6}) {
    const TransferFunction g{{1.0}, {1.0, 2 * z, 0.0}, 0.0};
    const auto f = closed_loop_figures(g);
    EXPECT_TRUE(f.stable);
    EXPECT_NEAR(f.dc_gain, 1.0, 1e-15);
    if (z < std::sqrt(0.5)) {
      EXPECT_NEAR(f.resonant_peak_dB, 20 * std::log10(1 / (2 * z * std::sqrt(1 - z * z))), 1e-9) << z;
      EXPECT_NEAR(f.resonant_w_rad_s, std::sqrt(1 - 2 * z * z), 1e-7) << z;
    }
    const double bw = std::sqrt(1 - 2 * z * z + std::sqrt(4 * std::pow(z, 4) - 4 * z * z + 2));
    EXPECT_NEAR(f.bandwidth_rad_s, bw, 1e-12) << z;
  }
}
