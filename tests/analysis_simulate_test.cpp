// analysis::simulate: exact ZOH against the closed form, step-size independence, linearity.
// (Moved from model_joint_test.cpp: test_model links only the model module.)
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analysis/simulate.hpp"

using namespace jointdyn::model;

TEST(Simulate, StepResponseMatchesTwoPoleClosedForm) {
  // Speed response to a voltage step: K p1 p2 / ((s + p1)(s + p2)) with real poles.
  const Lumped<double> m{0.001, 0.001, 2.5, 0.004, 0.1, 0.1};
  const double a = m.J * m.L, b = m.J * m.R + m.B * m.L, c = m.B * m.R + m.Kb * m.Kt;
  const double disc = std::sqrt(b * b - 4 * a * c);
  const double p1 = (b - disc) / (2 * a), p2 = (b + disc) / (2 * a);
  const double V = 12.0, wss = m.Kt * V / c;
  std::vector<double> t, u;
  for (int k = 0; k <= 2000; ++k) t.push_back(k * 1e-4), u.push_back(V);
  const auto tr = jointdyn::analysis::simulate(m, t, u);
  EXPECT_EQ(tr.velocity_rad_s[0], 0.0);  // the state at t = 0 is x0
  for (size_t k = 0; k < t.size(); k += 97) {
    const double ref = wss * (1 - (p2 * std::exp(-p1 * t[k]) - p1 * std::exp(-p2 * t[k])) / (p2 - p1));
    EXPECT_NEAR(tr.velocity_rad_s[k], ref, 1e-9 * wss) << "t=" << t[k];
  }
  // Steady state: omega_ss = Kt V / (R B + Kt Kb), i_ss = B V / (R B + Kt Kb).
  std::vector<double> tl, ul;
  for (int k = 0; k <= 400; ++k) tl.push_back(k * 0.05), ul.push_back(V);
  const auto tl_tr = jointdyn::analysis::simulate(m, tl, ul);
  EXPECT_NEAR(tl_tr.velocity_rad_s.back(), wss, 1e-9 * wss);
  EXPECT_NEAR(tl_tr.current_A.back(), m.B * V / c, 1e-9);
}

TEST(Simulate, ZohIsExactForPiecewiseConstantInputAtAnyStep) {
  // Halving dt with the same held input gives the same samples (ZOH is exact, not an integrator).
  const Lumped<double> m{3e-4, 0.01, 3.5, 0.001, 0.05, 0.05};
  std::vector<double> t1, u1, t2, u2;
  for (int k = 0; k <= 200; ++k) t1.push_back(k * 2e-3), u1.push_back((k / 25) % 2 ? 5.0 : -3.0);
  for (int k = 0; k <= 400; ++k) t2.push_back(k * 1e-3), u2.push_back(u1[static_cast<size_t>(k / 2)]);
  const auto a = jointdyn::analysis::simulate(m, t1, u1), b = jointdyn::analysis::simulate(m, t2, u2);
  for (size_t k = 0; k < t1.size(); ++k) {
    EXPECT_NEAR(a.position_rad[k], b.position_rad[2 * k], 1e-10 * (1 + std::abs(a.position_rad[k]))) << k;
    EXPECT_NEAR(a.current_A[k], b.current_A[2 * k], 1e-10 * (1 + std::abs(a.current_A[k]))) << k;
  }
  // Non-uniform sampling: same answer at the shared instants.
  std::vector<double> t3, u3;
  for (int k = 0; k <= 400; ++k)
    if (k % 2 == 0 || k % 7 == 3) t3.push_back(k * 1e-3), u3.push_back(u2[static_cast<size_t>(k)]);
  const auto c = jointdyn::analysis::simulate(m, t3, u3);
  size_t j = 0;
  for (size_t k = 0; k < t3.size(); ++k) {
    while (std::abs(t2[j] - t3[k]) > 1e-12) ++j;
    EXPECT_NEAR(c.velocity_rad_s[k], b.velocity_rad_s[j], 1e-9 * (1 + std::abs(b.velocity_rad_s[j])));
  }
}

TEST(Simulate, LinearInTheInput) {
  const Lumped<double> m{0.001, 0.001, 2.5, 0.004, 0.1, 0.1};
  std::vector<double> t, u1, u2, u12;
  for (int k = 0; k <= 300; ++k) {
    t.push_back(k * 1e-3);
    u1.push_back(std::sin(0.05 * k));
    u2.push_back(k % 40 < 20 ? 1.0 : -2.0);
    u12.push_back(2.0 * u1.back() - 3.0 * u2.back());
  }
  const auto a = jointdyn::analysis::simulate(m, t, u1), b = jointdyn::analysis::simulate(m, t, u2),
             c = jointdyn::analysis::simulate(m, t, u12);
  for (size_t k = 0; k < t.size(); ++k)
    EXPECT_NEAR(c.position_rad[k], 2 * a.position_rad[k] - 3 * b.position_rad[k], 1e-11) << k;
}
