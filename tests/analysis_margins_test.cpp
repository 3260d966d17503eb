// Margins on textbook systems with known answers, checked against closed forms and against an
// independent brute-force scan of G(jw) (a different method: a dense grid, not polynomial roots).
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/frequency_response.hpp"
#include "analysis/margins.hpp"
#include "core/units.hpp"

using jointdyn::analysis::stability_margins;
using jointdyn::model::TransferFunction;
namespace units = jointdyn::units;

namespace {
// Independent reference: sign changes of Im G (with Re G < 0) and of |G| - 1 on a dense log grid,
// refined by bisection on the complex value itself.
struct Brute {
  std::vector<double> phase_w, gain_w;
};
Brute brute_force(const TransferFunction& g, double lo = 1e-4, double hi = 1e4, int n = 400000) {
  Brute b;
  auto G = [&](double w) { return jointdyn::analysis::evaluate_at(g, w); };
  auto refine = [&](double a, double c, auto f) {
    double fa = f(a);
    for (int i = 0; i < 200; ++i) {
      const double m = 0.5 * (a + c);
      if ((f(m) < 0) == (fa < 0)) a = m, fa = f(m);
      else c = m;
    }
    return 0.5 * (a + c);
  };
  auto fim = [&](double w) { return G(w).imag(); };
  auto fmag = [&](double w) { return std::abs(G(w)) - 1.0; };
  double w0 = lo;
  for (int i = 1; i <= n; ++i) {
    const double w1 = lo * std::pow(hi / lo, static_cast<double>(i) / n);
    if ((fim(w0) < 0) != (fim(w1) < 0)) {
      const double w = refine(w0, w1, fim);
      if (G(w).real() < 0 && std::isfinite(std::abs(G(w)))) b.phase_w.push_back(w);
    }
    if ((fmag(w0) < 0) != (fmag(w1) < 0)) b.gain_w.push_back(refine(w0, w1, fmag));
    w0 = w1;
  }
  return b;
}

void expect_matches_brute(const TransferFunction& g, const char* label) {
  const auto m = stability_margins(g);
  const auto b = brute_force(g);
  ASSERT_EQ(m.phase_crossings.size(), b.phase_w.size()) << label;
  ASSERT_EQ(m.gain_crossings.size(), b.gain_w.size()) << label;
  for (size_t i = 0; i < b.phase_w.size(); ++i)
    EXPECT_NEAR(m.phase_crossings[i].w_rad_s / b.phase_w[i], 1.0, 1e-9) << label << " phase crossing " << i;
  for (size_t i = 0; i < b.gain_w.size(); ++i)
    EXPECT_NEAR(m.gain_crossings[i].w_rad_s / b.gain_w[i], 1.0, 1e-9) << label << " gain crossing " << i;
}

}  // namespace

TEST(Margins, ThirdOrderTypeOneClosedForm) {
  // K / (s (s+1)(s+2)) = K / (s^3 + 3 s^2 + 2 s): wg = sqrt(2), GM = 6/K.
  for (double K : {0.5, 1.0, 2.0, 4.0}) {
    const TransferFunction g{{K}, {1.0, 3.0, 2.0, 0.0}, 0.0};
    const auto m = stability_margins(g);
    EXPECT_NEAR(m.wg_rad_s, std::sqrt(2.0), 1e-13) << "K=" << K;
    EXPECT_NEAR(m.gm, 6.0 / K, 1e-12 * 6.0 / K) << "K=" << K;
    EXPECT_NEAR(m.gm_dB, 20.0 * std::log10(6.0 / K), 1e-11);
    // wp: w^2 (w^2+1)(w^2+4) = K^2; PM = 90 - atan(wp) - atan(wp/2).
    double a = 1e-6, b = 100.0;
    for (int i = 0; i < 200; ++i) {
      const double c = 0.5 * (a + b), x = c * c;
      (x * (x + 1) * (x + 4) < K * K ? a : b) = c;
    }
    const double wp = 0.5 * (a + b);
    EXPECT_NEAR(m.wp_rad_s, wp, 1e-12 * wp);
    EXPECT_NEAR(m.pm_deg, 90.0 - (std::atan(wp) + std::atan(wp / 2)) * units::kDegPerRad, 1e-9);
    EXPECT_TRUE(m.closed_loop_stable);
  }
}

TEST(Margins, NegativeMarginsAndInstability) {
  const TransferFunction g{{12.0}, {1.0, 3.0, 2.0, 0.0}, 0.0};  // K = 12 > 6
  const auto m = stability_margins(g);
  EXPECT_NEAR(m.gm, 0.5, 1e-12);
  EXPECT_LT(m.gm_dB, 0.0);
  EXPECT_LT(m.pm_deg, 0.0);
  EXPECT_GE(m.pm_deg, -180.0);
  EXPECT_FALSE(m.closed_loop_stable);
}

TEST(Margins, NoCrossingGivesInfiniteMarginAndNoFrequency) {
  const TransferFunction g{{0.5}, {1.0, 1.0}, 0.0};  // |G| < 1 everywhere, phase > -90
  const auto m = stability_margins(g);
  EXPECT_TRUE(std::isinf(m.gm));
  EXPECT_TRUE(std::isinf(m.gm_dB));
  EXPECT_TRUE(std::isnan(m.wg_rad_s));
  EXPECT_TRUE(std::isinf(m.pm_deg));
  EXPECT_TRUE(std::isnan(m.wp_rad_s));
  EXPECT_TRUE(m.phase_crossings.empty());
  EXPECT_TRUE(m.gain_crossings.empty());
  EXPECT_TRUE(m.closed_loop_stable);
}

TEST(Margins, TypeZeroClosedForm) {
  // K / ((s+1)(s+2)(s+3)): wg = sqrt(11), GM = 60/K; crossing at w = 0 does not count (G(0) > 0).
  const TransferFunction g{{10.0}, {1.0, 6.0, 11.0, 6.0}, 0.0};
  const auto m = stability_margins(g);
  EXPECT_NEAR(m.wg_rad_s, std::sqrt(11.0), 1e-13);
  EXPECT_NEAR(m.gm, 6.0, 1e-12);
  ASSERT_EQ(m.phase_crossings.size(), 1u);
  expect_matches_brute(g, "type 0");
}

TEST(Margins, NegativeDcGainIsAPhaseCrossingAtZero) {
  // G = -0.5 / (s + 1): finite G(0) = -0.5 is on the negative real axis: GM = 2 at w = 0.
  const TransferFunction g{{-0.5}, {1.0, 1.0}, 0.0};
  const auto m = stability_margins(g);
  ASSERT_FALSE(m.phase_crossings.empty());
  EXPECT_EQ(m.phase_crossings.front().w_rad_s, 0.0);
  EXPECT_NEAR(m.gm, 2.0, 1e-15);
}

TEST(Margins, TypeTwoHasNoPhaseCrossing) {
  // K (s+1) / (s^2 (s+10)): phase = -180 + atan w - atan w/10 > -180 for w > 0; G(0) infinite.
  const TransferFunction g{{5.0, 5.0}, {1.0, 10.0, 0.0, 0.0}, 0.0};
  const auto m = stability_margins(g);
  EXPECT_TRUE(m.phase_crossings.empty());
  EXPECT_TRUE(std::isinf(m.gm));
  ASSERT_EQ(m.gain_crossings.size(), 1u);
  const double w = m.wp_rad_s;
  EXPECT_NEAR(m.pm_deg, (std::atan(w) - std::atan(w / 10)) * units::kDegPerRad, 1e-9);
  expect_matches_brute(g, "type 2");
}

TEST(Margins, TypeThreeClosedForm) {
  // K (s+1)^2 / s^3: phase = -270 + 2 atan w = -180 at w = 1, |G(j1)| = 2K.
  const double K = 0.1;
  const TransferFunction g{{K, 2 * K, K}, {1.0, 0.0, 0.0, 0.0}, 0.0};
  const auto m = stability_margins(g);
  ASSERT_EQ(m.phase_crossings.size(), 1u);
  EXPECT_NEAR(m.phase_crossings[0].w_rad_s, 1.0, 1e-13);
  EXPECT_NEAR(m.gm, 1.0 / (2 * K), 1e-12);
  expect_matches_brute(g, "type 3");
}

TEST(Margins, SeveralCrossingsListedAndClosestToZeroDbReported) {
  // K (s+0.5)^2 / (s^3 (s+20)(s+50)): phase starts at -270, rises above -180, falls to -270:
  // two phase crossings (a conditionally stable loop).
  const double K = 3000.0;
  TransferFunction g{{K, K, 0.25 * K}, jointdyn::multiply({1.0, 70.0, 1000.0}, {1.0, 0.0, 0.0, 0.0}), 0.0};
  const auto m = stability_margins(g);
  ASSERT_EQ(m.phase_crossings.size(), 2u);
  expect_matches_brute(g, "conditionally stable");
  double best = INFINITY;
  for (const auto& c : m.phase_crossings) best = std::min(best, std::abs(c.gm_dB));
  EXPECT_EQ(std::abs(m.gm_dB), best);
  double bestpm = INFINITY;
  for (const auto& c : m.gain_crossings) bestpm = std::min(bestpm, std::abs(c.pm_deg));
  EXPECT_EQ(std::abs(m.pm_deg), bestpm);
}

TEST(Margins, RightHalfPlaneZero) {
  // K (1 - s) / (s (s + 2)): non-minimum phase; compared with the brute-force scan.
  const TransferFunction g{{-1.5, 1.5}, {1.0, 2.0, 0.0}, 0.0};
  expect_matches_brute(g, "rhp zero");
  const auto m = stability_margins(g);
  // Phase = -90 - atan(w) - atan(w/2) = -180 at w = sqrt(2); |G| = K sqrt(3) / (sqrt2 sqrt6) = K/2.
  EXPECT_NEAR(m.wg_rad_s, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(m.gm, 2.0 / 1.5, 1e-12);
}

TEST(Margins, DeadTimeShiftsPhaseNotGain) {
  // K / (s (s+1)) e^(-sT): gain crossing unchanged; PM drops by wp T; phase crossing where
  // 90 + atan(w) + w T [deg] = 180.
  const double K = 1.0, T = 0.2;
  const TransferFunction g0{{K}, {1.0, 1.0, 0.0}, 0.0};
  TransferFunction g = g0;
  g.delay_s = T;
  const auto m0 = stability_margins(g0), m = stability_margins(g);
  EXPECT_NEAR(m.wp_rad_s, m0.wp_rad_s, 1e-14);
  EXPECT_NEAR(m.pm_deg, m0.pm_deg - m0.wp_rad_s * T * units::kDegPerRad, 1e-9);
  double a = 0.1, b = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double c = 0.5 * (a + b);
    (std::atan(c) + c * T < units::kPi / 2 ? a : b) = c;
  }
  const double wg = 0.5 * (a + b);
  EXPECT_NEAR(m.wg_rad_s, wg, 1e-10 * wg);
  EXPECT_NEAR(m.gm, wg * std::sqrt(wg * wg + 1.0) / K, 1e-9);
  EXPECT_TRUE(std::isinf(m0.gm));  // without the delay there is no phase crossing at all
  EXPECT_NE(m.stability_method.find("pade"), std::string::npos);
  EXPECT_TRUE(m.closed_loop_stable);
  // Large enough delay destabilises: PM < 0 and Pade-based Routh agrees.
  g.delay_s = 2.0;
  const auto m2 = stability_margins(g);
  EXPECT_LT(m2.pm_deg, 0.0);
  EXPECT_FALSE(m2.closed_loop_stable);
}

TEST(Margins, BandHidesCrossingsOutsideIt) {
  // Paper joint I with B = 10: gain crossover at 0.0040 rad/s, PM = 90 deg; hidden by a 1e-2 band.
  const double J = 0.001, B = 10, R = 2.5, L = 0.004, K = 0.1;
  const TransferFunction g{{K}, {J * L, J * R + B * L, B * R + K * K, 0.0}, 0.0};
  const auto m = stability_margins(g);
  EXPECT_NEAR(m.wp_rad_s, 0.0040, 0.00005);
  EXPECT_NEAR(m.pm_deg, 90.0, 0.05);
  jointdyn::analysis::MarginOptions o;
  o.band_lo_rad_s = 1e-2;
  o.band_hi_rad_s = 1e5;
  const auto mb = stability_margins(g, o);
  EXPECT_TRUE(std::isinf(mb.pm_deg));
  EXPECT_TRUE(std::isnan(mb.wp_rad_s));
  EXPECT_NEAR(mb.gm_dB, m.gm_dB, 1e-12);  // the phase crossover (2500 rad/s) is inside
}

TEST(Margins, PhaseMarginRange) {
  // PM must lie in [-180, 180) for every gain crossing over a family of loops.
  for (double K = 0.1; K < 1000; K *= 1.7) {
    const TransferFunction g{{K, K}, {1.0, 2.0, 3.0, 0.0, 0.0}, 0.0};
    const auto m = stability_margins(g);
    for (const auto& c : m.gain_crossings) {
      EXPECT_GE(c.pm_deg, -180.0);
      EXPECT_LT(c.pm_deg, 180.0);
    }
  }
}

// A dead time T keeps the closed loop stable while T < PM / wp (the delay margin) and not beyond:
// paper joint I, 0.1 / (4e-6 s^3 + 0.002504 s^2 + 0.0125 s), PM 42.3 deg at 5.435 rad/s. The
// Pade(6) characteristic polynomial of a small T spans 20 decades; the Routh test must hold there.
TEST(Margins, DeadTimeIsStableUpToTheDelayMargin) {
  const TransferFunction g0{{0.1}, {4e-6, 0.002504, 0.0125, 0.0}, 0.0};
  const auto m0 = stability_margins(g0);
  ASSERT_TRUE(m0.closed_loop_stable);
  const double delay_margin = m0.pm_deg / units::kDegPerRad / m0.wp_rad_s;
  EXPECT_NEAR(delay_margin, 0.1358, 1e-3);
  for (double T : {1e-4, 1e-3, 0.01, 0.05, 0.9 * delay_margin}) {
    const TransferFunction g{{0.1}, {4e-6, 0.002504, 0.0125, 0.0}, T};
    EXPECT_TRUE(stability_margins(g).closed_loop_stable) << "T = " << T;
  }
  const TransferFunction late{{0.1}, {4e-6, 0.002504, 0.0125, 0.0}, 1.1 * delay_margin};
  EXPECT_FALSE(stability_margins(late).closed_loop_stable);
}

// A delay far longer than the loop's time constants (T = 1e4 s on the paper's joint I): the phase
// crossings are endless (every 2 pi / T) and the list stops at its cap, but the crossings beside
// the gain crossover are scanned too, so the reported GM is the one where |G| passes 1: about
// 0 dB (it was -15.8 dB, the last of the capped low-frequency list; issue 26).
TEST(Margins, LongDelayGainMarginIsTheOneAtTheGainCrossover) {
  const TransferFunction g{{0.1}, {4e-6, 0.002504, 0.0125, 0.0}, 1e4};
  jointdyn::analysis::MarginOptions o;
  const auto m = stability_margins(g, o);
  EXPECT_GT(static_cast<int>(m.phase_crossings.size()), o.max_delay_crossings);
  ASSERT_FALSE(m.gain_crossings.empty());
  const double wc = m.gain_crossings.front().w_rad_s;
  EXPECT_NEAR(m.gm_dB, 0.0, 0.01);                        // |G| within 0.1 % of 1 there
  EXPECT_NEAR(m.wg_rad_s, wc, 2.0 * 2.0 * M_PI / g.delay_s);  // within two phase periods of wp
  // The crossing is exact: G(j wg) e^(-j wg T) is real and negative there.
  const std::complex<double> G = jointdyn::analysis::evaluate_at(g, m.wg_rad_s);
  EXPECT_LT(G.real(), 0.0);
  EXPECT_LE(std::abs(G.imag()), 1e-6 * std::abs(G));
}
