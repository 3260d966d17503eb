// tests/io_measurement_test.cpp: measurement CSV mapping (names, units, data: block, FRF header).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "io/data/measurement.hpp"

namespace jointdyn::io {
namespace {

TEST(IoMeasurement, BareNamesAreSiAndCanonicalNamesToo) {
  const CsvTable t = parse_csv("time,voltage,position,current\n0,1,0,0\n0.1,1,0.5,0.2\n0.2,1,1,0.3\n", "a.csv");
  const auto m = to_measurement(t, DataMapping{});
  EXPECT_EQ(m.t_s[1], 0.1);
  EXPECT_EQ(m.position_rad[2], 1.0);
  EXPECT_EQ(m.current_A[1], 0.2);
  EXPECT_FALSE(m.has_velocity());
  EXPECT_EQ(m.line[0], 2);
}

TEST(IoMeasurement, DataBlockMapsNamesAndUnits) {
  const CsvTable t = parse_csv("ms,u,deg,cnt,rpm,mA\n0,1,0,0,0,0\n10,1,180,1000,60,500\n20,1,360,2000,120,1000\n", "b.csv");
  DataMapping d;
  d.columns = {{"time", "ms"}, {"voltage", "u"}, {"position", "deg"}, {"velocity", "rpm"}, {"current", "mA"}};
  d.units = {{"time", "ms"}, {"position", "deg"}, {"velocity", "rpm"}, {"current", "mA"}};
  EXPECT_THROW(to_measurement(t, d), InputError);  // 'cnt' is an unknown column
  const CsvTable t2 = parse_csv("ms,u,deg,rpm,mA\n0,1,0,0,0\n10,1,180,60,500\n20,1,360,120,1000\n", "b.csv");
  const auto m = to_measurement(t2, d);
  EXPECT_DOUBLE_EQ(m.t_s[1], 0.01);
  EXPECT_DOUBLE_EQ(m.position_rad[1], M_PI);
  EXPECT_DOUBLE_EQ(m.velocity_rad_s[1], 2 * M_PI);
  EXPECT_DOUBLE_EQ(m.current_A[2], 1.0);
}

TEST(IoMeasurement, EncoderCountsNeedCountsPerRev) {
  const CsvTable t = parse_csv("time_s,voltage_V,enc\n0,1,0\n0.1,1,2800\n0.2,1,5600\n", "c.csv");
  DataMapping d;
  d.columns = {{"position", "enc"}};
  d.units = {{"position", "counts"}};
  EXPECT_THROW(to_measurement(t, d), InputError);
  d.counts_per_rev = 2800;
  const auto m = to_measurement(t, d);
  EXPECT_DOUBLE_EQ(m.position_rad[1], 2 * M_PI);
  EXPECT_DOUBLE_EQ(m.position_rad[2], 4 * M_PI);
}

TEST(IoMeasurement, RemoveMeanSubtractsTheOperatingPoint) {
  const CsvTable t = parse_csv("t,u,y\n0,0.4,100\n0.02,0.5,110\n0.04,0.3,120\n", "d.csv");
  DataMapping d;
  d.columns = {{"time", "t"}, {"voltage", "u"}, {"velocity", "y"}};
  d.units = {{"velocity", "deg/s"}};
  d.remove_mean = true;
  const auto m = to_measurement(t, d);
  EXPECT_NEAR(m.voltage_V[0], 0.0, 1e-15);
  EXPECT_NEAR(m.voltage_V[1], 0.1, 1e-15);
  EXPECT_NEAR(m.velocity_rad_s[2], 10 * M_PI / 180, 1e-12);
}

TEST(IoMeasurement, FrequencyHeaderIsToldApartAndPhaseUnwrapped) {
  EXPECT_TRUE(is_frequency_header({"frequency_hz", "magnitude_db", "phase_deg"}));
  EXPECT_FALSE(is_frequency_header({"time_s", "voltage_V", "position_rad"}));
  const CsvTable t = parse_csv("frequency_hz,magnitude_db,phase_deg\n1,0,-170\n2,-6,170\n3,-12,150\n", "f.csv");
  const auto f = to_frequency_measurement(t, DataMapping{});
  EXPECT_NEAR(f.w_rad_s[0], 2 * M_PI, 1e-12);
  EXPECT_NEAR(f.magnitude[1], std::pow(10.0, -6.0 / 20), 1e-12);
  EXPECT_DOUBLE_EQ(f.phase_deg[1], -190.0);
  EXPECT_DOUBLE_EQ(f.phase_deg[2], -210.0);
}

TEST(IoMeasurement, UnknownUnitNamesTheUnitAndTheChoices) {
  try {
    unit_factor("velocity", "rmp", 0, "cfg.yaml:4:12");
    FAIL();
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("cfg.yaml:4:12"), std::string::npos);
    EXPECT_NE(w.find("did you mean 'rpm'"), std::string::npos) << w;
  }
}

}  // namespace
}  // namespace jointdyn::io
