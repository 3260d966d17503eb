// tests/pipeline_enum_words_test.cpp: each enum's parse is the inverse of its to_string, over every
// enumerator, and refuses any other word without touching its output (the words the readers,
// the CLI and the Python module accept: FrfOutput, the experiment's and the excitation's
// InputKind, ProfileShape).
#include <gtest/gtest.h>

#include "analysis/reference.hpp"
#include "identify/excitation.hpp"
#include "identify/measurement.hpp"
#include "io/config/experiment_config.hpp"

namespace jointdyn {
namespace {

template <typename E, typename Parse>
void expect_round_trip(std::initializer_list<E> all, Parse parse, const std::vector<std::string>& words) {
  std::vector<std::string> seen;
  for (E e : all) {
    E back = *(all.end() - 1) == e ? *all.begin() : *(all.end() - 1);  // any other enumerator
    ASSERT_TRUE(parse(to_string(e), &back)) << to_string(e);
    EXPECT_EQ(back, e) << to_string(e);
    seen.push_back(to_string(e));
  }
  EXPECT_EQ(seen, words);
  E untouched = *all.begin();
  EXPECT_FALSE(parse("Position", &untouched)) << "case matters";
  EXPECT_FALSE(parse("", &untouched));
  EXPECT_FALSE(parse("ramp", &untouched));
  EXPECT_EQ(untouched, *all.begin());
}

TEST(EnumWords, EachParseIsTheInverseOfItsToString) {
  using identify::FrfOutput;
  expect_round_trip({FrfOutput::Position, FrfOutput::Velocity, FrfOutput::Current}, identify::parse_frf_output,
                    {"position", "velocity", "current"});
  EXPECT_EQ(identify::frf_output_names(), (std::vector<std::string>{"position", "velocity", "current"}));
  using K = io::InputKind;
  expect_round_trip({K::Current, K::Torque, K::Force, K::Voltage}, io::parse_input_kind,
                    {"current", "torque", "force", "voltage"});
  using X = identify::InputKind;
  expect_round_trip({X::Step, X::Prbs, X::Chirp}, identify::parse_input_kind, {"step", "prbs", "chirp"});
  using P = analysis::ProfileShape;
  expect_round_trip({P::Step, P::MinimumJerk, P::Trapezoid, P::Table}, analysis::parse_profile_shape,
                    {"step", "minimum-jerk", "trapezoid", "table"});
}

}  // namespace
}  // namespace jointdyn
