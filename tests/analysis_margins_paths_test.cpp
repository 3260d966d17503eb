// One reference, every path (python-control's margin_test): margins of the paper's plants from
// the transfer function (exact), from a sampled FRF, and from simulated sine experiments must
// agree with one table of expected values, each path with its own tolerance.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/frequency_response.hpp"
#include "analysis/margins.hpp"
#include "analysis/sampled_margins.hpp"
#include "analysis/simulate.hpp"
#include "core/units.hpp"
#include "model/transfer_function.hpp"

using namespace jointdyn;

namespace {
struct Reference {
  const char* name;
  model::Lumped<double> plant;
  double gm_dB, pm_deg;  // the paper's printed values (Tables 3-4)
};
const Reference kRefs[] = {
    {"joint I, B=0.001", {0.001, 0.001, 2.5, 0.004, 0.1, 0.1}, 37.9, 42.3},
    {"joint I, B=0.01", {0.001, 0.01, 2.5, 0.004, 0.1, 0.1}, 46.9, 78.5},
    {"joint II, B=0.01", {0.0003, 0.01, 3.5, 0.001, 0.05, 0.05}, 68.5, 87.8},
    {"joint II, B=0.001", {0.0003, 0.001, 3.5, 0.001, 0.05, 0.05}, 52.5, 44.3},
};

// Gain and phase of the steady-state response to a unit sine at w, by simulating the exact ZOH
// model on a fine step and least-squares fitting a sin + b cos over whole periods after the
// transient. The position drifts for a type-1 plant, so a linear trend is fitted too.
std::pair<double, double> sine_experiment(const model::Lumped<double>& p, double w) {
  const double period = 2 * M_PI / w;
  const int per_period = 2000;
  const double dt = period / per_period;
  // Transient: slowest pole ~ a1/a2 of the velocity dynamics; settle for many time constants.
  const double a2 = p.J * p.L, a1 = p.J * p.R + p.B * p.L, a0 = p.B * p.R + p.Kb * p.Kt;
  const double slow = (a1 - std::sqrt(std::max(0.0, a1 * a1 - 4 * a2 * a0))) / (2 * a2);
  const int settle_periods = static_cast<int>(std::ceil(12.0 / slow / period)) + 2;
  const int fit_periods = 4;
  const int n = (settle_periods + fit_periods) * per_period;
  std::vector<double> t(n + 1), u(n + 1);
  for (int k = 0; k <= n; ++k) {
    t[k] = k * dt;
    u[k] = std::sin(w * (t[k] + 0.5 * dt));  // ZOH holds the mid-interval value (half-sample delay removed)
  }
  const auto tr = analysis::simulate(p, t, u);
  // Least squares on [sin, cos, 1, t] over the last fit_periods.
  double A[4][4] = {}, y[4] = {};
  for (int k = settle_periods * per_period; k <= n; ++k) {
    const double r[4] = {std::sin(w * t[k]), std::cos(w * t[k]), 1.0, t[k] - t[n]};
    for (int i = 0; i < 4; ++i) {
      y[i] += r[i] * tr.position_rad[k];
      for (int j = 0; j < 4; ++j) A[i][j] += r[i] * r[j];
    }
  }
  for (int i = 0; i < 4; ++i)  // Gauss-Jordan
    for (int j = 0; j < 4; ++j)
      if (i != j) {
        const double f = A[j][i] / A[i][i];
        for (int c = 0; c < 4; ++c) A[j][c] -= f * A[i][c];
        y[j] -= f * y[i];
      }
  const double a = y[0] / A[0][0], b = y[1] / A[1][1];
  return {std::hypot(a, b), std::atan2(b, a) * units::kDegPerRad};
}
}  // namespace

TEST(MarginPaths, TransferFunctionMatchesThePrintedTable) {
  for (const auto& r : kRefs) {
    const auto m = analysis::stability_margins(model::voltage_to_position(r.plant));
    EXPECT_NEAR(m.gm_dB, r.gm_dB, 0.5) << r.name;
    EXPECT_NEAR(m.pm_deg, r.pm_deg, 0.1) << r.name;
  }
}

TEST(MarginPaths, SampledFrfMatchesExact) {
  for (const auto& r : kRefs) {
    const auto g = model::voltage_to_position(r.plant);
    const auto exact = analysis::stability_margins(g);
    const auto w = analysis::log_grid(1e-2, 1e5, 1400);  // 200 points per decade
    std::vector<double> mag, ph;
    for (const auto& p : analysis::frequency_response(g, w)) mag.push_back(p.magnitude_dB), ph.push_back(p.phase_deg);
    const auto s = analysis::sampled_margins(w, mag, ph);
    EXPECT_NEAR(s.gm_dB, exact.gm_dB, 0.01) << r.name;
    EXPECT_NEAR(s.pm_deg, exact.pm_deg, 0.01) << r.name;
    EXPECT_NEAR(s.wg_rad_s / exact.wg_rad_s, 1.0, 1e-3) << r.name;
    EXPECT_NEAR(s.wp_rad_s / exact.wp_rad_s, 1.0, 1e-3) << r.name;
    EXPECT_NEAR(s.gm_dB, r.gm_dB, 0.5) << r.name;
    EXPECT_NEAR(s.pm_deg, r.pm_deg, 0.15) << r.name;
  }
}

TEST(MarginPaths, SimulatedSineExperimentsMatchExact) {
  for (const auto& r : kRefs) {
    const auto exact = analysis::stability_margins(model::voltage_to_position(r.plant));
    // At wp the measured gain is 1 (0 dB) and PM = 180 + phase; at wg the phase is -180 and GM = 1/gain.
    const auto [gp, php] = sine_experiment(r.plant, exact.wp_rad_s);
    EXPECT_NEAR(units::to_dB(gp), 0.0, 0.01) << r.name;
    EXPECT_NEAR(units::wrap180(180.0 + php), exact.pm_deg, 0.05) << r.name;
    EXPECT_NEAR(units::wrap180(180.0 + php), r.pm_deg, 0.15) << r.name;
    const auto [gg, phg] = sine_experiment(r.plant, exact.wg_rad_s);
    EXPECT_NEAR(-units::to_dB(gg), exact.gm_dB, 0.01) << r.name;
    EXPECT_NEAR(units::wrap180(phg + 180.0), 0.0, 0.05) << r.name;
  }
}
