// io::format_double_to lays "%.*g" out from the shortest digits; it must print exactly what the
// reference does: the fewest digits (at least 6) that read back equal, written by printf's %g.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "io/text/text.hpp"
#include "io/text/values.hpp"

namespace {
std::string reference(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  for (int prec = 6;; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (prec >= 17 || std::strtod(buf, nullptr) == v) return buf;
  }
}
void expect_same(double v) {
  char buf[40];
  const std::string got(buf, jointdyn::io::format_double_to(v, buf));
  EXPECT_EQ(got, reference(v)) << "bits of v: " << std::hexfloat << v;
  EXPECT_EQ(got, jointdyn::io::format_double(v));
}
}  // namespace

TEST(FormatDouble, EqualsShortestRoundTripPrintfOnSpecialAndEdgeValues) {
  for (double v : {0.0, -0.0, 1.0, -1.0, 0.1, 1e-5, 1e-4, 1.5e-4, 9.99999e-5, 123456.0, 1234567.0, 999999.5, 1e6,
                   1e15, 1e16, 1e17, 1e21, 1e22, 1e23, 1e300, DBL_MAX, DBL_MIN, -DBL_MIN, DBL_TRUE_MIN,
                   4.9406564584124654e-324, 2.2250738585072009e-308, 0.30000000000000004, 1.0 / 3.0, M_PI,
                   std::ldexp(1.0, 60), std::ldexp(1.0, -30), 9007199254740993.0, 5e-324 * 7, 100.0, 12.5e-3})
    expect_same(v);
  for (int e = -320; e <= 308; ++e) expect_same(std::pow(10.0, e)), expect_same(-3.7 * std::pow(10.0, e));
}

TEST(FormatDouble, EqualsShortestRoundTripPrintfOnRandomDoubles) {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> mant(-10.0, 10.0);
  std::uniform_int_distribution<int> ex(-30, 30);
  for (int i = 0; i < 20000; ++i) {
    uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) expect_same(v);
    expect_same(mant(rng) * std::pow(10.0, ex(rng)));               // every magnitude a table meets
    expect_same(std::round(mant(rng) * 1e4) / 1e4);                  // short decimals
    if (::testing::Test::HasFailure()) break;                        // one failure is enough to read
  }
}
