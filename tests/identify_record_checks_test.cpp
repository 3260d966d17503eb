// tests/identify_record_checks_test.cpp: identify/record_checks.hpp (issue 16): uninformative
// channels are found before the fit, outliers in the residuals after it.
#include <gtest/gtest.h>

#include <cmath>

#include "identify/record_checks.hpp"

namespace jointdyn::identify {
namespace {

Measurement record(size_t n = 200) {
  Measurement m;
  m.source = "r.csv";
  for (size_t k = 0; k < n; ++k) {
    const double t = 0.001 * static_cast<double>(k);
    m.t_s.push_back(t);
    m.voltage_V.push_back(k % 40 < 20 ? 6.0 : -6.0);
    m.position_rad.push_back(std::sin(30 * t));
    m.current_A.push_back(0.1 * std::cos(50 * t));
  }
  return m;
}

TEST(RecordChecks, InformativeRecordsPassUntouched) {
  const RecordScreen s = screen_records({record()});
  EXPECT_TRUE(s.ok());
  EXPECT_TRUE(s.dropped.empty());
}

TEST(RecordChecks, StuckChannelAmongOthersIsDroppedWithAWarning) {
  Measurement m = record();
  for (double& q : m.position_rad) q = 1.25;  // a stuck encoder while the voltage moves
  const RecordScreen s = screen_records({m});
  ASSERT_TRUE(s.ok()) << s.error;
  ASSERT_EQ(s.dropped.size(), 1u);
  EXPECT_EQ(s.dropped[0].channel, "position");
  EXPECT_FALSE(s.dropped[0].all_zero);
  const std::string w = s.warnings()[0];
  EXPECT_NE(w.find("r.csv: position is constant (1.25 rad) in all 200 samples"), std::string::npos) << w;
  EXPECT_NE(w.find("dropped"), std::string::npos) << w;
  const auto kept = apply_screen({m}, s);
  EXPECT_FALSE(kept[0].has_position());
  EXPECT_TRUE(kept[0].has_current());
}

TEST(RecordChecks, StuckOnlyOutputIsAnError) {
  Measurement m = record();
  m.current_A.clear();
  for (double& q : m.position_rad) q = 0.0;
  const RecordScreen s = screen_records({record(), m});
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.error.find("r.csv: position is 0 in all 200 samples"), std::string::npos) << s.error;
  EXPECT_NE(s.error.find("only output: nothing to fit"), std::string::npos) << s.error;
}

TEST(RecordChecks, OutliersBeyondSixRobustSigmasAreCountedWithTheirTimes) {
  const Measurement m = record(1000);
  FitSummary f;
  RecordFit rf;
  rf.position_rad = m.position_rad;
  rf.current_A = m.current_A;
  // Residuals: a deterministic +-1e-3 pattern (robust sigma ~1.5e-3), two spikes of 0.1.
  Measurement y = m;
  for (size_t k = 0; k < y.size(); ++k) y.position_rad[k] += (k % 2 ? 1e-3 : -1e-3) * (1.0 + 0.001 * k);
  y.position_rad[250] += 0.1;
  y.position_rad[700] -= 0.1;
  f.records.push_back(rf);
  const auto found = find_outliers({y}, f);
  ASSERT_EQ(found.size(), 1u);  // current has no residual spread: skipped, not divided by 0
  EXPECT_EQ(found[0].channel, "position");
  EXPECT_EQ(found[0].count, 2u);
  ASSERT_EQ(found[0].times_s.size(), 2u);
  EXPECT_DOUBLE_EQ(found[0].times_s[0], 0.25);
  EXPECT_DOUBLE_EQ(found[0].times_s[1], 0.7);
  EXPECT_NE(found[0].text.find("2 outlier(s) beyond 6 sigma"), std::string::npos) << found[0].text;
  EXPECT_NE(found[0].text.find("t = 0.25, 0.7 s"), std::string::npos) << found[0].text;
  // Without spikes: nothing.
  y.position_rad[250] -= 0.1;
  y.position_rad[700] += 0.1;
  EXPECT_TRUE(find_outliers({y}, f).empty());
}

}  // namespace
}  // namespace jointdyn::identify
