// core/display_units.hpp: the --units table, its parser and the channel mapping.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/display_units.hpp"

using namespace jointdyn::units;

TEST(CoreUnits, ParseSetsEachQuantityAndConvertsExactly) {
  const DisplayUnits d = DisplayUnits::parse("deg, rpm,mA,Hz,ms");
  EXPECT_STREQ(d.label(Quantity::Angle), "deg");
  EXPECT_DOUBLE_EQ(d.show(Quantity::Angle, M_PI), 180.0);
  EXPECT_DOUBLE_EQ(d.show(Quantity::AngularVelocity, 2 * M_PI), 60.0);
  EXPECT_DOUBLE_EQ(d.show(Quantity::Current, 0.25), 250.0);
  EXPECT_DOUBLE_EQ(d.show(Quantity::Frequency, 2 * M_PI), 1.0);
  EXPECT_DOUBLE_EQ(d.show(Quantity::Time, 0.5), 500.0);
  EXPECT_FALSE(d.is_si());
  EXPECT_TRUE(DisplayUnits::parse("").is_si());
  EXPECT_TRUE(DisplayUnits::parse("SI").is_si());
  EXPECT_EQ(DisplayUnits().text(), "rad, rad/s, A, rad/s, s");
  // rad/s names angular velocity and frequency: with Hz given, it is the angular velocity.
  const DisplayUnits h = DisplayUnits::parse("Hz,rad/s");
  EXPECT_STREQ(h.label(Quantity::Frequency), "Hz");
  EXPECT_STREQ(h.label(Quantity::AngularVelocity), "rad/s");
}

TEST(CoreUnits, UnknownOrDoubledUnitThrowsWithTheAcceptedList) {
  for (const char* bad : {"furlong", "deg,rad", "mA,A", "deg,,mA"}) {
    try {
      DisplayUnits::parse(bad);
      ADD_FAILURE() << bad;
    } catch (const jointdyn::InputError& e) {
      EXPECT_EQ(e.where(), "--units");
      EXPECT_NE(std::string(e.what()).find("rad, deg"), std::string::npos) << e.what();
    }
  }
}

TEST(CoreUnits, ChannelsMapToQuantities) {
  Quantity q;
  ASSERT_TRUE(channel_quantity("velocity", &q));
  EXPECT_EQ(q, Quantity::AngularVelocity);
  EXPECT_FALSE(channel_quantity("frf_phase_deg", &q));
  EXPECT_EQ(channel_si_unit("current"), "A");
  EXPECT_EQ(channel_si_unit("frf_magnitude_dB"), "dB");
}
