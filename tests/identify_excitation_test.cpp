// tests/identify_excitation_test.cpp: the PRBS generator is a maximal-length sequence.
#include <gtest/gtest.h>

#include <vector>

#include "identify/excitation.hpp"

namespace jointdyn::identify {
namespace {

// For each LFSR order n, one bit per sample: the sequence repeats with period 2^n - 1 and no
// shorter one, and each period holds 2^(n-1) high bits (the m-sequence's balance property).
TEST(IdentifyExcitation, PrbsIsAMaximalLengthSequence) {
  for (int order = 2; order <= 16; ++order) {
    const long period = (1L << order) - 1;
    ExcitationOptions e;
    e.kind = InputKind::Prbs;
    e.prbs_order = order;
    e.dt_s = 1.0;
    e.prbs_bit_s = 1.0;
    e.amplitude_V = 1.0;
    const auto t = time_grid(static_cast<double>(2 * period), 1.0);
    const std::vector<double> u = excitation(t, e);
    ASSERT_EQ(u.size(), static_cast<size_t>(2 * period + 1));
    long high = 0;
    for (long k = 0; k < period; ++k) high += u[static_cast<size_t>(k)] > 0 ? 1 : 0;
    EXPECT_EQ(high, 1L << (order - 1)) << "order " << order;
    for (long k = 0; k + period < static_cast<long>(u.size()); ++k)
      ASSERT_EQ(u[static_cast<size_t>(k)], u[static_cast<size_t>(k + period)]) << "order " << order << " k " << k;
    for (long p = 1; p < period; ++p) {
      if (period % p != 0) continue;
      bool repeats = true;
      for (long k = 0; k + p < period && repeats; ++k) repeats = u[static_cast<size_t>(k)] == u[static_cast<size_t>(k + p)];
      EXPECT_FALSE(repeats) << "order " << order << " repeats after " << p << " bits";
    }
  }
}

}  // namespace
}  // namespace jointdyn::identify
