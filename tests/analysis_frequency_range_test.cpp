// tests/analysis_frequency_range_test.cpp: the characteristic frequencies of a transfer function
// and the default frequency range `jointdyn bode` draws over.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/margins.hpp"

namespace jointdyn::analysis {
namespace {

using model::TransferFunction;

TEST(CharacteristicFrequencies, PoleAndZeroModuliAndTheDelay) {
  // (s + 10) / (s (s + 1)(s + 100)) e^(-0.5 s): moduli 1, 10, 100 (the pole at 0 does not count), 1/T = 2.
  const TransferFunction g{{1.0, 10.0}, {1.0, 101.0, 100.0, 0.0}, 0.5};
  const FrequencySpan with = characteristic_frequencies(g);
  EXPECT_NEAR(with.lo_rad_s, 1.0, 1e-9);
  EXPECT_NEAR(with.hi_rad_s, 100.0, 1e-9);
  const TransferFunction slow_delay{{1.0}, {1.0, 1.0}, 100.0};
  EXPECT_NEAR(characteristic_frequencies(slow_delay).lo_rad_s, 0.01, 1e-12);
  EXPECT_NEAR(characteristic_frequencies(slow_delay, false).lo_rad_s, 1.0, 1e-12);
  EXPECT_TRUE(characteristic_frequencies(TransferFunction{{10.0}, {1.0, 0.0}, 0.0}).empty());  // 10/s
}

TEST(DefaultFrequencyRange, TwoDecadesBeyondPolesZerosAndCrossovers) {
  // 10 / (s (s + 2)): pole modulus 2, gain crossover at w^2 = sqrt(104) - 2 (about 2.86 rad/s).
  const TransferFunction g{{10.0}, {1.0, 2.0, 0.0}, 0.0};
  FrequencySpan r = default_frequency_range(g);
  EXPECT_DOUBLE_EQ(r.lo_rad_s, 0.01);
  EXPECT_DOUBLE_EQ(r.hi_rad_s, 1000.0);
  r = default_frequency_range(g, 1.0);  // one decade instead of two
  EXPECT_DOUBLE_EQ(r.lo_rad_s, 0.1);
  EXPECT_DOUBLE_EQ(r.hi_rad_s, 100.0);
  // 20/s: no pole or zero off the origin; the crossover at 20 rad/s alone sets the range.
  r = default_frequency_range(TransferFunction{{20.0}, {1.0, 0.0}, 0.0});
  EXPECT_DOUBLE_EQ(r.lo_rad_s, 0.1);
  EXPECT_DOUBLE_EQ(r.hi_rad_s, 10000.0);
  // A constant gain below 1: nothing characteristic, two decades around 1 rad/s.
  r = default_frequency_range(TransferFunction{{0.5}, {1.0}, 0.0});
  EXPECT_DOUBLE_EQ(r.lo_rad_s, 0.01);
  EXPECT_DOUBLE_EQ(r.hi_rad_s, 100.0);
}

}  // namespace
}  // namespace jointdyn::analysis
