// Real-root isolation, companion roots and Routh-Hurwitz against polynomials with known roots.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/polynomial.hpp"

using jointdyn::Poly;

namespace {
Poly from_roots(const std::vector<double>& r) {
  Poly p{1.0};
  for (double x : r) p = jointdyn::multiply(p, {1.0, -x});
  return p;
}
}  // namespace

TEST(Polynomial, RealRootsOfCubicWithKnownRoots) {
  const auto r = jointdyn::real_roots(from_roots({1.0, 2.0, 3.0}));
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0], 1.0, 1e-14);
  EXPECT_NEAR(r[1], 2.0, 1e-14);
  EXPECT_NEAR(r[2], 3.0, 1e-14);
}

TEST(Polynomial, RootsSpanningTenDecadesKeepRelativePrecision) {
  const auto r = jointdyn::real_roots(from_roots({1e-5, 1.0, 1e5}), 0.0, INFINITY);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_NEAR(r[0] / 1e-5, 1.0, 1e-10);
  EXPECT_NEAR(r[1], 1.0, 1e-12);
  EXPECT_NEAR(r[2] / 1e5, 1.0, 1e-12);
}

TEST(Polynomial, DoubleRootIsFoundOnce) {
  const auto r = jointdyn::real_roots(from_roots({2.0, 2.0, -1.0}));
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0], -1.0, 1e-12);
  EXPECT_NEAR(r[1], 2.0, 1e-7);
}

TEST(Polynomial, NoRealRoots) {
  EXPECT_TRUE(jointdyn::real_roots({1.0, 0.0, 1.0}).empty());
  EXPECT_TRUE(jointdyn::real_roots({3.0}).empty());
}

TEST(Polynomial, IntervalIsOpen) {
  const auto r = jointdyn::real_roots(from_roots({-2.0, 0.5, 4.0}), 0.0, 4.0);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0], 0.5, 1e-14);
}

TEST(Polynomial, RandomRootSetsAreRecovered) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> e(-4.0, 4.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> roots;
    const int n = 1 + trial % 6;
    for (int i = 0; i < n; ++i) roots.push_back(std::pow(10.0, e(rng)) * (i % 2 ? -1.0 : 1.0));
    std::sort(roots.begin(), roots.end());
    // keep them separated by a factor >= 1.5 so the test asks a well-conditioned question
    bool ok = true;
    for (size_t i = 1; i < roots.size(); ++i)
      if (roots[i] - roots[i - 1] < 0.5 * std::max(std::abs(roots[i]), std::abs(roots[i - 1]))) ok = false;
    if (!ok) continue;
    const auto r = jointdyn::real_roots(from_roots(roots));
    ASSERT_EQ(r.size(), roots.size()) << "trial " << trial;
    for (size_t i = 0; i < r.size(); ++i) EXPECT_NEAR(r[i] / roots[i], 1.0, 1e-9) << "trial " << trial << " root " << i;
  }
}

TEST(Polynomial, CompanionRootsOfQuadraticPair) {
  const auto r = jointdyn::roots({1.0, 2.0, 5.0});  // -1 +- 2j
  ASSERT_EQ(r.size(), 2u);
  for (const auto& z : r) {
    EXPECT_NEAR(z.real(), -1.0, 1e-12);
    EXPECT_NEAR(std::abs(z.imag()), 2.0, 1e-12);
  }
  const auto z0 = jointdyn::roots({1.0, 3.0, 2.0, 0.0});
  ASSERT_EQ(z0.size(), 3u);
  EXPECT_EQ(z0[0], std::complex<double>(0.0, 0.0));
}

TEST(Polynomial, ImagAxisParts) {
  // p(s) = s^3 + 2 s^2 + 3 s + 4: p(jw) = (4 - 2 w^2) + j w (3 - w^2)
  const auto parts = jointdyn::imag_axis_parts({1.0, 2.0, 3.0, 4.0});
  for (double w : {0.3, 1.0, 2.7}) {
    const auto v = jointdyn::evaluate(Poly{1.0, 2.0, 3.0, 4.0}, std::complex<double>(0.0, w));
    EXPECT_NEAR(jointdyn::evaluate(parts.even, w * w), v.real(), 1e-12);
    EXPECT_NEAR(w * jointdyn::evaluate(parts.odd, w * w), v.imag(), 1e-12);
  }
}

TEST(Polynomial, RouthHurwitzMatchesRoots) {
  EXPECT_TRUE(jointdyn::is_hurwitz({1.0, 3.0, 2.0}));           // -1, -2
  EXPECT_FALSE(jointdyn::is_hurwitz({1.0, -1.0, 2.0}));         // RHP pair
  EXPECT_FALSE(jointdyn::is_hurwitz({1.0, 3.0, 2.0, 6.0}));     // s^3+3s^2+2s+6: +-j sqrt(2) (marginal)
  // The same polynomials with s = 1e-4 s' (roots 1e4 times larger, coefficients over 12 decades):
  // a positive scaling keeps the half-plane, so the verdict must not change.
  auto scaled = [](jointdyn::Poly p, double a) {  // p(a s) for descending coefficients
    const int n = static_cast<int>(p.size()) - 1;
    for (int i = 0; i <= n; ++i) p[static_cast<size_t>(i)] *= std::pow(a, n - i);
    return p;
  };
  EXPECT_TRUE(jointdyn::is_hurwitz(scaled({1.0, 3.0, 2.0}, 1e-4)));
  EXPECT_TRUE(jointdyn::is_hurwitz(scaled({1.0, 6.0, 11.0, 6.0}, 1e-4)));  // -1, -2, -3
  EXPECT_FALSE(jointdyn::is_hurwitz(scaled({1.0, 1.0, 1.0, 2.0}, 1e-4)));  // a1 a2 < a0 a3: RHP pair
  EXPECT_TRUE(jointdyn::is_hurwitz(scaled({1.0, 6.0, 11.0, 6.0}, 1e4)));
  EXPECT_TRUE(jointdyn::is_hurwitz({1.0, 3.0, 2.0, 5.9}));
  EXPECT_FALSE(jointdyn::is_hurwitz({1.0, 3.0, 2.0, 6.1}));
  EXPECT_FALSE(jointdyn::is_hurwitz({1.0, 1.0, 0.0}));          // root at 0
  // margins --set J=1e17 on joint I: D + N = 4e14 s^3 + 2.5e17 s^2 + 0.0125 s + 0.1, stable
  // (a2 a1 = 78 a3 a0); its third Routh pivot is 1e-14 of the second's, which a pivot test
  // relative to the rows' size called zero. The pivot is compared with its rounding error now.
  EXPECT_TRUE(jointdyn::is_hurwitz({4e14, 2.5e17, 0.0125, 0.1}));
  EXPECT_FALSE(jointdyn::is_hurwitz({4e14, 2.5e17, 0.0125, 0.1 * 78.2}));  // a2 a1 < a3 a0
  EXPECT_TRUE(jointdyn::is_hurwitz({1.0, 1.0, 1.0 + 1e-10, 1.0}));        // just inside
  EXPECT_FALSE(jointdyn::is_hurwitz({1.0, 1.0, 1.0, 1.0}));               // +-j, -1: marginal
  // Random polynomials: Routh agrees with the companion-matrix roots.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int t = 0; t < 300; ++t) {
    Poly p{1.0};
    for (int i = 0; i < 4; ++i) p.push_back(std::pow(10.0, u(rng) / 3.0) * (u(rng) > -2.5 ? 1.0 : -1.0));
    bool stable = true, marginal = false;
    for (const auto& z : jointdyn::roots(p)) {
      if (z.real() >= 0.0) stable = false;
      if (std::abs(z.real()) < 1e-6) marginal = true;
    }
    if (marginal) continue;
    EXPECT_EQ(jointdyn::is_hurwitz(p), stable) << "case " << t;
  }
}
